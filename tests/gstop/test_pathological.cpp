// The cases that make event engines loop: each must finish, with the
// expected log, and without zero-length steps beyond the one it needs.
#include <cmath>

#include "tests/gstop/gstop_support.hpp"

namespace taylorc {
namespace {

using gstop_test::kernel_from;
using gstop_test::log_of;
using gstop_test::names;
using gstop_test::times_of;
using gstop_test::tolerance;

std::string model(const std::string& body) { return "model m\n" + body; }

TEST(Pathological, EventAtTheStartFiresOnceWithoutASteps) {
  const auto k = kernel_from(model("state x = 0\nder x = 1\nevent e: x up -> record\n"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const auto r = ti.propagate_until(2.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  const auto log = log_of(ti);
  ASSERT_EQ(log.size(), 1u) << names(log);
  EXPECT_EQ(log[0].t, 0.0);
  EXPECT_EQ(r.n_events, 1);
  EXPECT_EQ(ti.state()[0], 2.0);
}

TEST(Pathological, TerminalEventAtTheStartStopsAndThenResumes) {
  const auto k = kernel_from(model("state x = 0\nder x = 1\nevent hit: x up -> stop\n"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  auto r = ti.propagate_until(2.0);
  EXPECT_EQ(r.status, IntegratorStatus::Stopped);
  EXPECT_EQ(ti.outcome(r), "hit");
  EXPECT_EQ(r.t, 0.0);
  EXPECT_EQ(r.n_steps, 0);
  // The cooldown keeps it from stopping again on the same root.
  r = ti.propagate_until(2.0);
  EXPECT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_EQ(r.t, 2.0);
  EXPECT_EQ(ti.event_log().size(), 1u);
}

TEST(Pathological, EventOnTheStepBoundaryFiresOnce) {
  const auto k = kernel_from(model("state x = 0\nder x = cos(t)\nevent e: t - 1 up -> record\n"));
  // The root is the end of the first call's last step, then the start of
  // the next call's first step.
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  ASSERT_EQ(ti.propagate_until(1.0).status, IntegratorStatus::Success);
  ASSERT_EQ(ti.propagate_until(2.0).status, IntegratorStatus::Success);
  const auto log = log_of(ti);
  ASSERT_EQ(log.size(), 1u) << names(log);
  EXPECT_EQ(log[0].t, 1.0);
  EXPECT_NEAR(ti.state()[0], std::sin(2.0), 1e-14);
  // Steps of exactly 0.25 end on the root too.
  TaylorOptions<double> o = tolerance(1e-15);
  o.max_step = 0.25;
  TaylorIntegrator<double> fixed(*k, o);
  ASSERT_EQ(fixed.propagate_until(2.0).status, IntegratorStatus::Success);
  EXPECT_EQ(times_of(fixed, "e"), std::vector<double>{1.0});
}

TEST(Pathological, TerminalEventAtTheTargetTime) {
  const auto k = kernel_from(model("state x = 0\nder x = 1\nevent e: t - 1 up -> stop\n"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const auto r = ti.propagate_until(1.0);
  EXPECT_EQ(r.status, IntegratorStatus::Stopped);
  EXPECT_EQ(r.t, 1.0);
  EXPECT_EQ(ti.propagate_until(3.0).status, IntegratorStatus::Success);
  EXPECT_EQ(ti.event_log().size(), 1u);
}

TEST(Pathological, TwoEventsInOneStepTheEarlierFirst) {
  // x' = 1: one step would cover [0, 1]; it is cut at 0.3, then at 0.6.
  const auto k =
      kernel_from(model("state x = 0\nder x = 1\nevent b: x - 0.6 up -> record\nevent a: x - 0.3 up -> record\n"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const auto r = ti.propagate_until(1.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  const auto log = log_of(ti);
  ASSERT_EQ(log.size(), 2u) << names(log);
  EXPECT_EQ(log[0].name, "a");
  EXPECT_NEAR(log[0].t, 0.3, 1e-16);
  EXPECT_EQ(log[1].name, "b");
  EXPECT_NEAR(log[1].t, 0.6, 1e-16);
  EXPECT_EQ(r.n_steps, 3);
}

TEST(Pathological, SimultaneousEventsInDeclarationOrderGstopFirstValuesFromThePreEventState) {
  const auto k = kernel_from(model(R"(state x = 0
state y = 1
der x = piecewise(x) {
    < 0.5 : 1
    else : 2
}
der y = 0
event a: x - 0.5 up -> y = y + 1
event b: x - 0.5 any -> y = 10 * y
)"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  ASSERT_EQ(ti.propagate_until(1.0).status, IntegratorStatus::Success);
  const auto log = log_of(ti);
  ASSERT_EQ(log.size(), 3u) << names(log);
  EXPECT_EQ(log[0].kind, EventKind::piecewise);
  EXPECT_EQ(log[1].name, "a");
  EXPECT_EQ(log[2].name, "b");
  for (const auto& e : log) EXPECT_EQ(e.t, 0.5);
  // Both values from y = 1 (2 and 10), applied in order: y = 10, not 20.
  EXPECT_EQ(ti.state()[1], 10.0);
  EXPECT_NEAR(ti.state()[0], 0.5 + 2 * 0.5, 1e-15);
}

TEST(Pathological, TangentRootsAreNotCrossingsOddMultipleOnesAre) {
  const auto k = kernel_from(model(R"(state x = 0
der x = 1
event touch: (t - 1)^2 any -> record
event touch_x: (x - 1.5) * (x - 1.5) any -> record
event triple: (t - 1.25)^3 any -> record
event cos_touch: cos(t - 0.25) - 1 any -> record
)"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  ASSERT_EQ(ti.propagate_until(3.0).status, IntegratorStatus::Success);
  const auto log = log_of(ti);
  ASSERT_EQ(log.size(), 1u) << names(log);
  EXPECT_EQ(log[0].name, "triple");
  EXPECT_NEAR(log[0].t, 1.25, 1e-5);  // a triple root is only defined to eps^(1/3)
}

TEST(Pathological, IdenticallyZeroEventFunctionNeverFires) {
  const auto k = kernel_from(model(R"(state x = 1
der x = 0
event flat: x - 1 any -> record
event zero: 0 * x any -> stop
)"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const auto r = ti.propagate_until(10.0);
  EXPECT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_TRUE(ti.event_log().empty());
}

TEST(Pathological, ActionThatDoesNotRemoveTheRootFiresOnce) {
  // x reaches 1 at t = 1 and stays there: g = x - 1 is zero from then on.
  const auto k = kernel_from(model(R"(state x = 0
der x = piecewise(x) {
    < 1 : 1
    else : 0
}
event e: x - 1 any -> record
)"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const auto r = ti.propagate_until(5.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  const auto log = log_of(ti);
  ASSERT_EQ(log.size(), 2u) << names(log);
  EXPECT_EQ(log[0].kind, EventKind::piecewise);
  EXPECT_EQ(log[1].name, "e");
  EXPECT_EQ(log[1].t, 1.0);
  EXPECT_EQ(ti.state()[0], 1.0);
  EXPECT_LT(r.n_steps, 10);
}

TEST(Pathological, BounceThatKeepsTheVelocityFallsThrough) {
  const auto k = kernel_from(model(R"(param g = 9.81
state h = 10
state v = 0
der h = v
der v = -g
event bounce: h down -> v = v
)"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const auto r = ti.propagate_until(5.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  const auto t = times_of(ti, "bounce");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0], std::sqrt(2 * 10 / 9.81), 1e-15);
  EXPECT_NEAR(ti.state()[0], 10 - 9.81 * 25 / 2, 1e-12);
  EXPECT_LT(r.n_steps, 10);
}

TEST(Pathological, CancellingEventFunctionDoesNotRetrigger) {
  // g = x^2 - 1e12 with x = 1e6 + sin t: the recomputed g misses zero by up
  // to ulp(1e12) ~ 1e-4 at each root (x^2 rounded), far more than the step
  // polynomial's own rounding level; the next jet's cooldown covers it.
  const auto k = kernel_from(model(R"(state x = 1000000
der x = cos(t)
event e: x * x - 1000000000000 any -> record
event d: x * x - 1000000000000 down -> record
)"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  ASSERT_EQ(ti.propagate_until(20.0).status, IntegratorStatus::Success);
  const auto e = times_of(ti, "e"), d = times_of(ti, "d");
  ASSERT_EQ(e.size(), 7u) << names(log_of(ti));  // 0, pi, ..., 6 pi
  ASSERT_EQ(d.size(), 3u) << names(log_of(ti));  // pi, 3 pi, 5 pi
  for (std::size_t i = 0; i < e.size(); ++i) EXPECT_NEAR(e[i], i * M_PI, 1e-9);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_NEAR(d[i], (2 * i + 1) * M_PI, 1e-9);
}

TEST(Pathological, SlidingModeChatterEndsAsZeno) {
  // x' = +1 below 0, -1 above: x reaches 0 at t = 1 and can leave it in
  // neither direction (a Filippov sliding mode).
  const auto k = kernel_from(model(R"(state x = -1
der x = piecewise(x) {
    < 0 : 1
    else : -1
}
)"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const auto r = ti.propagate_until(5.0);
  EXPECT_EQ(r.status, IntegratorStatus::Zeno) << to_string(r.status);
  EXPECT_NEAR(r.t, 1.0, 1e-12);
  EXPECT_LE(r.n_events, 400);  // a few switches per tiny step, 100 tiny steps
}

TEST(Pathological, BackwardEventsKeepTheirDirectionInTime) {
  // x = t; integrated from 1 back to 0, x - 0.5 still goes *up* in time.
  const auto k = kernel_from(
      model("state x = 1\nder x = 1\nevent rise: x - 0.5 up -> record\nevent fall: x - 0.5 down -> record\n"));
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  ti.set_time(1.0);
  ASSERT_EQ(ti.propagate_until(0.0).status, IntegratorStatus::Success);
  const auto log = log_of(ti);
  ASSERT_EQ(log.size(), 1u) << names(log);
  EXPECT_EQ(log[0].name, "rise");
  EXPECT_EQ(log[0].t, 0.5);
}

}  // namespace
}  // namespace taylorc
