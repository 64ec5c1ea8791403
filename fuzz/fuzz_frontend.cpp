// Fuzz target: the model front end on arbitrary bytes (seeded with the
// shipped models and the golden error files, so mutations stay close to the
// language). Bad input may only be a CompileError (load.hpp's contract); a
// model that is accepted must decompose into verified decompositions and
// run through the interpreter at its initial state. Anything else -- another
// exception, a crash, a hang -- is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "compiler/decompose/decomposition.hpp"
#include "compiler/source/diagnostic.hpp"
#include "tests/llvm/jit_test_support.hpp"

using namespace taylorc;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  model::Model m;
  try {
    m = load_model_string(text, "fuzz.ode");
  } catch (const CompileError&) {
    return 0;
  }
  const LoweredModel lowered = decompose(m);
  verify(lowered.dynamics);
  verify(lowered.initial);
  verify(lowered.actions);
  const auto interp = make_interpreter<double>(m);
  (void)test::tape_of<double>(*interp, 4, 0.25);
  return 0;
}
