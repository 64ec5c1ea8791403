// Fuzz target: a differential tester of the backends. The input bytes pick
// a random well-formed model (expression_generator.hpp); the JIT in both
// shapes must agree with the interpreter bit for bit (differential_check.hpp).
// A disagreement prints the model and aborts.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "compiler/check/load.hpp"
#include "compiler/source/diagnostic.hpp"
#include "fuzz/differential_check.hpp"
#include "fuzz/expression_generator.hpp"

using namespace taylorc;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzzing::GeneratedModel g = fuzzing::generate_model(data, size);
  model::Model m;
  try {
    m = load_model_string(g.text, "fuzz.ode");
  } catch (const CompileError&) {
    return 0;  // e.g. a constant that folds to infinity: a clear error, not a bug
  }
  const std::string why = fuzzing::backends_disagree(m, g.order, g.t);
  if (!why.empty()) {
    std::fprintf(stderr, "%s\norder %d, t = %.17g, model:\n%s", why.c_str(), g.order, g.t, g.text.c_str());
    std::abort();
  }
  return 0;
}
