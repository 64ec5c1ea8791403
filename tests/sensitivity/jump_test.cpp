// The jump of the sensitivities at switches and events (saltation):
// the bouncing ball's impact time, apex time and apex height against their
// closed forms, a piecewise model across its breakpoint against the closed
// form and finite differences, and what the variational system without the
// jump gets wrong.
#include <cmath>

#include "runtime/rk/rkf_integrator.hpp"
#include "tests/sensitivity/sensitivity_support.hpp"

namespace taylorc {
namespace {

using sensitivity_test::fly;
using sensitivity_test::interpreter;
using sensitivity_test::rel;

// Thrown down from h0 = 10 at v0 = -1; the impact reverses v with
// restitution e; the flight stops at the apex after it.
constexpr const char* kBall = R"(
model ball
param g = 9.81
param e = 0.8
state h = 10
state v = -1
der h = v
der v = -g
event impact: h down -> v = -e * v
event apex: v down -> stop
)";
constexpr const char* kBallToImpact = R"(
model ball
param g = 9.81
state h = 10
state v = -1
der h = v
der v = -g
event impact: h down -> stop
)";

struct BallClosedForm {
  double h0 = 10, v0 = -1, g = 9.81, e = 0.8;
  double vi() const { return std::sqrt(v0 * v0 + 2 * g * h0); }
  double t1() const { return (v0 + vi()) / g; }
  double T() const { return (v0 + (1 + e) * vi()) / g; }
  double H() const { return e * e * vi() * vi() / (2 * g); }
  // d/d(h0, v0, g, e)
  std::array<double, 4> dvi() const { return {g / vi(), v0 / vi(), h0 / vi(), 0}; }
  std::array<double, 4> dt1() const {
    const auto d = dvi();
    return {d[0] / g, (1 + d[1]) / g, d[2] / g - t1() / g, 0};
  }
  std::array<double, 4> dT() const {
    const auto d = dvi();
    return {(1 + e) * d[0] / g, (1 + (1 + e) * d[1]) / g, (1 + e) * d[2] / g - T() / g, vi() / g};
  }
  std::array<double, 4> dH() const {
    return {e * e, e * e * v0 / g, -e * e * v0 * v0 / (2 * g * g), e * vi() * vi() / g};
  }
};

TEST(BallSensitivities, ImpactTimeMatchesTheClosedForm) {
  const auto k = interpreter<double>(kBallToImpact, {"h", "v", "g"});
  TaylorIntegrator<double> ti(*k, sensitivity_test::tolerance(1e-15));
  ASSERT_EQ(ti.propagate_until(10.0).status, IntegratorStatus::Stopped);
  const BallClosedForm c;
  EXPECT_LT(rel(ti.time(), c.t1()), 1e-14);
  const auto& jump = ti.events().last_jump();
  ASSERT_TRUE(jump.have_dtau);
  const SensitivityMatrix<double> S = sensitivity_matrix<double>(k->info(), ti.state());
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(rel(jump.dtau[static_cast<std::size_t>(j)], c.dt1()[static_cast<std::size_t>(j)]), 1e-13) << j;
    // The final state's total derivatives: h(t1) = 0 for every w, v(t1) = -vi.
    EXPECT_LT(std::abs(S(0, j)), 1e-13) << j;
    EXPECT_LT(rel(S(1, j), -c.dvi()[static_cast<std::size_t>(j)]), 1e-13) << j;
  }
}

TEST(BallSensitivities, ApexTimeAndHeightAfterTheImpactMatchTheClosedForm) {
  const auto k = interpreter<double>(kBall, {"h", "v", "g", "e"});
  TaylorIntegrator<double> ti(*k, sensitivity_test::tolerance(1e-15));
  ASSERT_EQ(ti.propagate_until(10.0).status, IntegratorStatus::Stopped);
  const BallClosedForm c;
  EXPECT_LT(rel(ti.time(), c.T()), 1e-14);
  EXPECT_LT(rel(ti.state()[0], c.H()), 1e-14);
  const SensitivityMatrix<double> S = sensitivity_matrix<double>(k->info(), ti.state());
  const auto& jump = ti.events().last_jump();
  for (int j = 0; j < 4; ++j) {
    EXPECT_LT(rel(S(0, j), c.dH()[static_cast<std::size_t>(j)]), 1e-13) << "dH/dw" << j << " " << S(0, j);
    EXPECT_LT(std::abs(S(1, j)), 1e-13) << "v = 0 at every apex";
    EXPECT_LT(rel(jump.dtau[static_cast<std::size_t>(j)], c.dT()[static_cast<std::size_t>(j)]), 1e-13) << j;
  }
}

// RKF5(6) with G-stop fires through the same discontinuity layer: the
// same jumps, to its own accuracy.
TEST(BallSensitivities, RkfWithGstopGetsTheSameJumps) {
  const auto k = interpreter<double>(kBall, {"h", "v", "g", "e"});
  rk::RkOptions<double> o;
  o.tol_abs = o.tol_rel = 1e-13;
  rk::RkfIntegrator<double> rkf(*k, o);
  ASSERT_EQ(rkf.propagate_until(10.0).status, IntegratorStatus::Stopped);
  const SensitivityMatrix<double> S = sensitivity_matrix<double>(k->info(), rkf.state());
  const BallClosedForm c;
  for (int j = 0; j < 4; ++j)
    EXPECT_LT(rel(S(0, j), c.dH()[static_cast<std::size_t>(j)]), 1e-9) << "dH/dw" << j << " " << S(0, j);
}

TEST(BallSensitivities, WithoutTheJumpTheGradientIsWrong) {
  const auto k = interpreter<double>(kBall, {"h", "v", "g", "e"});
  const Vector<double> x = fly<double>(*k, 10.0, 1e-15, {}, {}, nullptr, /*jumps=*/false);
  const SensitivityMatrix<double> S = sensitivity_matrix<double>(k->info(), x);
  const BallClosedForm c;
  // The reset's Jacobian alone misses the impact time's dependence on h0
  // and g: dH/dh0 and dH/dg are far off. dH/de comes out right, as the
  // impact time does not depend on e (nothing to miss).
  EXPECT_GT(rel(S(0, 0), c.dH()[0]), 0.1) << S(0, 0) << " vs " << c.dH()[0];
  EXPECT_GT(rel(S(0, 2), c.dH()[2]), 0.1) << S(0, 2) << " vs " << c.dH()[2];
  EXPECT_LT(rel(S(0, 3), c.dH()[3]), 1e-13);
  RecordProperty("dH_dh0_without_jump", sensitivity_test::sci(S(0, 0)));
}

// x' = a x below 1, b above: x0 e^{a t} reaches 1 at t1 = ln(1/x0)/a, then
// x(T) = 1 + b (T - t1).
constexpr const char* kPiecewise = R"(
model pw
param a = 0.5
param b = 2.0
state x = 0.5
der x = piecewise(x) { < 1 : a * x  else : b }
)";

TEST(PiecewiseSensitivities, AcrossTheBreakpointMatchClosedFormAndDifferences) {
  const double a = 0.5, b = 2.0, x0 = 0.5, T = 3.0, t1 = std::log(1 / x0) / a;
  const auto k = interpreter<double>(kPiecewise, {"x", "a", "b"});
  const Vector<double> xT = fly<double>(*k, T, 1e-15);
  EXPECT_LT(rel(xT[0], 1 + b * (T - t1)), 1e-14);
  const SensitivityMatrix<double> S = sensitivity_matrix<double>(k->info(), xT);
  EXPECT_LT(rel(S(0, 0), b / (a * x0)), 1e-13);
  EXPECT_LT(rel(S(0, 1), b * std::log(1 / x0) / (a * a)), 1e-13);
  EXPECT_LT(rel(S(0, 2), T - t1), 1e-13);

  // Central differences of plain long double flights.
  const auto plain = interpreter<long double>(kPiecewise);
  const long double h = 1e-6L;
  const std::vector<long double> p = {0.5L, 2.0L};
  const auto at = [&](std::vector<long double> pp, long double x) {
    return fly<long double>(*plain, 3.0L, 1e-19L, pp, {x})[0];
  };
  const double fd_x = static_cast<double>((at(p, 0.5L + h) - at(p, 0.5L - h)) / (2 * h));
  const double fd_a = static_cast<double>((at({0.5L + h, 2.0L}, 0.5L) - at({0.5L - h, 2.0L}, 0.5L)) / (2 * h));
  EXPECT_LT(rel(S(0, 0), fd_x), 1e-8) << fd_x;
  EXPECT_LT(rel(S(0, 1), fd_a), 1e-8) << fd_a;

  // Without the jump: S' = a S then 0, so dx/dx0 = 1/x0 (2 instead of 8).
  const SensitivityMatrix<double> naive =
      sensitivity_matrix<double>(k->info(), fly<double>(*k, T, 1e-15, {}, {}, nullptr, false));
  EXPECT_LT(rel(naive(0, 0), 1 / x0), 1e-13);
  EXPECT_GT(rel(naive(0, 0), b / (a * x0)), 0.5);
}

}  // namespace
}  // namespace taylorc
