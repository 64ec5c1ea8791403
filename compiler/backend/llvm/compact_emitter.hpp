// The Compact code shape (see compact_plan.hpp): the order is a runtime
// argument, convolutions are loops, and each operation is one internal
// routine (in an order-0 and an order-k variant) shared by all its rows.
#pragma once

#include <llvm/IR/Module.h>

#include "compiler/backend/llvm/emit_common.hpp"

namespace taylorc::llvm_backend {

// Defines `void name(T* tape, i32 order, const StepInputs<T>* in)` for any
// order >= 0.
llvm::Function* emit_compact_jet(llvm::Module& m, const Decomposition& d, const EmitConfig& cfg,
                                 const InputCounts& counts, llvm::StringRef name);

}  // namespace taylorc::llvm_backend
