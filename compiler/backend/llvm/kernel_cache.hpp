// The JIT compiler with its caches: compile once per process (memory) and
// once per machine (disk, see disk_cache.hpp). A Monte Carlo campaign that
// asks for the same model a thousand times gets one compilation; concurrent
// requests for the same key wait for the one compilation in flight.
#pragma once

#include <cstddef>
#include <memory>

#include "compiler/backend/llvm/jit_kernel.hpp"
#include "compiler/backend/llvm/jit_options.hpp"
#include "compiler/model/model.hpp"

namespace taylorc {

class JitCompiler {
 public:
  JitCompiler();
  ~JitCompiler();
  JitCompiler(const JitCompiler&) = delete;
  JitCompiler& operator=(const JitCompiler&) = delete;

  // The process-wide instance behind jit_compile().
  static JitCompiler& global();

  // A kernel for the model (T = double or long double). Memory hits share
  // the machine code of the first compilation. Throws CompileError.
  template <class T>
  std::shared_ptr<const JitKernel<T>> get(const model::Model& m, const JitOptions& opts = {});

  // Forgets the compiled code held in memory (kernels handed out stay valid).
  void clear();
  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern template std::shared_ptr<const JitKernel<double>> JitCompiler::get<double>(const model::Model&,
                                                                                  const JitOptions&);
extern template std::shared_ptr<const JitKernel<long double>> JitCompiler::get<long double>(const model::Model&,
                                                                                            const JitOptions&);

}  // namespace taylorc
