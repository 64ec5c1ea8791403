// Discontinuous right-hand sides (piecewise definitions, tables) with closed
// forms: without G-stop every stage takes the branch its own state selects,
// and the error is limited by the discontinuities; with G-stop the steps are
// cut at the breakpoints/knots and the error is at tolerance level.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "runtime/rk/odeint_adapter.hpp"
#include "runtime/rk/rkf_integrator.hpp"
#include "runtime/tables/table_builders.hpp"
#include "tests/rk/rk_support.hpp"

namespace taylorc::rk {
namespace {

using taylorc::testing::kStateDown;
using taylorc::testing::kTimeSwitch;
using taylorc::testing::state_down_exact;
using taylorc::testing::time_switch_exact;

struct Outcome {
  double error;
  RkResult<double> r;
  std::int64_t gstops;
};

Outcome run(const Kernel<double>& k, double tol, bool gstop, double t_end, double exact,
            const std::shared_ptr<const tables::Table>& table = nullptr) {
  RkfIntegrator<double> rkf(k, rk_test::tolerance(tol, gstop));
  if (table) rkf.set_table(0, table);
  Outcome out;
  out.r = rkf.propagate_until(t_end);
  EXPECT_EQ(out.r.status, IntegratorStatus::Success);
  out.error = std::abs(rkf.state()[0] - exact);
  out.gstops = rkf.gstop_count(EventKind::piecewise) + rkf.gstop_count(EventKind::table);
  return out;
}

void report(const char* name, double tol, const Outcome& with, const Outcome& without) {
  std::printf(
      "  %s tol %.0e: G-stop error %.2e (%lld steps, %lld rejected, %lld RHS, %lld of them locating, %lld G-stops)\n"
      "  %*s without     error %.2e (%lld steps, %lld rejected, %lld RHS)\n",
      name, tol, with.error, static_cast<long long>(with.r.n_steps), static_cast<long long>(with.r.n_rejected),
      static_cast<long long>(with.r.n_rhs), static_cast<long long>(with.r.n_locate_rhs),
      static_cast<long long>(with.gstops), static_cast<int>(std::string(name).size()), "", without.error,
      static_cast<long long>(without.r.n_steps), static_cast<long long>(without.r.n_rejected),
      static_cast<long long>(without.r.n_rhs));
}

TEST(RkfDiscontinuous, TimeSwitchGstopAtToleranceWithoutLimitedByTheJumps) {
  const auto k = rk_test::kernel_from(kTimeSwitch);
  const double t_end = 5.0, exact = time_switch_exact(t_end);
  for (double tol : {1e-8, 1e-12}) {
    const Outcome with = run(*k, tol, true, t_end, exact);
    const Outcome without = run(*k, tol, false, t_end, exact);
    report("time switch", tol, with, without);
    EXPECT_EQ(with.gstops, 2);
    EXPECT_EQ(without.gstops, 0);
    EXPECT_LT(with.error, 100 * tol);  // the local errors of ~100 steps
    EXPECT_GT(without.error, 100 * with.error);
    EXPECT_GT(without.r.n_rejected, with.r.n_rejected);  // the controller fights the jumps
  }
}

TEST(RkfDiscontinuous, StateSwitchDownwards) {
  const auto k = rk_test::kernel_from(kStateDown);
  const double t_end = 3.0, exact = state_down_exact(t_end);
  for (double tol : {1e-8, 1e-12}) {
    const Outcome with = run(*k, tol, true, t_end, exact);
    const Outcome without = run(*k, tol, false, t_end, exact);
    report("state switch", tol, with, without);
    EXPECT_EQ(with.gstops, 1);
    EXPECT_LT(with.error, 100 * tol);
    EXPECT_GT(without.error, 100 * with.error);
  }
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  ASSERT_EQ(rkf.propagate_until(t_end).status, IntegratorStatus::Success);
  ASSERT_EQ(rkf.event_log().size(), 1u);
  const auto& e = rkf.event_log()[0];
  EXPECT_EQ(e.kind, EventKind::piecewise);
  EXPECT_EQ(e.from, 1);
  EXPECT_EQ(e.to, 0);
  EXPECT_EQ(e.crossing, -1);
  EXPECT_NEAR(e.t, std::log(4.0), 1e-10);  // x(t) is off by its global error, ~2e-11
  EXPECT_EQ(rkf.branch(0), 0);
}

TEST(RkfDiscontinuous, BackwardThroughTheTimeSwitch) {
  const auto k = rk_test::kernel_from(kTimeSwitch);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  rkf.set_time(5.0);
  rkf.set_state(Vector<double>::Constant(1, time_switch_exact(5.0)));
  const auto r = rkf.propagate_until(0.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_LT(std::abs(rkf.state()[0]), 1e-9);
  ASSERT_EQ(rkf.event_log().size(), 2u);
  EXPECT_NEAR(rkf.event_log()[0].t, 2.0, 1e-12);
  EXPECT_EQ(rkf.event_log()[0].from, 2);
  EXPECT_EQ(rkf.event_log()[0].to, 1);
  EXPECT_NEAR(rkf.event_log()[1].t, 1.0, 1e-12);
  EXPECT_EQ(rkf.event_log()[1].to, 0);
  EXPECT_EQ(rkf.event_log()[1].crossing, 1);  // t - 1 goes up in time
}

TEST(RkfDiscontinuous, InitialBranchOnABreakpointFollowsTheMotion) {
  const char* src = R"(model on_breakpoint
param r = 1
state x = 1
der x = piecewise(x) {
    < 1 : 3 * r
    else : 2 * r
}
)";
  const auto k = rk_test::kernel_from(src);
  RkfIntegrator<double> up(*k, rk_test::tolerance(1e-12));
  ASSERT_EQ(up.propagate_until(1.0).status, IntegratorStatus::Success);
  EXPECT_EQ(up.branch(0), 1);
  EXPECT_NEAR(up.state()[0], 3.0, 1e-13);
  EXPECT_TRUE(up.event_log().empty());
  RkfIntegrator<double> down(*k, rk_test::tolerance(1e-12));
  down.set_params(std::vector<double>{-1.0});
  ASSERT_EQ(down.propagate_until(1.0).status, IntegratorStatus::Success);
  EXPECT_EQ(down.branch(0), 0);
  EXPECT_NEAR(down.state()[0], -2.0, 1e-13);
  EXPECT_TRUE(down.event_log().empty());
}

// A step table in x: x' = w(x) (1 + x), w = 1, 2, 0.5 on [0,1), [1,2),
// [2,3], held 0.5 above: 1 + x = (1 + x_i) e^{w_i (t - t_i)}.
const char* kStepTable = R"(model step_table
state x = 0
table w(x)
der x = w(x) * (1 + x)
)";
std::shared_ptr<const tables::Table> step_table() {
  Eigen::VectorXd knots(4);
  knots << 0, 1, 2, 3;
  tables::SegmentCoefficients c = tables::SegmentCoefficients::Zero(3, 4);
  c(0, 0) = 1;
  c(1, 0) = 2;
  c(2, 0) = 0.5;
  return std::make_shared<const tables::Table>(knots, c);
}
double step_table_exact(double t) {
  const double w[3] = {1, 2, 0.5};
  double t0 = 0, x0 = 0;
  for (int i = 0; i < 3; ++i) {
    const double dt = std::log((2.0 + i) / (1.0 + i)) / w[i];  // from x = i to x = i + 1
    if (t < t0 + dt) return (1 + x0) * std::exp(w[i] * (t - t0)) - 1;
    t0 += dt;
    x0 = i + 1;
  }
  return 4 * std::exp(0.5 * (t - t0)) - 1;
}

TEST(RkfDiscontinuous, TableKnotsAreGstops) {
  const auto k = rk_test::kernel_from(kStepTable);
  const double t_end = 3.0, exact = step_table_exact(t_end);
  for (double tol : {1e-8, 1e-12}) {
    const Outcome with = run(*k, tol, true, t_end, exact, step_table());
    const Outcome without = run(*k, tol, false, t_end, exact, step_table());
    report("step table", tol, with, without);
    EXPECT_EQ(with.gstops, 3);
    EXPECT_LT(with.error, 30 * tol * exact);
    EXPECT_GT(without.error, 100 * with.error);
  }
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  rkf.set_table("w", tables::Table(*step_table()));
  ASSERT_EQ(rkf.propagate_until(t_end).status, IntegratorStatus::Success);
  // Segments 0 -> 1 -> 2 -> 3 (above the last knot), in time order.
  ASSERT_EQ(rkf.event_log().size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rkf.event_log()[static_cast<std::size_t>(i)].from, i);
    EXPECT_EQ(rkf.event_log()[static_cast<std::size_t>(i)].to, i + 1);
    EXPECT_EQ(rkf.event_name(rkf.event_log()[static_cast<std::size_t>(i)]), "w");
  }
  EXPECT_EQ(rkf.segment(0), 3);
}

TEST(RkfDiscontinuous, MissingTableIsAnError) {
  const auto k = rk_test::kernel_from(kStepTable);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  EXPECT_THROW(rkf.propagate_until(1.0), std::logic_error);
}

TEST(RkfDiscontinuous, LinearTableOfTimeIntegratesExactly) {
  // x' = s(t), s piecewise linear (kinks at the knots): x(T) = integral.
  const char* src = "model tab\nstate x = 0\ntable s(t)\nder x = s(t)\n";
  const auto k = rk_test::kernel_from(src);
  Eigen::VectorXd x(6), y(6);
  x << 0, 0.7, 1.1, 2.0, 2.5, 3.3;
  y << 1, -2, 0.5, 3, -1, 0.2;
  auto s = std::make_shared<const tables::Table>(tables::linear_table(x, y));
  const double exact = s->integral(0, 4.0);
  const Outcome with = run(*k, 1e-12, true, 4.0, exact, s);
  const Outcome without = run(*k, 1e-12, false, 4.0, exact, s);
  report("linear table of t", 1e-12, with, without);
  EXPECT_EQ(with.gstops, 5);     // t = 0 starts on the first knot, moving up: segment 0
  EXPECT_LT(with.error, 1e-13);  // polynomial between the knots: exact to rounding
  EXPECT_GT(without.error, 100 * std::max(with.error, 1e-16));
}

TEST(RkfDiscontinuous, OdeintStepsOverTheJumpsLikeRkfWithoutGstop) {
  const auto k = rk_test::kernel_from(kTimeSwitch);
  const double t_end = 5.0, exact = time_switch_exact(t_end);
  for (OdeintMethod m : {OdeintMethod::dopri5, OdeintMethod::fehlberg78}) {
    OdeintOptions<double> o;
    o.tol_abs = o.tol_rel = 1e-12;
    OdeintIntegrator<double> ode(*k, m, o);
    const auto r = ode.propagate_until(t_end);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    const double err = std::abs(ode.state()[0] - exact);
    std::printf("  time switch, %s tol 1e-12: error %.2e (%lld steps, %lld RHS)\n", to_string(m), err,
                static_cast<long long>(r.n_steps), static_cast<long long>(r.n_rhs));
    // No G-stop: the controller alone fights the jumps (dopri5 by many
    // small steps, rkf78 less successfully); only finite and reported here.
    EXPECT_TRUE(std::isfinite(err));
  }
}

}  // namespace
}  // namespace taylorc::rk
