// The Unrolled code shape: straight-line code for one order K, every
// convolution fully expanded, so the optimiser sees constant indices and
// factors (T(j)/k folded), schedules freely and SLP-vectorises across rows.
//
// The code is cut into segments of bounded size (kSegmentCost sum terms),
// each an internal noinline function called in turn: inside a segment
// coefficients are SSA values; coefficients of earlier segments are loaded
// back from the tape. One giant basic block would make register allocation
// and instruction scheduling superlinear (seconds for a few hundred rows);
// segments keep compile time linear at the price of a few L1 loads.
#pragma once

#include <llvm/IR/Module.h>

#include "compiler/backend/llvm/emit_common.hpp"

namespace taylorc::llvm_backend {

// Defines `void name(T* tape, i32 order, const StepInputs<T>* in)` filling
// orders 0..order_k of a tape of stride order_k + 1; the order argument is
// ignored (the caller dispatches on it).
llvm::Function* emit_unrolled_jet(llvm::Module& m, const Decomposition& d, const EmitConfig& cfg,
                                  const InputCounts& counts, int order_k, llvm::StringRef name);

// Defines `void name(const T* params, const T* modes, T* x)`: the initial
// values (LoweredModel::initial, order 0 at t = 0).
llvm::Function* emit_initial_state(llvm::Module& m, const Decomposition& initial, const EmitConfig& cfg,
                                   const InputCounts& counts, llvm::StringRef name);

// Defines `void name(const T* x, const StepInputs<T>* in, T* out)`: the
// values of the events' assignments at state x (LoweredModel::actions,
// order 0), out[i] = output i.
llvm::Function* emit_action_values(llvm::Module& m, const Decomposition& actions, const EmitConfig& cfg,
                                   const InputCounts& counts, llvm::StringRef name);

// Sum terms of row v's order-k coefficient (state rows: the Eq. 21 division).
double row_cost(const Decomposition& d, int v, int k);

// Sum terms of the whole unrolled code, for choosing the shape before
// emitting anything.
double unrolled_cost(const Decomposition& d, int order_k);

// Segment size bound, in sum terms (~5 IR instructions each). Measured on
// kepler/functions at orders 11-25: 200 compiles 2-3x faster than one block
// and runs as fast (the reloads hit L1 and overlap with the FP chains).
inline constexpr double kSegmentCost = 200.0;

}  // namespace taylorc::llvm_backend
