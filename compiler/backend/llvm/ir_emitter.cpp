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
  spec.counts = counts;
  spec.compact_fallback = opts.compact_fallback;

  const bool known_order = opts.order > 0;
  const double cost = known_order ? unrolled_cost(dynamics, opts.order) : 0.0;
  const double looped_cost = known_order ? unrolled_cost(dynamics, opts.order, kLoopedSumMinTerms) : 0.0;
  auto fits = [&](double c) {
    return known_order && unrolled_compile_seconds(c, opts.quick_codegen) <= opts.auto_compile_budget_s;
  };
  auto fixed_order = [&](JitShape shape, double c) {
    const char* name = to_string(shape);
    if (!known_order)
      bad_option(std::string("the ") + name + " shape needs JitOptions::order (the order the kernel will be called with)");
    if (c > kUnrolledMaxCost)
      bad_option(std::string(name) + " code of model '" + dynamics.model_name + "' at order " +
                 std::to_string(opts.order) + " would emit ~" + std::to_string(static_cast<long long>(c)) +
                 " operations; use the Compact shape");
    return shape;
  };
  switch (opts.shape) {
    case JitShape::Auto:
      spec.shape = fits(cost) ? JitShape::Unrolled : fits(looped_cost) ? JitShape::Looped : JitShape::Compact;
      break;
    case JitShape::Unrolled: spec.shape = fixed_order(JitShape::Unrolled, cost); break;
    case JitShape::Looped: spec.shape = fixed_order(JitShape::Looped, looped_cost); break;
    case JitShape::Compact: spec.shape = JitShape::Compact; break;
  }
  if (spec.shape != JitShape::Compact) {
    spec.order = opts.order;
    const double c = spec.shape == JitShape::Looped ? looped_cost : cost;
    spec.quick_codegen = opts.quick_codegen && c >= kQuickCodegenMinCost;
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
  if (spec.shape != JitShape::Compact) {
    emit_unrolled_jet(*m, d, spec.config, spec.counts, spec.order, kJetSymbol,
                      spec.shape == JitShape::Looped ? kLoopedSumMinTerms : 0);
    emit_unrolled_jet(*m, d, spec.config, spec.counts, 0, kJetOrderZeroSymbol);
  } else {
    emit_compact_jet(*m, d, spec.config, spec.counts, kJetSymbol);
  }
  emit_initial_state(*m, lowered.initial, spec.config, spec.counts, kInitialStateSymbol);
  emit_action_values(*m, lowered.actions, spec.config, spec.counts, kActionValuesSymbol);
  return m;
}

}  // namespace taylorc::llvm_backend
