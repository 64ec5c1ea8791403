// Every elementary function's Taylor coefficients, through the whole
// pipeline (parse, check, lower, decompose, interpret), against the
// independent jet oracle, to order 30, in double, long double and __float128.
#include <gtest/gtest.h>

#include <cmath>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "tests/compiler/oracle_cases.hpp"

namespace taylorc::testing {
namespace {

constexpr int kOrder = 30;

template <class T>
long double to_ld(T v) {
  return static_cast<long double>(v);
}

// Largest error of coefficient k relative to max(|want_k|, scale_k), where
// scale_k = max_j |want_j| r^(k-j) bounds the size of the terms that form
// coefficient k for a series of radius 1/r: pure relative error for
// coefficients that are not cancellations of much larger terms.
template <class T>
double max_relative_error(const std::vector<T>& got, const Jet<T>& want) {
  long double worst = 0.0L;
  long double envelope = 0.0L;
  for (std::size_t k = 0; k < got.size(); ++k) {
    envelope = std::max(envelope * 0.5L, std::fabs(to_ld(want[k])));
    const long double denom = std::max(std::fabs(to_ld(want[k])), envelope);
    const long double err = std::fabs(to_ld(got[k]) - to_ld(want[k]));
    if (denom > 0) worst = std::max(worst, err / denom);
  }
  return static_cast<double>(worst);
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
  kernel->initial_state(nullptr, x0.data());
  EXPECT_EQ(to_ld(x0[0]), to_ld(T(c.x0)));
  tape[0] = x0[0];
  tape[static_cast<std::size_t>(stride)] = x0[1];
  const T t0 = T(0.25);
  StepInputs<T> in;
  in.t = t0;
  kernel->jet(tape.data(), kOrder, in);

  const auto want = oracle_series<T>(c.name, kOrder, t0);
  ASSERT_EQ(want.size(), 3u);
  auto row = [&](int v) { return std::vector<T>(tape.begin() + v * stride, tape.begin() + (v + 1) * stride); };
  EXPECT_LE(max_relative_error(row(0), want[0]), tolerance) << "state x";
  EXPECT_LE(max_relative_error(row(1), want[1]), tolerance) << "state y";
  EXPECT_LE(max_relative_error(row(info.output_var.at(0)), want[2]), tolerance) << "output o";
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
    if (k > 0) EXPECT_NEAR(l[k], (k % 2 == 1 ? 1.0 : -1.0) / static_cast<double>(k), 1e-15);
  }
  // x' = x, x(0) = 1 -> e^t.
  auto sol = picard<double>(n, 0.0, {1.0}, [](const Jet<double>&, const std::vector<Jet<double>>& x) {
    return std::vector<Jet<double>>{x[0]};
  });
  for (std::size_t k = 0; k <= n; ++k) EXPECT_NEAR(sol[0][k], e[k], 1e-16);
}

}  // namespace
}  // namespace taylorc::testing
