// The batch jet in the Unrolled code shape (issue 12): the scalar unrolled
// emitter's straight-line segments (unrolled_emitter.hpp) on <W x double>
// values, one lane per trajectory, for one order K fixed at compile time.
//
//   void taylorc_batch_jet(double* tape, i32 order, const BatchInputs<double>* in)
//       fills orders 0..K of a batch tape of stride K + 1 (order ignored:
//       the kernel calls the compact batch code for other orders)
//
// The same operations in the same order as the scalar unrolled and compact
// code (recurrence_ir.hpp), no fast-math and no contraction, order-0
// functions the C library's lane by lane: lane j equals the scalar jet bit
// for bit. Per-lane branches blend as in the compact batch shape
// (batch_emitter.hpp): a Select row is a vector select on the lanes' branch
// masks, a guarded run of rows is computed when some lane is in its branch.
#pragma once

#include <llvm/IR/Module.h>

#include "compiler/backend/llvm/emit_common.hpp"
#include "compiler/backend/llvm/jit_options.hpp"

namespace taylorc::llvm_backend {

// What a batch request compiles.
struct BatchSpec {
  JitShape shape = JitShape::Compact;  // never Auto
  int order = -1;                      // Unrolled: the compiled order
  bool quick_codegen = false;          // Unrolled: straight-line segments the cheap way (JitOptions::quick_codegen)
};

// The unrolled batch code's cold compile costs about this many times the
// scalar unrolled code of the same order (measured on HORUS at W = 4, 8:
// docs/batch.md); Auto compares that estimate with the budget.
inline constexpr double kBatchUnrolledCostFactor = 1.5;
// A batch kernel serves a campaign (reentry montecarlo takes batch lanes
// only when the kernel is cached or the campaign is long, see
// apps/reentry/campaign_batch_width.hpp), so Auto allows the unrolled batch
// shape this many times the scalar budget: HORUS at 1e-14 (order 18) fits.
inline constexpr double kBatchBudgetFactor = 3.0;
// Above this unrolled_cost Auto keeps the compact batch shape: the
// straight-line code (~32 bytes of object per unit at W = 4, 8: HORUS with
// wind at order 18, cost 43,662, is 1.2-1.4 MB) no longer fits the L2 cache
// (1 MB a core on the AVX-512 host) and every call streams it from L3. On
// that host the unrolled batch code won at HORUS order 11 (cost 12,885 and
// 19,092, with wind) and lost at order 18 (29,013 and 43,662): campaign CPU
// 0.42 against 0.37 s, 0.91 against 0.72 s with wind, at W = 8 (docs/batch.md,
// "bcost").
inline constexpr double kBatchUnrolledMaxAutoCost = 24000.0;

// Resolves JitOptions::shape and order for a batch of `width` lanes (Auto:
// Unrolled when an order is given, the lanes fit one host vector register
// (width <= host_batch_width()), the code fits kBatchUnrolledMaxAutoCost and
// the estimated cold compile fits the batch budget; Unrolled beyond
// kUnrolledMaxCost is refused).
BatchSpec resolve_batch_spec(const Decomposition& dynamics, const JitOptions& opts, int width);

// Defines the batch jet `name` in the Unrolled shape at order spec.order.
llvm::Function* emit_unrolled_batch_jet(llvm::Module& m, const Decomposition& d, int width, const InputCounts& counts,
                                        int order_k, llvm::StringRef name);

}  // namespace taylorc::llvm_backend
