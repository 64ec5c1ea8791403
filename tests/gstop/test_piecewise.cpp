// Piecewise right-hand sides with closed-form solutions, integrated across
// their breakpoints with and without G-stop; initial branches.
#include <cmath>

#include "tests/gstop/gstop_support.hpp"

namespace taylorc {
namespace {

using gstop_test::kernel_from;
using gstop_test::tolerance;
using testing::kStateDown;
using testing::kTimeSwitch;
using testing::time_switch_exact;

// x' = 1 (t < 1), 2t (1 <= t < 2), -x (t >= 2), x(0) = 0:
// x = t, then t^2 (x(2) = 4), then 4 e^-(t-2).

double run_to(const Kernel<double>& k, double t_end, bool gstop, IntegratorStatus* status = nullptr,
              std::int64_t* gstops = nullptr) {
  TaylorOptions<double> o = tolerance(1e-15);
  o.events.gstop = gstop;
  TaylorIntegrator<double> ti(k, o);
  const auto r = ti.propagate_until(t_end);
  if (status) *status = r.status;
  if (gstops) *gstops = ti.gstop_count(EventKind::piecewise);
  return ti.state()[0];
}

TEST(Piecewise, TimeArgumentAcrossBreakpointsMatchesClosedForm) {
  const auto k = kernel_from(kTimeSwitch);
  for (double t_end : {0.5, 1.5, 3.0, 5.0}) {
    IntegratorStatus status;
    std::int64_t gstops = 0;
    const double x = run_to(*k, t_end, true, &status, &gstops);
    ASSERT_EQ(status, IntegratorStatus::Success);
    EXPECT_LT(std::abs(x - time_switch_exact(t_end)), 1e-13) << "t = " << t_end;
    EXPECT_EQ(gstops, (t_end > 1) + (t_end > 2)) << t_end;
  }
}

TEST(Piecewise, WithoutGstopTheErrorIsOrdersOfMagnitudeLarger) {
  const auto k = kernel_from(kTimeSwitch);
  const double t_end = 5.0, exact = time_switch_exact(t_end);
  IntegratorStatus s1, s2;
  std::int64_t gstops_off = -1;
  const double with = std::abs(run_to(*k, t_end, true, &s1) - exact);
  const double without = std::abs(run_to(*k, t_end, false, &s2, &gstops_off) - exact);
  ASSERT_EQ(s1, IntegratorStatus::Success);
  ASSERT_EQ(s2, IntegratorStatus::Success);
  EXPECT_EQ(gstops_off, 0);
  EXPECT_LT(with, 1e-13);
  EXPECT_GT(without, 1e6 * std::max(with, 1e-16)) << "with " << with << " without " << without;
  RecordProperty("error_with_gstop", std::to_string(with));
  RecordProperty("error_without_gstop", std::to_string(without));
}

// State argument, crossing upwards: x' = 1 + x (x < 1), 2 (else), x(0) = 0:
// x = e^t - 1 up to t = ln 2, then 1 + 2 (t - ln 2).
const char* kStateUp = R"(model state_up
state x = 0
der x = piecewise(x) {
    < 1 : 1 + x
    else : 2
}
)";

TEST(Piecewise, StateArgumentCrossingsMatchClosedForm) {
  const double T = 3.0;
  {
    const auto k = kernel_from(kStateUp);
    IntegratorStatus status;
    const double x = run_to(*k, T, true, &status);
    ASSERT_EQ(status, IntegratorStatus::Success);
    EXPECT_LT(std::abs(x - (1.0 + 2.0 * (T - std::log(2.0)))), 1e-13);
    const double without = run_to(*k, T, false);
    EXPECT_GT(std::abs(without - (1.0 + 2.0 * (T - std::log(2.0)))), 1e-9);
  }
  {
    const auto k = kernel_from(kStateDown);
    TaylorIntegrator<double> ti(*k, tolerance(1e-15));
    const auto r = ti.propagate_until(T);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    EXPECT_LT(std::abs(ti.state()[0] - (0.5 - (T - std::log(4.0)))), 1e-13);
    ASSERT_EQ(ti.event_log().size(), 1u);
    const auto& e = ti.event_log()[0];
    EXPECT_EQ(e.kind, EventKind::piecewise);
    EXPECT_EQ(e.from, 1);
    EXPECT_EQ(e.to, 0);
    EXPECT_EQ(e.crossing, -1);
    EXPECT_LT(std::abs(e.t - std::log(4.0)), 1e-14);
  }
}

// Three definitions on the same argument, two on the same points (the
// engine searches a shared point once, HORUS's atmosphere): x' = 1 + x up
// to x = 1 (t1 = ln 2), then 3 up to x = 3 (t2 = t1 + 2/3), then 8.
const char* kSharedPoints = R"(model shared_points
state x = 0
let a = piecewise(x) {
    < 1 : 1 + x
    else : 2
}
let b = piecewise(x) {
    < 1 : 0
    else : 1
}
let c = piecewise(x) {
    < 1 : 0
    < 3 : 0
    else : 5
}
der x = a + b + c
)";

TEST(Piecewise, DefinitionsOnTheSamePointsSwitchTogether) {
  const auto k = kernel_from(kSharedPoints);
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const double T = 2.0, t1 = std::log(2.0), t2 = t1 + 2.0 / 3.0;
  const auto r = ti.propagate_until(T);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_LT(std::abs(ti.state()[0] - (3.0 + 8.0 * (T - t2))), 1e-13);
  const auto& log = ti.event_log();
  ASSERT_EQ(log.size(), 4u);
  for (int i = 0; i < 3; ++i) {  // all three at x = 1, in index order
    EXPECT_EQ(log[static_cast<std::size_t>(i)].index, i);
    EXPECT_EQ(log[static_cast<std::size_t>(i)].to, 1);
    EXPECT_LT(std::abs(log[static_cast<std::size_t>(i)].t - t1), 1e-14);
  }
  EXPECT_EQ(log[3].index, 2);
  EXPECT_EQ(log[3].to, 2);
  EXPECT_LT(std::abs(log[3].t - t2), 1e-14);
  EXPECT_EQ(ti.branch(0), 1);
  EXPECT_EQ(ti.branch(1), 1);
  EXPECT_EQ(ti.branch(2), 2);
}

TEST(Piecewise, BackwardIntegrationSwitchesTheOtherWay) {
  // From t = 5 back to 0 through both breakpoints of the time switch.
  const auto k = kernel_from(kTimeSwitch);
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  ti.set_time(5.0);
  Vector<double> x(1);
  x << time_switch_exact(5.0);
  ti.set_state(x);
  const auto r = ti.propagate_until(0.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_LT(std::abs(ti.state()[0]), 1e-13);
  ASSERT_EQ(ti.event_log().size(), 2u);
  EXPECT_NEAR(ti.event_log()[0].t, 2.0, 1e-15);
  EXPECT_EQ(ti.event_log()[0].from, 2);
  EXPECT_EQ(ti.event_log()[0].to, 1);
  EXPECT_NEAR(ti.event_log()[1].t, 1.0, 1e-15);
  EXPECT_EQ(ti.event_log()[1].to, 0);
  EXPECT_EQ(ti.event_log()[1].crossing, 1);  // t - 1 goes up in time
}

TEST(Piecewise, InitialBranchOnABreakpointFollowsTheMotion) {
  // x starts exactly on the breakpoint 1: moving up it is in the upper
  // branch at once, moving down in the lower one; no G-stop at t0.
  const char* src = R"(model on_breakpoint
param r = 1
state x = 1
der x = piecewise(x) {
    < 1 : 3 * r
    else : 2 * r
}
)";
  const auto k = kernel_from(src);
  {
    TaylorIntegrator<double> ti(*k, tolerance(1e-15));
    ASSERT_EQ(ti.propagate_until(1.0).status, IntegratorStatus::Success);
    EXPECT_EQ(ti.branch(0), 1);
    EXPECT_NEAR(ti.state()[0], 3.0, 1e-14);  // x' = 2 from the start
    EXPECT_TRUE(ti.event_log().empty());
  }
  {
    TaylorIntegrator<double> ti(*k, tolerance(1e-15));
    ti.set_params(std::vector<double>{-1.0});  // moving down: x' = -3
    ASSERT_EQ(ti.propagate_until(1.0).status, IntegratorStatus::Success);
    EXPECT_EQ(ti.branch(0), 0);
    EXPECT_NEAR(ti.state()[0], -2.0, 1e-14);
    EXPECT_TRUE(ti.event_log().empty());
  }
}

TEST(Piecewise, ArgumentConvergingSlowerThanTheStatesShortensTheStep) {
  // x = t is a polynomial, so the steps are bounded by the target only; the
  // argument 1/(3.5 - x) has radius 3.5 - t: over [0, 2.9] its order-19
  // polynomial is off by ~1e-2 near the breakpoint (at x = 2.5).
  const char* src = R"(model slow_argument
state x = 0
der x = piecewise(1 / (3.5 - x)) {
    < 1 : 1
    else : 2
}
)";
  const auto k = kernel_from(src);
  const double T = 2.9, exact = 2.5 + 2 * (T - 2.5);
  double error[2];
  for (bool control : {true, false}) {
    TaylorOptions<double> o = tolerance(1e-15);
    o.events.control_functions = control;
    TaylorIntegrator<double> ti(*k, o);
    ASSERT_EQ(ti.propagate_until(T).status, IntegratorStatus::Success);
    ASSERT_EQ(ti.gstop_count(EventKind::piecewise), 1) << control;
    error[control] = std::abs(ti.state()[0] - exact);
  }
  EXPECT_LT(error[1], 1e-13);
  EXPECT_GT(error[0], 1e-6);
}

TEST(Piecewise, NestedArgumentsConvergeAtTheStart) {
  // The second piecewise's argument depends on the first.
  const char* src = R"(model nested
state x = 3
let a = piecewise(x) {
    < 2 : 0
    else : 10
}
der x = piecewise(a + x) {
    < 5 : -1
    else : -2
}
)";
  const auto k = kernel_from(src);
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  // a = 10, a + x = 13: x' = -2 until x = 2 (t = 0.5), then a = 0, a + x = 2:
  // x' = -1 (the second switches by a jump of its argument, not a crossing).
  const auto r = ti.propagate_until(1.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_NEAR(ti.state()[0], 2.0 - 0.5, 1e-14);
  EXPECT_EQ(ti.branch(0), 0);
  EXPECT_EQ(ti.branch(1), 0);
}

}  // namespace
}  // namespace taylorc
