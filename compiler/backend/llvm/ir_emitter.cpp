#include "compiler/backend/llvm/ir_emitter.hpp"

#include <cmath>
#include <stdexcept>

#include "compiler/backend/llvm/compact_emitter.hpp"
#include "compiler/backend/llvm/unrolled_emitter.hpp"
#include "compiler/source/diagnostic.hpp"

namespace taylorc::llvm_backend {

namespace {

[[noreturn]] void bad_option(const std::string& what) { throw CompileError("taylorc: LLVM backend: " + what); }

}  // namespace

double unrolled_compile_seconds(double cost, bool quick_codegen) {
  return cost / (quick_codegen && cost >= kQuickCodegenMinCost ? kQuickTermsPerSecond : kO3TermsPerSecond);
}

ModuleSpec resolve_spec(const Decomposition& dynamics, const JitOptions& opts, ScalarType scalar,
                        const InputCounts& counts) {
  if (!(opts.auto_compile_budget_s >= 0.0))
    bad_option("auto_compile_budget_s must be >= 0, got " + std::to_string(opts.auto_compile_budget_s));
  if (opts.order < 0 || opts.order > kMaxOrder)
    bad_option("order " + std::to_string(opts.order) + " out of range [0, " + std::to_string(kMaxOrder) + "]");
  ModuleSpec spec;
  spec.config.scalar = scalar;
  spec.config.fp_contract = opts.fp_contract || opts.fast_math;
  spec.config.fast_math = opts.fast_math;
  spec.config.fused_multiply_add = opts.fused_multiply_add;
  spec.counts = counts;
  spec.compact_fallback = opts.compact_fallback;

  const double cost = opts.order > 0 ? unrolled_cost(dynamics, opts.order) : 0.0;
  switch (opts.shape) {
    case JitShape::Auto:
      spec.shape = opts.order > 0 && unrolled_compile_seconds(cost, opts.quick_codegen) <= opts.auto_compile_budget_s
                       ? JitShape::Unrolled
                       : JitShape::Compact;
      break;
    case JitShape::Unrolled:
      if (opts.order < 1)
        bad_option("the Unrolled shape needs JitOptions::order (the order the kernel will be called with)");
      if (cost > kUnrolledMaxCost)
        bad_option("unrolling model '" + dynamics.model_name + "' at order " + std::to_string(opts.order) +
                   " would emit ~" + std::to_string(static_cast<long long>(cost)) +
                   " operations; use the Compact shape");
      spec.shape = JitShape::Unrolled;
      break;
    case JitShape::Compact: spec.shape = JitShape::Compact; break;
  }
  if (spec.shape == JitShape::Unrolled) {
    spec.order = opts.order;
    spec.quick_codegen = opts.quick_codegen && cost >= kQuickCodegenMinCost;
  } else {
    spec.compact_fallback = false;
  }
  return spec;
}

std::unique_ptr<llvm::Module> emit_module(llvm::LLVMContext& ctx, const LoweredModel& lowered, const ModuleSpec& spec,
                                          const std::string& triple, const llvm::DataLayout& layout) {
  try {
    verify(lowered.dynamics);
    verify(lowered.initial);
    verify(lowered.actions);
  } catch (const std::logic_error& e) {
    throw CompileError(std::string("taylorc: LLVM backend: ") + e.what());
  }
  auto m = std::make_unique<llvm::Module>("taylorc." + lowered.dynamics.model_name, ctx);
  m->setTargetTriple(triple);
  m->setDataLayout(layout);

  const Decomposition& d = lowered.dynamics;
  // An unrolled kernel's compact fallback is a module of its own, compiled
  // when first needed (LazyCode in jit_kernel.hpp).
  if (spec.shape == JitShape::Unrolled) {
    emit_unrolled_jet(*m, d, spec.config, spec.counts, spec.order, kJetSymbol);
    emit_unrolled_jet(*m, d, spec.config, spec.counts, 0, kJetOrderZeroSymbol);
  } else {
    emit_compact_jet(*m, d, spec.config, spec.counts, kJetSymbol);
  }
  emit_initial_state(*m, lowered.initial, spec.config, spec.counts, kInitialStateSymbol);
  emit_action_values(*m, lowered.actions, spec.config, spec.counts, kActionValuesSymbol);
  return m;
}

}  // namespace taylorc::llvm_backend
