// The LLVM backend's C++ API: a model -> a JIT-compiled Kernel (kernel ABI of
// runtime/kernel/kernel.hpp) for this machine's CPU.
//
//   JitOptions opts;
//   opts.order = 20;                       // Auto shape: unrolled if small
//   auto kernel = taylorc::jit_compile_file("models/kepler.ode", opts);
//   kernel->jet(tape, 20, inputs);
//   if (auto* s = taylorc::jit_stats(*kernel)) ... s->compile_ms, s->cache
//
// Kernels are cached in memory (same model and options: compiled once per
// process) and on disk (once per machine); see kernel_cache.hpp and
// disk_cache.hpp. Every failure is a taylorc::CompileError with a message.
// No LLVM headers: link the `compiler_llvm` target.
#pragma once

#include <memory>
#include <string>

#include "compiler/backend/llvm/jit_options.hpp"
#include "compiler/model/model.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc {

std::shared_ptr<const Kernel<double>> jit_compile(const model::Model& m, const JitOptions& opts = {});
std::shared_ptr<const Kernel<double>> jit_compile_file(const std::string& path, const JitOptions& opts = {});
std::shared_ptr<const Kernel<double>> jit_compile_string(const std::string& text, const JitOptions& opts = {},
                                                         const std::string& display_path = "<string>");

// x86_fp80 arithmetic, bit-identical to the interpreter's long double.
std::shared_ptr<const Kernel<long double>> jit_compile_long_double(const model::Model& m, const JitOptions& opts = {});

// Statistics of a JIT kernel; nullptr for kernels of other backends.
const JitStats* jit_stats(const Kernel<double>& k);
const JitStats* jit_stats(const Kernel<long double>& k);

// The module's textual IR (for `taylorc emit-llvm`), before or after the O3
// pipeline, for the shape the options select.
std::string emit_llvm_ir(const model::Model& m, const JitOptions& opts = {}, bool optimised = true);

}  // namespace taylorc
