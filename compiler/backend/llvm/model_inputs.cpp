#include "compiler/backend/llvm/model_inputs.hpp"

#include <stdexcept>

#include "compiler/source/diagnostic.hpp"

namespace taylorc::llvm_backend {

LoweredModel lower_for_jit(const model::Model& m) {
  try {
    return decompose(m);
  } catch (const CompileError&) {
    throw;
  } catch (const std::exception& e) {
    throw CompileError("taylorc: LLVM backend: cannot decompose model '" + m.name + "': " + e.what());
  }
}

InputCounts input_counts(const model::Model& m) {
  InputCounts c;
  c.n_params = m.n_params();
  c.n_modes = static_cast<int>(m.modes.size());
  c.n_tables = static_cast<int>(m.tables.size());
  c.n_piecewise = static_cast<int>(m.piecewise.size());
  return c;
}

}  // namespace taylorc::llvm_backend
