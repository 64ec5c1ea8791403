#include "compiler/backend/llvm/batch_unrolled.hpp"

#include <string>

#include "compiler/backend/llvm/batch_jit.hpp"
#include "compiler/backend/llvm/ir_emitter.hpp"
#include "compiler/backend/llvm/unrolled_emitter.hpp"
#include "compiler/source/diagnostic.hpp"

namespace taylorc::llvm_backend {

BatchSpec resolve_batch_spec(const Decomposition& dynamics, const JitOptions& opts, int width) {
  // The scalar rules (option checks, the hard limit), with the batch cost
  // and budget.
  JitOptions scaled = opts;
  // Lanes wider than the host's vectors (W = 8 on AVX2: two registers per
  // value) double the unrolled code's register pressure: it spills, and ran
  // slower than the compact batch code at high orders (docs/batch.md).
  if (opts.shape == JitShape::Auto && width > host_batch_width()) scaled.shape = JitShape::Compact;
  // Straight-line code beyond the L2 cache ran slower than the compact loops.
  if (opts.shape == JitShape::Auto && opts.order > 0 && unrolled_cost(dynamics, opts.order) > kBatchUnrolledMaxAutoCost)
    scaled.shape = JitShape::Compact;
  scaled.auto_compile_budget_s = opts.auto_compile_budget_s * kBatchBudgetFactor / kBatchUnrolledCostFactor;
  const ModuleSpec s = resolve_spec(dynamics, scaled, ScalarType::Double, InputCounts{});
  BatchSpec spec;
  spec.shape = s.shape;
  spec.order = s.order;
  spec.quick_codegen = s.quick_codegen;
  return spec;
}

llvm::Function* emit_unrolled_batch_jet(llvm::Module& m, const Decomposition& d, int width, const InputCounts& counts,
                                        int order_k, llvm::StringRef name) {
  if (width < 1 || width > 16) throw CompileError("taylorc: LLVM backend: batch width must be 1 to 16");
  EmitConfig cfg;  // exact: no contraction, no fast-math
  cfg.lanes = static_cast<unsigned>(width);
  return emit_unrolled_jet(m, d, cfg, counts, order_k, name);
}

}  // namespace taylorc::llvm_backend
