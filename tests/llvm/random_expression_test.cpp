// The differential fuzzer's models (fuzz/expression_generator.hpp) from fixed
// seeds, in the normal suite: random well-formed right-hand sides -- every
// built-in function, powers, piecewise, t, a param -- on which the JIT in both
// shapes must agree with the interpreter bit for bit (fuzz/differential_check.hpp).
// Inputs the fuzzer found are kept below as regression cases.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "compiler/check/load.hpp"
#include "compiler/source/diagnostic.hpp"
#include "fuzz/differential_check.hpp"
#include "fuzz/expression_generator.hpp"

namespace taylorc {
namespace {

std::vector<std::uint8_t> seed_bytes(std::uint64_t seed, std::size_t n) {
  std::vector<std::uint8_t> b(n);
  for (auto& x : b) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;  // Knuth's MMIX LCG
    x = static_cast<std::uint8_t>(seed >> 56);
  }
  return b;
}

TEST(RandomExpressions, JitAgreesWithTheInterpreterBitForBit) {
  int compiled = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto bytes = seed_bytes(seed, 96);
    const fuzzing::GeneratedModel g = fuzzing::generate_model(bytes.data(), bytes.size());
    model::Model m;
    try {
      m = load_model_string(g.text, "random.ode");
    } catch (const CompileError&) {
      continue;  // a constant folding to a non-finite value, say
    }
    ++compiled;
    EXPECT_EQ(fuzzing::backends_disagree(m, g.order, g.t), "")
        << "seed " << seed << ", order " << g.order << ", t " << g.t << "\n"
        << g.text;
  }
  EXPECT_GE(compiled, 5);  // the generator makes mostly valid models
}

// fuzz_expressions' first finding, the empty input: every derivative and the
// output a bare state (no auxiliary row at all). The crash was in the
// sanitizer build only (UBSan's function check reads the word before a
// JIT-compiled callee: cmake/Sanitizers.cmake); the model stays as a case.
TEST(RandomExpressions, ModelWithoutAuxiliaryRows) {
  const fuzzing::GeneratedModel g = fuzzing::generate_model(nullptr, 0);
  EXPECT_EQ(g.text,
            "model fuzz\nparam p = 0.5\nstate x = 0.5\nstate y = 0.5\nstate z = 0.5\nder x = x\nder y = x\nder z = "
            "x\noutput o = x\n");
  EXPECT_EQ(fuzzing::backends_disagree(load_model_string(g.text), g.order, g.t), "");
}

}  // namespace
}  // namespace taylorc
