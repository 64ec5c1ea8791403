// The request: names resolved (states, params, array elements, whole
// arrays), the augmented model's layout, and a clear error for every bad
// name.
#include "tests/sensitivity/sensitivity_support.hpp"

namespace taylorc {
namespace {

using sensitivity_test::augmented;

constexpr const char* kModel = R"(
model request
const c = 2
param mu = 1
param w[3] = [1, 2, 3]
mode m = 0
table drag(v)
state x = mu
state y = w[1]
let r = x + y
der x = y * c + drag(x)
der y = -x * w[0] * m
output energy = r
event flip: x - 3 up -> m = 1
)";

std::string error_of(const std::vector<std::string>& wrt) {
  try {
    augmented(kModel, wrt);
  } catch (const sensitivity::RequestError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SensitivityRequest, ResolvesStatesParamsAndArrayElements) {
  const model::Model m = augmented(kModel, {"x", "mu", "w[1]"});
  ASSERT_EQ(m.sensitivity.wrt, (std::vector<std::string>{"x", "mu", "w[1]"}));
  EXPECT_EQ(m.sensitivity.n_base, 2);
  ASSERT_EQ(m.states.size(), 2u + 2u * 3u);
  EXPECT_EQ(m.states[static_cast<std::size_t>(m.sensitivity.state(1, 2))].name, "d(y)/d(w[1])");
  // A whole array: each element.
  EXPECT_EQ(augmented(kModel, {"w"}).sensitivity.wrt, (std::vector<std::string>{"w[0]", "w[1]", "w[2]"}));
  // The user's outputs come first; the jump's inputs after them.
  EXPECT_EQ(m.sensitivity.first_output, 1);
  EXPECT_EQ(m.outputs[0].name, "energy");
  // One switching function for the table, one for the event, each with
  // 3 D_j g rows and gdot.
  EXPECT_EQ(m.outputs.size(), 1u + 2u * 4u);
  EXPECT_EQ(augmented(kModel, {}).states.size(), 2u);
}

TEST(SensitivityRequest, InitialValuesAreDifferentiated) {
  const auto k = make_interpreter<double>(augmented(kModel, {"mu", "w[1]", "y"}));
  std::vector<double> x(static_cast<std::size_t>(k->info().n_states));
  const std::vector<double> p = k->info().default_params;
  k->initial_state(p.data(), x.data());
  const SensitivityInfo& s = k->info().sensitivity;
  EXPECT_EQ(x[static_cast<std::size_t>(s.state(0, 0))], 1.0);  // dx0/dmu
  EXPECT_EQ(x[static_cast<std::size_t>(s.state(0, 1))], 0.0);
  EXPECT_EQ(x[static_cast<std::size_t>(s.state(1, 1))], 1.0);  // dy0/dw[1]
  EXPECT_EQ(x[static_cast<std::size_t>(s.state(1, 2))], 1.0);  // dy0/dy0
  EXPECT_EQ(x[static_cast<std::size_t>(s.state(0, 2))], 0.0);
}

TEST(SensitivityRequest, BadNamesAreClearErrors) {
  EXPECT_EQ(error_of({"nope"}),
            "unknown name 'nope' in model request; sensitivities are taken with respect to states (their initial "
            "values), params and table knot values T[k]");
  EXPECT_NE(error_of({"c"}).find("'c' is a const (folded at compile time: declare it a param)"), std::string::npos);
  EXPECT_NE(error_of({"r"}).find("'r' is a let"), std::string::npos);
  EXPECT_NE(error_of({"m"}).find("'m' is a mode (discrete)"), std::string::npos);
  EXPECT_NE(error_of({"energy"}).find("'energy' is an output"), std::string::npos);
  EXPECT_NE(error_of({"drag"}).find("'drag' is a table (its knot values are T[0], T[1], ...)"), std::string::npos);
  EXPECT_EQ(error_of({"drag[3]"}), "(no error)");  // a knot value: the count is run-time data
  EXPECT_EQ(error_of({"drag[1]", "drag[1]"}), "'drag[1]' is requested twice");
  EXPECT_EQ(error_of({"drag[x]"}), "'drag[x]': the index must be a non-negative integer");
  EXPECT_NE(error_of({"t"}).find("'t' is the time"), std::string::npos);
  EXPECT_EQ(error_of({"mu", "mu"}), "'mu' is requested twice");
  EXPECT_EQ(error_of({"w", "w[2]"}), "'w[2]' is requested twice");
  EXPECT_EQ(error_of({"w[3]"}), "'w[3]' is out of range (w has 3 elements)");
  EXPECT_EQ(error_of({"mu[0]"}), "'mu[0]': param 'mu' is not an array");
  EXPECT_EQ(error_of({"x[0]"}), "'x[0]': state 'x' is not an array");
  EXPECT_EQ(error_of({"w[-1]"}), "'w[-1]': the index must be a non-negative integer");
  EXPECT_THROW(sensitivity::split_list("x,,y"), sensitivity::RequestError);
  EXPECT_EQ(sensitivity::split_list(" x, y ,mu"), (std::vector<std::string>{"x", "y", "mu"}));
}

}  // namespace
}  // namespace taylorc
