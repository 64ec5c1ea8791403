// The odeint baselines (dopri5, rkf78) on models with events, against
// analytic solutions: terminal events located on the step to rounding, mode
// assignments at the end of the step that crossed (and the new equations
// after them), step() and its max_h, propagate_until as the step loop, and
// HORUS flown to taem with the Taylor integrator's reversals but without
// G-stop's accuracy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/rk/odeint_adapter.hpp"
#include "tests/rk/horus_setup.hpp"
#include "tests/rk/rk_support.hpp"

namespace taylorc::rk {
namespace {

constexpr OdeintMethod kMethods[] = {OdeintMethod::dopri5, OdeintMethod::fehlberg78};

OdeintOptions<double> odeint_tolerance(double tol) {
  OdeintOptions<double> o;
  o.tol_abs = o.tol_rel = tol;
  return o;
}

// x'' = -x from x = 1, v = 0 (x = cos t, v = -sin t), with `events`.
std::string oscillator(const std::string& events) {
  return "model oscillator\nstate x = 1\nstate v = 0\nder x = v\nder v = -x\n" + events;
}

// `half` stops at x = 1/2 going down: t = pi/3.
const std::string kOscillator = oscillator("event apex: v up -> record\nevent half: x - 0.5 down -> stop\n");

TEST(OdeintEvents, TerminalEventLocatedToRoundingOnTheOscillator) {
  const auto k = rk_test::kernel_from(kOscillator);
  const double t_star = M_PI / 3;
  for (OdeintMethod m : kMethods) {
    OdeintIntegrator<double> ode(*k, m, odeint_tolerance(1e-14));
    const auto r = ode.propagate_until(10.0);
    ASSERT_EQ(r.status, IntegratorStatus::Stopped) << to_string(m);
    EXPECT_EQ(ode.outcome(r), "half");
    const double dt = ode.time() - t_star;
    std::printf(
        "  oscillator %s tol 1e-14: stop at t - pi/3 = %.2e, x - 1/2 = %.2e (%lld steps, %lld RHS, %lld locating)\n",
        to_string(m), dt, ode.state()[0] - 0.5, static_cast<long long>(r.n_steps), static_cast<long long>(r.n_rhs),
        static_cast<long long>(r.n_locate_rhs));
    EXPECT_LT(std::abs(dt), 1e-12);
    EXPECT_LT(std::abs(ode.state()[0] - 0.5), 1e-12);
    EXPECT_LT(std::abs(ode.state()[1] + std::sin(t_star)), 1e-12);
    ASSERT_EQ(ode.event_log().size(), 1u);  // apex (v up) first at t = pi
    EXPECT_EQ(ode.event_name(ode.event_log()[0]), "half");
    EXPECT_EQ(ode.event_log()[0].t, ode.time());
    EXPECT_EQ(ode.event_log()[0].crossing, -1);
    EXPECT_EQ(ode.gstop_count(EventKind::user), 1);
    EXPECT_EQ(ode.gstop_count(EventKind::table) + ode.gstop_count(EventKind::piecewise), 0);
    EXPECT_GT(r.n_locate_rhs, 0);
  }
}

// Backwards from t = 0: x = cos t crosses 1/2 going down (in the direction
// of integration) at t = -pi/3, but `half` is `down` in time, so it does not
// fire there; `up` goes the other way.
TEST(OdeintEvents, DirectionsAreInTimeBackwards) {
  const auto k =
      rk_test::kernel_from(oscillator("event half_up: x - 0.5 up -> stop\nevent half_down: x - 0.5 down -> stop\n"));
  for (OdeintMethod m : kMethods) {
    OdeintIntegrator<double> ode(*k, m, odeint_tolerance(1e-14));
    const auto r = ode.propagate_until(-10.0);
    ASSERT_EQ(r.status, IntegratorStatus::Stopped);
    EXPECT_EQ(ode.outcome(r), "half_up");
    EXPECT_LT(std::abs(ode.time() + M_PI / 3), 1e-12);
    ASSERT_EQ(ode.event_log().size(), 1u);
    EXPECT_EQ(ode.event_log()[0].crossing, 1);
  }
}

// Free fall from 10 m: quadratic, so both methods are exact and the stop
// at h = 0 is at sqrt(2 h0 / g) to rounding.
TEST(OdeintEvents, GroundLocatedToRoundingOnAQuadratic) {
  const auto k = rk_test::kernel_from(R"(model fall
param g = 9.81
state h = 10
state v = 0
der h = v
der v = -g
event ground: h down -> stop
)");
  const double t_star = std::sqrt(20.0 / 9.81);
  for (OdeintMethod m : kMethods) {
    OdeintIntegrator<double> ode(*k, m, odeint_tolerance(1e-10));
    const auto r = ode.propagate_until(100.0);
    ASSERT_EQ(r.status, IntegratorStatus::Stopped);
    EXPECT_LT(std::abs(ode.time() - t_star), 4e-15) << to_string(m) << " " << ode.time() - t_star;
    EXPECT_LT(std::abs(ode.state()[0]), 1e-13);
  }
}

TEST(OdeintEvents, WithoutLocationTheStopIsAtTheStepEnd) {
  const auto k = rk_test::kernel_from(kOscillator);
  for (OdeintMethod m : kMethods) {
    OdeintOptions<double> o = odeint_tolerance(1e-12);
    o.locate_stop_events = false;
    OdeintIntegrator<double> ode(*k, m, o);
    double t_before = 0;
    StepResult<double> s;
    do {
      t_before = ode.time();
      s = ode.step();
    } while (s.status == IntegratorStatus::Success);
    ASSERT_EQ(s.status, IntegratorStatus::Stopped);
    EXPECT_EQ(ode.outcome(s.status, s.stop_event), "half");
    EXPECT_LT(t_before, M_PI / 3);
    EXPECT_GE(ode.time(), M_PI / 3);
    EXPECT_EQ(ode.event_log().back().t, ode.time());
  }
}

// x = cos t until `slow` (x = 1/2 going down) fires at the end of the
// step that crossed, at t_e; then the mode w = 4: x'' = -4 x from
// x(t_e) = cos t_e, x'(t_e) = -sin t_e.
const char* kModeSwitch = R"(model mode_switch
state x = 1
state v = 0
mode w = 1
der x = v
der v = -w * x
event slow: x - 0.5 down -> w = 4
)";

void after_switch(double t_e, double t, double& x, double& v) {
  const double x0 = std::cos(t_e), v0 = -std::sin(t_e), s = t - t_e;
  x = x0 * std::cos(2 * s) + v0 / 2 * std::sin(2 * s);
  v = -2 * x0 * std::sin(2 * s) + v0 * std::cos(2 * s);
}

TEST(OdeintEvents, ModeAssignmentFiresAtTheEndOfTheStepThatCrossed) {
  const auto k = rk_test::kernel_from(kModeSwitch);
  const double t_star = M_PI / 3, t_end = 4.0;
  for (OdeintMethod m : kMethods) {
    OdeintIntegrator<double> ode(*k, m, odeint_tolerance(1e-12));
    double t_cross_start = -1, t_cross_end = -1;
    while (ode.time() < t_end) {
      const double t0 = ode.time();
      const double w0 = ode.modes()[0];
      const auto s = ode.step(t_end - t0);
      ASSERT_EQ(s.status, IntegratorStatus::Success);
      if (s.n_events > 0) {
        t_cross_start = t0;
        t_cross_end = ode.time();
        EXPECT_EQ(w0, 1.0);
        EXPECT_EQ(ode.modes()[0], 4.0);
      }
    }
    ASSERT_EQ(ode.event_log().size(), 1u) << to_string(m);
    const auto& e = ode.event_log()[0];
    EXPECT_EQ(ode.event_name(e), "slow");
    EXPECT_EQ(e.crossing, -1);
    // At the end of the step over the root, not on it.
    EXPECT_EQ(e.t, t_cross_end);
    EXPECT_LT(t_cross_start, t_star);
    EXPECT_GE(t_cross_end, t_star);
    EXPECT_GT(e.t - t_star, 1e-6);  // a step is far longer than that
    double x, v;
    after_switch(e.t, ode.time(), x, v);
    std::printf(
        "  mode switch %s: fired at t = %.6f (root pi/3 = %.6f, step [%.6f, %.6f]); at t = %.1f: x error %.2e\n",
        to_string(m), e.t, t_star, t_cross_start, t_cross_end, ode.time(), ode.state()[0] - x);
    EXPECT_NEAR(ode.state()[0], x, 1e-9);
    EXPECT_NEAR(ode.state()[1], v, 1e-9);
  }
}

// `swap` at the end of the step over t = 1 (t_e): x = v, v = x with both
// values from the state before either assignment; from there x = x0 cos s
// + v0 sin s, s = t - t_e, with x0 = -sin t_e, v0 = cos t_e.
TEST(OdeintEvents, AssignmentValuesAllComeFromTheStateBeforeTheActions) {
  const auto k = rk_test::kernel_from(oscillator("event swap: t - 1 up -> x = v, v = x\n"));
  for (OdeintMethod m : kMethods) {
    OdeintIntegrator<double> ode(*k, m, odeint_tolerance(1e-12));
    const auto r = ode.propagate_until(3.0);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    ASSERT_EQ(ode.event_log().size(), 1u);
    const double t_e = ode.event_log()[0].t, s = 3.0 - t_e;
    EXPECT_GE(t_e, 1.0);
    const double x0 = -std::sin(t_e), v0 = std::cos(t_e);
    EXPECT_NEAR(ode.state()[0], x0 * std::cos(s) + v0 * std::sin(s), 1e-10) << to_string(m);
    EXPECT_NEAR(ode.state()[1], -x0 * std::sin(s) + v0 * std::cos(s), 1e-10) << to_string(m);
  }
}

TEST(OdeintEvents, MaxEventsEndsTheCall) {
  const auto k = rk_test::kernel_from(oscillator("event apex: v up -> record\n"));  // at t = pi, 3 pi, ...
  for (OdeintMethod m : kMethods) {
    OdeintOptions<double> o = odeint_tolerance(1e-10);
    o.max_events = 2;
    OdeintIntegrator<double> ode(*k, m, o);
    const auto r = ode.propagate_until(100.0);
    EXPECT_EQ(r.status, IntegratorStatus::TooManyEvents);
    EXPECT_EQ(r.n_events, 2);
    EXPECT_GE(ode.time(), 3 * M_PI);
    EXPECT_LT(ode.time(), 3 * M_PI + 1.0);
  }
}

// Every evaluation is counted: the first f and the starting-step estimate,
// then dopri5 6 per attempt (FSAL), rkf78 12 per attempt and 1 at each new
// point; a huge first step forces rejections.
TEST(OdeintEvents, EvaluationCountsAreExact) {
  const auto k = rk_test::kernel_from(oscillator(""));
  for (OdeintMethod m : kMethods) {
    for (double first : {0.0, 3.0}) {
      OdeintOptions<double> o = odeint_tolerance(1e-10);
      o.initial_step = first;
      OdeintIntegrator<double> ode(*k, m, o);
      const auto r = ode.propagate_until(20.0);
      ASSERT_EQ(r.status, IntegratorStatus::Success);
      const std::int64_t attempts = r.n_steps + r.n_rejected, start = first > 0 ? 1 : 2;
      if (first > 0) {
        EXPECT_GT(r.n_rejected, 0);
      }
      EXPECT_EQ(r.n_rhs, m == OdeintMethod::dopri5 ? start + 6 * attempts : start + 12 * attempts + r.n_steps);
      EXPECT_EQ(r.n_locate_rhs, 0);
      EXPECT_EQ(ode.rejected_steps(), r.n_rejected);
      EXPECT_EQ(ode.accepted_steps(), r.n_steps);
    }
  }
}

TEST(OdeintEvents, StepRespectsMaxHInBothDirections) {
  const auto k = rk_test::kernel_from(kOscillator);
  for (OdeintMethod m : kMethods) {
    OdeintIntegrator<double> ode(*k, m, odeint_tolerance(1e-8));
    EXPECT_EQ(ode.step(0.0).status, IntegratorStatus::InvalidInput);
    EXPECT_EQ(ode.step(std::nan("")).status, IntegratorStatus::InvalidInput);
    for (double max_h : {0.01, -0.003}) {
      for (int i = 0; i < 20; ++i) {
        const double t0 = ode.time();
        const auto s = ode.step(max_h);
        ASSERT_EQ(s.status, IntegratorStatus::Success);
        EXPECT_GT(s.h * max_h, 0.0);
        EXPECT_LE(std::abs(s.h), std::abs(max_h));
        EXPECT_EQ(s.t, ode.time());
        EXPECT_EQ(ode.time(), t0 + s.h);
      }
      // The clipped steps kept the controller's own (integrate_times'
      // policy): at 1e-8 it is several times the bound.
      EXPECT_GT(ode.next_step(), 3 * std::abs(max_h)) << to_string(m);
    }
    const double t0 = ode.time();
    const auto s = ode.step(-1.0);
    EXPECT_GT(std::abs(s.h), 0.01);
    EXPECT_LT(std::abs(s.h), 1.0);
    EXPECT_EQ(ode.time(), t0 + s.h);
    EXPECT_NEAR(ode.state()[0], std::cos(ode.time()), 1e-7);
    EXPECT_NEAR(ode.state()[1], -std::sin(ode.time()), 1e-7);
  }
}

TEST(OdeintEvents, PropagateUntilIsTheStepLoop) {
  const auto k = rk_test::kernel_from(kModeSwitch);
  const double t_end = 5.0;
  for (OdeintMethod m : kMethods) {
    OdeintIntegrator<double> a(*k, m, odeint_tolerance(1e-11)), b(*k, m, odeint_tolerance(1e-11));
    const auto r = a.propagate_until(t_end);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    EXPECT_EQ(a.time(), t_end);
    std::int64_t steps = 0;
    for (;;) {
      const double remaining = t_end - b.time();
      const auto s = b.step(remaining);
      ASSERT_EQ(s.status, IntegratorStatus::Success);
      ++steps;
      if (s.h == remaining) break;
    }
    EXPECT_EQ(r.n_steps, steps);
    EXPECT_EQ(a.accepted_steps(), b.accepted_steps());
    EXPECT_EQ(a.rejected_steps(), b.rejected_steps());
    EXPECT_EQ(r.n_rhs, b.rhs_evaluations());
    EXPECT_EQ(r.n_events, 2);  // slow fires again after a period of the new equations
    EXPECT_NEAR(b.time(), t_end, 1e-15);
    for (int i = 0; i < 2; ++i) EXPECT_EQ(a.state()[i], b.state()[i]) << i;
    ASSERT_EQ(a.event_log().size(), b.event_log().size());
    for (std::size_t i = 0; i < a.event_log().size(); ++i) EXPECT_EQ(a.event_log()[i].t, b.event_log()[i].t);
  }
}

TEST(OdeintEvents, GridWithEventsStepsOntoThePointsAndStops) {
  const auto k = rk_test::kernel_from(kOscillator);
  for (OdeintMethod m : kMethods) {
    OdeintIntegrator<double> ode(*k, m, odeint_tolerance(1e-13));
    std::vector<double> grid;
    for (int j = 0; j <= 10; ++j) grid.push_back(0.25 * j);
    const auto r = ode.propagate_grid(grid);
    ASSERT_EQ(r.status, IntegratorStatus::Stopped);  // at pi/3, between 1.0 and 1.25
    ASSERT_EQ(r.states.rows(), 5);
    for (int j = 0; j < 5; ++j) EXPECT_NEAR(r.states(j, 0), std::cos(0.25 * j), 1e-11) << j;
    EXPECT_LT(std::abs(ode.time() - M_PI / 3), 1e-11);
  }
}

// HORUS without wind, dopri5 and rkf78 at 1e-10 against the Taylor
// integrator at 1e-13. Without G-stop, and with the bank reversals (mode
// assignments) applied at the ends of the steps that crossed them, each
// reversal comes up to a step late (rkf78's steps are tens of seconds), so
// the trajectory drifts from the Taylor one by far more than the
// tolerance. What holds: the flight ends on a terminal event located to
// rounding, with the Taylor integrator's sequence of reversals, the first
// logged at the end of the step over the Taylor reversal time.
TEST(OdeintEvents, HorusFliesToATerminalEventWithTheTaylorReversals) {
  const rk_test::Horus h = rk_test::horus();
  const KernelInfo& info = h.kernel->info();
  TaylorOptions<double> to;
  to.tol_abs = to.tol_rel = 1e-13;
  TaylorIntegrator<double> ti(*h.kernel, to);
  rk_test::setup(ti, h);
  const auto rt = ti.propagate_until(1e4);
  ASSERT_EQ(rt.status, IntegratorStatus::Stopped);
  ASSERT_EQ(ti.outcome(rt), "taem");
  const auto is_reversal = [](const std::string& name) { return name.rfind("reversal", 0) == 0; };
  std::vector<std::pair<std::string, double>> reversals;
  for (const auto& e : ti.event_log())
    if (e.kind == EventKind::user && is_reversal(ti.event_name(e)))
      reversals.emplace_back(ti.event_name(e), static_cast<double>(e.t));
  ASSERT_GE(reversals.size(), 2u);

  for (OdeintMethod m : kMethods) {
    OdeintIntegrator<double> ode(*h.kernel, m, odeint_tolerance(1e-10));
    rk_test::setup(ode, h);
    std::vector<double> step_start;  // per logged reversal: the start of its step
    std::vector<double> g_before(info.events.size(), 0.0);
    StepResult<double> s;
    do {
      const double t0 = ode.time();
      const std::size_t logged = ode.event_log().size();
      // The event functions at the step start (the tape holds the last
      // evaluation: the previous step's end).
      for (std::size_t j = 0; j < info.events.size(); ++j) g_before[j] = ode.rhs().value(info.events[j].var);
      s = ode.step(1e4 - t0);
      for (std::size_t i = logged; i < ode.event_log().size(); ++i)
        if (is_reversal(ode.event_name(ode.event_log()[i]))) step_start.push_back(t0);
    } while (s.status == IntegratorStatus::Success);
    ASSERT_EQ(s.status, IntegratorStatus::Stopped) << to_string(s.status);
    // Located: the stopping function is at its rounding level at the end.
    const double g_end = ode.rhs().value(info.events[static_cast<std::size_t>(s.stop_event)].var);
    const double g_start = g_before[static_cast<std::size_t>(s.stop_event)];
    EXPECT_LE(std::abs(g_end), 1e-10 * std::abs(g_start)) << g_end << " " << g_start;

    std::vector<EventRecord<double>> got;
    for (const auto& e : ode.event_log())
      if (is_reversal(ode.event_name(e))) got.push_back(e);
    ASSERT_EQ(got.size(), reversals.size()) << to_string(m);
    std::string lags;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(ode.event_name(got[i]), reversals[i].first) << i;
      lags += " " + std::to_string(got[i].t - reversals[i].second);
    }
    // The first reversal: up to it the two trajectories agree to ~1e-10.
    EXPECT_LE(step_start[0], reversals[0].second);
    EXPECT_GE(got[0].t, reversals[0].second);
    const double diff = rk_test::max_relative_difference(ode.state(), ti.state());
    std::printf(
        "  HORUS %s tol 1e-10: %s at t = %.6f (Taylor 1e-13: taem at %.6f), %lld steps, %lld rejected, "
        "%lld RHS; reversals late by%s s; max relative state difference %.2e\n",
        to_string(m), ode.outcome(s.status, s.stop_event).c_str(), ode.time(), static_cast<double>(rt.t),
        static_cast<long long>(ode.accepted_steps()), static_cast<long long>(ode.rejected_steps()),
        static_cast<long long>(ode.rhs_evaluations()), lags.c_str(), diff);
    std::printf("    state:");
    for (Eigen::Index i = 0; i < ode.state().size(); ++i) std::printf(" %.9g (%.9g)", ode.state()[i], ti.state()[i]);
    std::printf("\n");
    EXPECT_GT(diff, 1e-6);  // far more than the tolerance
    EXPECT_LT(diff, 1.0);
  }
}

}  // namespace
}  // namespace taylorc::rk
