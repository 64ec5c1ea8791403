// Every elementary function's Taylor coefficients, through the whole
// pipeline (parse, check, lower, decompose, interpret), against the
// independent jet oracle, to order 30, in double, long double and __float128.
#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <map>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "tests/compiler/oracle_cases.hpp"

namespace taylorc::testing {
namespace {

constexpr int kOrder = 30;
using Exact = boost::multiprecision::cpp_bin_float_50;

// The exact value rounded to T (__float128 has no conversion from Exact:
// sum three doubles, which carry 159 bits).
template <class T>
T round_to(const Exact& v) {
  const double hi = static_cast<double>(v);
  const double mid = static_cast<double>(v - hi);
  const double lo = static_cast<double>(v - hi - mid);
  if constexpr (std::is_same_v<T, double>) return hi;
  else if constexpr (std::is_same_v<T, long double>) return static_cast<long double>(v);
  else return T(hi) + T(mid) + T(lo);
}

// The oracle's series of x, y and the output, once per case.
const std::vector<Jet<Exact>>& oracle(const OracleCase& c) {
  static std::map<std::string, std::vector<Jet<Exact>>> cache;
  auto it = cache.find(c.name);
  if (it == cache.end()) it = cache.emplace(c.name, oracle_series<Exact>(c.name, kOrder, Exact(0.25))).first;
  return it->second;
}

// Coefficient k of every row is compared relative to the scale of order k in
// the system, S_k = max over the rows of |want_k|: a coefficient that is a
// cancellation of terms of size S_k cannot be more accurate than eps S_k, in
// any implementation.
template <class T>
double max_error(const std::vector<std::vector<T>>& got, const std::vector<Jet<Exact>>& want) {
  double worst = 0.0;
  for (std::size_t k = 0; k <= static_cast<std::size_t>(kOrder); ++k) {
    Exact scale = 0;
    for (const auto& w : want) scale = std::max(scale, Exact(abs(w[k])));
    for (std::size_t r = 0; r < want.size(); ++r) {
      const Exact err = abs(Exact(round_to<T>(want[r][k]) - got[r][k]));
      // round_to's own error is below T's epsilon; compare in T's terms.
      if (scale > 0) worst = std::max(worst, static_cast<double>(err / scale));
    }
  }
  return worst;
}

template <class T>
void check_case(const OracleCase& c, double tolerance) {
  SCOPED_TRACE(c.name);
  const model::Model m = load_model_string(c.ode, std::string(c.name) + ".ode");
  const auto kernel = make_interpreter<T>(m);
  const KernelInfo& info = kernel->info();
  const int stride = kOrder + 1;
  std::vector<T> tape(static_cast<std::size_t>(info.n_vars * stride));
  std::vector<T> x0(2);
  const std::vector<T> params(info.default_params.begin(), info.default_params.end());  // p
  kernel->initial_state(params.data(), x0.data());
  EXPECT_TRUE(x0[0] == T(c.x0) && x0[1] == T(c.y0));
  tape[0] = x0[0];
  tape[static_cast<std::size_t>(stride)] = x0[1];
  StepInputs<T> in;
  in.t = T(0.25);
  in.params = params.data();
  kernel->jet(tape.data(), kOrder, in);

  auto row = [&](int v) { return std::vector<T>(tape.begin() + v * stride, tape.begin() + (v + 1) * stride); };
  const double err = max_error<T>({row(0), row(1), row(info.output_var.at(0))}, oracle(c));
  EXPECT_LE(err, tolerance);
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", err);
  ::testing::Test::RecordProperty("max_error", text);
}

class JetOracle : public ::testing::TestWithParam<OracleCase> {};

TEST_P(JetOracle, Double) { check_case<double>(GetParam(), 1e-13); }
TEST_P(JetOracle, LongDouble) { check_case<long double>(GetParam(), 1e-16); }
#ifdef TAYLORC_HAS_FLOAT128
TEST_P(JetOracle, Float128) { check_case<__float128>(GetParam(), 1e-30); }
#endif

INSTANTIATE_TEST_SUITE_P(ElementaryFunctions, JetOracle, ::testing::ValuesIn(oracle_cases()),
                         [](const auto& info) { return std::string(info.param.name); });

// The oracle itself must be right: closed-form series.
TEST(JetOracleSelfCheck, ClosedForms) {
  const std::size_t n = 12;
  const auto t = Jet<double>::variable(n, 0.0);
  const auto e = exp(t);
  const auto s = sin(t);
  const auto l = log(t + 1.0);
  double fact = 1.0;
  for (std::size_t k = 0; k <= n; ++k) {
    if (k > 0) fact *= static_cast<double>(k);
    EXPECT_NEAR(e[k], 1.0 / fact, 1e-16);
    EXPECT_NEAR(s[k], k % 2 == 0 ? 0.0 : ((k / 2) % 2 == 0 ? 1.0 : -1.0) / fact, 1e-16);
    if (k > 0) {
      EXPECT_NEAR(l[k], (k % 2 == 1 ? 1.0 : -1.0) / static_cast<double>(k), 1e-15);
    }
  }
  // x' = x, x(0) = 1 -> e^t.
  auto sol = picard<double>(n, 0.0, {1.0}, [](const Jet<double>&, const std::vector<Jet<double>>& x) {
    return std::vector<Jet<double>>{x[0]};
  });
  for (std::size_t k = 0; k <= n; ++k) EXPECT_NEAR(sol[0][k], e[k], 1e-16);
}

}  // namespace
}  // namespace taylorc::testing
