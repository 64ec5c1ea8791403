// Every backend runs the augmented model: the JIT (both code shapes) and
// the generated C++ (taylorc_add_model WRT) against the interpreter, on
// Kepler and on the issue-3 ball (piecewise drag, wind table, mode,
// events), bit for bit as for plain models.
#include "compiler/backend/llvm/jit_api.hpp"
#include "sens_model_ball/ball.hpp"
#include "tests/llvm/jit_test_support.hpp"
#include "tests/sensitivity/sensitivity_support.hpp"

namespace taylorc {
namespace {

using test::compare_tapes;
using test::memory_only;
using test::tape_of;

model::Model augmented_file(const std::string& stem, const std::vector<std::string>& wrt) {
  return sensitivity::augment(load_model_file(test::model_path(stem)), wrt);
}

void expect_same_tapes(const Kernel<double>& k, const Kernel<double>& ref, int order, const std::string& what) {
  ASSERT_EQ(k.info().n_vars, ref.info().n_vars) << what;
  for (double t : {0.0, 0.375}) {
    const auto a = tape_of<double>(k, order, t);
    const auto b = tape_of<double>(ref, order, t);
    const auto c = compare_tapes(a, b, ref.info().n_vars, order);
    EXPECT_EQ(c.bitwise_equal, c.coefficients) << what << " t=" << t << ": worst " << c.worst;
  }
}

TEST(SensitivityBackends, JitMatchesTheInterpreter) {
  for (const auto& [stem, wrt] :
       {std::pair<std::string, std::vector<std::string>>{"kepler", {"x", "y", "vx", "vy", "e"}},
        {"ball", {"h", "v", "g", "c"}}}) {
    const model::Model m = augmented_file(stem, wrt);
    const auto ref = make_interpreter<double>(m);
    for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
      const auto jit = jit_compile(m, memory_only(shape, 12));
      EXPECT_EQ(jit->info().sensitivity.wrt, ref->info().sensitivity.wrt);
      expect_same_tapes(*jit, *ref, 12, stem + " " + to_string(shape));
    }
  }
}

TEST(SensitivityBackends, GeneratedCppMatchesTheInterpreter) {
  const auto gen = generated::ball::make_kernel<double>();
  const auto ref = make_interpreter<double>(augmented_file("ball", {"h", "v", "g", "c"}));
  const SensitivityInfo& a = gen->info().sensitivity;
  const SensitivityInfo& b = ref->info().sensitivity;
  EXPECT_EQ(a.wrt, b.wrt);
  EXPECT_EQ(a.n_base, b.n_base);
  EXPECT_EQ(a.first_output, b.first_output);
  ASSERT_EQ(a.resets.size(), b.resets.size());
  for (std::size_t e = 0; e < a.resets.size(); ++e) {
    ASSERT_EQ(a.resets[e].size(), b.resets[e].size());
    for (std::size_t r = 0; r < a.resets[e].size(); ++r) {
      EXPECT_EQ(a.resets[e][r].state, b.resets[e][r].state);
      EXPECT_EQ(a.resets[e][r].hdot_output, b.resets[e][r].hdot_output);
    }
  }
  for (int order : {5, 12}) expect_same_tapes(*gen, *ref, order, "generated ball");
}

}  // namespace
}  // namespace taylorc
