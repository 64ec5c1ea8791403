// The batch jet in the Compact code shape: the compact schedule
// (compact_plan.hpp) on <W x double> vectors, one lane per trajectory, the
// tape and inputs in the lane-minor layout of runtime/kernel/batch_kernel.hpp.
//
//   void taylorc_batch_jet(double* tape, i32 order, const BatchInputs<double>* in)
//
// Per-lane branches by select/blend: a Select row loads every branch's
// coefficient vector and blends them with the lanes' branch masks; a row a
// branch guards (AuxVar::guard) is computed, in all lanes, when any lane is
// in that branch (one vector compare and an or-reduction per run of groups),
// and skipped when none is. Lanes never take a control-flow path of their
// own, so a lane pays for the branches of the other lanes of its batch.
//
// No fast-math, no contraction: every lane performs the scalar
// interpreter's operations in its order (recurrence_ir.hpp), order-0
// functions are the C library's called lane by lane (math_functions.cpp),
// so lane j equals the scalar jet at lane j's inputs bit for bit.
#pragma once

#include <llvm/IR/Module.h>

#include "compiler/backend/llvm/emit_common.hpp"

namespace taylorc::llvm_backend {

inline constexpr const char* kBatchJetSymbol = "taylorc_batch_jet";

llvm::Function* emit_batch_jet(llvm::Module& m, const Decomposition& d, int width, const InputCounts& counts);

// Shared with the scalar compact shape (compact_emitter.cpp), double only:
// the routine computing `rows` rows of `op` at once on <rows x double>
// (lane r: row r, its scalar operations in its order), arguments (w_0, a_0,
// b_0, c_0, ..., <rows x double> s, i64 k);
llvm::Function* scalar_row_set_routine(llvm::Module& m, unsigned rows, AuxOp op, bool zero);
// and whether a row of `op` is a vector instruction or two (no call).
bool is_inline_op(AuxOp op, bool zero);

}  // namespace taylorc::llvm_backend
