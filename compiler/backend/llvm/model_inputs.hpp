// From a checked model to what the LLVM backend compiles: its decomposition
// and the sizes of its runtime inputs.
#pragma once

#include "compiler/backend/llvm/emit_common.hpp"
#include "compiler/model/model.hpp"

namespace taylorc::llvm_backend {

// decompose(m), with internal errors reported as CompileError.
LoweredModel lower_for_jit(const model::Model& m);

InputCounts input_counts(const model::Model& m);

}  // namespace taylorc::llvm_backend
