#include "compiler/backend/llvm/jit_api.hpp"

#include "compiler/backend/llvm/kernel_cache.hpp"
#include "compiler/backend/llvm/model_inputs.hpp"
#include "compiler/backend/llvm/object_compiler.hpp"
#include "compiler/check/load.hpp"

namespace taylorc {

std::shared_ptr<const Kernel<double>> jit_compile(const model::Model& m, const JitOptions& opts) {
  return JitCompiler::global().get<double>(m, opts);
}

std::shared_ptr<const Kernel<double>> jit_compile_file(const std::string& path, const JitOptions& opts) {
  return jit_compile(load_model_file(path), opts);
}

std::shared_ptr<const Kernel<double>> jit_compile_string(const std::string& text, const JitOptions& opts,
                                                         const std::string& display_path) {
  return jit_compile(load_model_string(text, display_path), opts);
}

std::shared_ptr<const Kernel<long double>> jit_compile_long_double(const model::Model& m, const JitOptions& opts) {
  return JitCompiler::global().get<long double>(m, opts);
}

const JitStats* jit_stats(const Kernel<double>& k) {
  const auto* j = dynamic_cast<const JitKernel<double>*>(&k);
  return j ? &j->stats() : nullptr;
}

const JitStats* jit_stats(const Kernel<long double>& k) {
  const auto* j = dynamic_cast<const JitKernel<long double>*>(&k);
  return j ? &j->stats() : nullptr;
}

std::string emit_llvm_ir(const model::Model& m, const JitOptions& opts, bool optimised) {
  using namespace llvm_backend;
  const LoweredModel lowered = lower_for_jit(m);
  const ModuleSpec spec = resolve_spec(lowered.dynamics, opts, ScalarType::Double, input_counts(m));
  return module_text(lowered, spec, optimised);
}

}  // namespace taylorc
