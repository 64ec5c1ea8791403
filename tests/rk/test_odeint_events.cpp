// The odeint baselines (dopri5, rkf78) on models with events, against
// analytic solutions: terminal events located on the step to rounding, mode
// assignments per stage (stage modes: the new equations from the root on)
// or at the end of the step that crossed (stage_modes = false), step() and
// its max_h, propagate_until as the step loop, and HORUS flown to taem with
// the Taylor integrator's reversals but without G-stop's accuracy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>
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

// x = cos t until `slow` (x = 1/2 going down) sets the mode w = 4 at t_e:
// then x'' = -4 x from x(t_e) = cos t_e, x'(t_e) = -sin t_e. With stage
// modes t_e is the root, pi/3, else the end of the step that crossed it.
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

TEST(OdeintEvents, WithoutStageModesAModeAssignmentActsAtTheEndOfTheStepThatCrossed) {
  const auto k = rk_test::kernel_from(kModeSwitch);
  const double t_star = M_PI / 3, t_end = 4.0;
  for (OdeintMethod m : kMethods) {
    OdeintOptions<double> o = odeint_tolerance(1e-12);
    o.stage_modes = false;
    OdeintIntegrator<double> ode(*k, m, o);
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

// With stage modes every stage past the root already has w = 4, so the
// solution after the event is the one that switches at pi/3 itself, to the
// level the error control reaches over the step with the jump in f (the
// event is still logged at the end of the step that crossed); without them
// the switch comes up to a step late, and nothing controls that error
// (1e-2 .. 3e-1 here). For scale, the method's error without any jump: the
// same flight in two legs, w set to 4 between them at exactly pi/3.
//   - dopri5: its error estimate sees the jump, and the controller shrinks
//     the step onto it; the error scales with the tolerance (65 tol at
//     1e-8, 1 tol at 1e-11: the step over the jump is accepted on an
//     estimate that is not quite its error), 4e4-3e9 times below the
//     step-end one.
//   - rkf78: its estimate is blind to a jump of f inside a step (err = 41/840
//     h (k1 + k11 - k12 - k13), stages 1, 12 at the step start, 11, 13 at
//     its end: the jump cancels, as in RKF5(6)), so the step over the root is
//     not cut down to the tolerance: 5e-4 at 1e-8, 4e-3 at 1e-11 (where the
//     step over the root happens to fall), still 30-400 times below the
//     step-end error.
TEST(OdeintEvents, StageModesSwitchTheEquationsAtTheRoot) {
  const auto k = rk_test::kernel_from(kModeSwitch);
  const auto legs =
      rk_test::kernel_from("model legs\nstate x = 1\nstate v = 0\nmode w = 1\nder x = v\nder v = -w * x\n");
  const double t_star = M_PI / 3, t_end = 4.0;
  double x, v;
  after_switch(t_star, t_end, x, v);
  const auto error = [&](const Vector<double>& s) { return std::max(std::abs(s[0] - x), std::abs(s[1] - v)); };
  for (OdeintMethod m : kMethods) {
    for (double tol : {1e-8, 1e-11}) {
      OdeintIntegrator<double> two(*legs, m, odeint_tolerance(tol));
      ASSERT_EQ(two.propagate_until(t_star).status, IntegratorStatus::Success);
      two.set_modes(std::vector<double>{4.0});
      ASSERT_EQ(two.propagate_until(t_end).status, IntegratorStatus::Success);
      const double level = error(two.state());
      double err[2] = {0, 0};
      for (bool stage_modes : {false, true}) {
        OdeintOptions<double> o = odeint_tolerance(tol);
        o.stage_modes = stage_modes;
        OdeintIntegrator<double> ode(*k, m, o);
        const auto r = ode.propagate_until(t_end);
        ASSERT_EQ(r.status, IntegratorStatus::Success);
        ASSERT_GE(ode.event_log().size(), 1u);
        const auto& e = ode.event_log()[0];
        EXPECT_EQ(ode.event_name(e), "slow");
        EXPECT_GE(e.t, t_star);
        EXPECT_EQ(ode.modes()[0], 4.0);
        err[stage_modes] = error(ode.state());
        std::printf(
            "  mode switch %s tol %.0e, stage modes %s: logged at t - pi/3 = %.2e; at t = %.0f error %.2e "
            "(%lld steps, %lld rejected, %lld RHS; in two legs: %.2e)\n",
            to_string(m), tol, stage_modes ? "on " : "off", e.t - t_star, t_end, err[stage_modes],
            static_cast<long long>(r.n_steps), static_cast<long long>(r.n_rejected), static_cast<long long>(r.n_rhs),
            level);
      }
      EXPECT_LT(level, 10 * tol);
      EXPECT_GT(err[0], 1e-3) << to_string(m) << " " << tol;
      if (m == OdeintMethod::dopri5) {
        EXPECT_LT(err[1], 300 * tol) << tol;
        EXPECT_LT(1e4 * err[1], err[0]) << tol;
      } else {
        EXPECT_LT(err[1], 1e-2) << tol;
        EXPECT_LT(10 * err[1], err[0]) << tol;
      }
    }
  }
}

// A sliding surface: after `flip` the new mode drives x back below 1, so a
// step whose stages pass x = 1 (and take m = -1 there) ends with x < 1 and
// never shows the crossing at its end. The crossing a stage saw is latched
// and fires with the step. Without the latch rkf78 here never fired `flip`
// before t = 3 (x(3) off by 2.6), and on HORUS with wind at 1e-10 dopri5,
// whose estimate sees the jump of f at every such step, crawled along the
// surface (10^6 steps of 5e-8 s). Exact: x = t up to 1, then 2 - t.
// x' = m, m = 1 from x = 0, with the event `flip: x - 1 <event>`, flown to t = 3 by both methods at each of
// `tols`; check(ode, result, method, tol) after each flight that succeeded.
template <class Check>
void fly_sliding_surface(const std::string& event, std::initializer_list<double> tols, Check&& check) {
  const auto k =
      rk_test::kernel_from("model slide\nstate x = 0\nmode m = 1\nder x = m\nevent flip: x - 1 " + event + "\n");
  for (OdeintMethod m : kMethods) {
    for (double tol : tols) {
      OdeintOptions<double> o = odeint_tolerance(tol);
      o.max_steps = 100000;
      OdeintIntegrator<double> ode(*k, m, o);
      const auto r = ode.propagate_until(3.0);
      ASSERT_EQ(r.status, IntegratorStatus::Success) << to_string(m) << " " << tol;
      check(ode, r, m, tol);
    }
  }
}

TEST(OdeintEvents, StageModesLatchACrossingTheStepEndDoesNotShow) {
  fly_sliding_surface(
      "up -> m = -1", {1e-8, 1e-12},
      [](const OdeintIntegrator<double>& ode, const auto& r, OdeintMethod m, double tol) {
        ASSERT_EQ(ode.event_log().size(), 1u) << to_string(m) << " " << tol;
        const auto& e = ode.event_log()[0];
        EXPECT_EQ(ode.event_name(e), "flip");
        EXPECT_EQ(ode.modes()[0], -1.0);
        std::printf("  sliding surface %s tol %.0e: flip logged at t - 1 = %.2e, x(3) + 1 = %.2e (%lld steps)\n",
                    to_string(m), tol, e.t - 1.0, ode.state()[0] + 1.0, static_cast<long long>(r.n_steps));
        EXPECT_LT(r.n_steps, 1000);
        // rkf78's estimate is blind to the jump (StageModesSwitchTheEquationsAtTheRoot): its step over the root is
        // accepted whole, so only dopri5 is held to the tolerance.
        const double bound = m == OdeintMethod::dopri5 ? 1e3 * tol : 0.1;
        EXPECT_LT(std::abs(e.t - 1.0), bound);
        EXPECT_NEAR(ode.state()[0], -1.0, bound);
      });
}

// As RkfEvents.AnyDirectionEventLatchedOnAStageFiresOnce: an `any` event fired on a stage's crossing does not
// fire again at the next step end, which is still on the side before the root (the function falls away from it).
// Not at 1e-12: there dopri5's step over the root ends just past x = 1 and fires there, and the new mode takes x
// back through the root, a second (down) crossing the exact solution does not have: a root just fired at a step
// end has no hold in OdeintIntegrator (RkfIntegrator's G-stop "hair"); known limitation, docs/events.md.
TEST(OdeintEvents, AnyDirectionEventLatchedOnAStageFiresOnce) {
  fly_sliding_surface("any -> m = -m", {1e-8, 1e-10},
                      [](const OdeintIntegrator<double>& ode, const auto&, OdeintMethod m, double tol) {
                        EXPECT_EQ(ode.event_log().size(), 1u) << to_string(m) << " " << tol;
                        EXPECT_EQ(ode.modes()[0], -1.0) << to_string(m) << " " << tol;
                        const double bound = m == OdeintMethod::dopri5 ? 1e3 * tol : 0.1;
                        EXPECT_NEAR(ode.state()[0], -1.0, bound) << to_string(m) << " " << tol;
                      });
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

// One HORUS flight (no wind) with an odeint method at 1e-10, stepped to
// its terminal event; the reversals logged and the start of each one's step.
struct HorusFlight {
  StepResult<double> last;
  std::string outcome;
  double t = 0;
  Vector<double> state;
  double g_end = 0, g_start = 0;  // the stopping function at the end and at the last step's start
  std::vector<EventRecord<double>> reversals;
  std::vector<std::string> names;
  std::vector<double> step_start;
  std::int64_t steps = 0, rejected = 0, rhs = 0;
};

bool is_reversal(const std::string& name) { return name.rfind("reversal", 0) == 0; }

HorusFlight fly_horus(const rk_test::Horus& h, OdeintMethod m, bool stage_modes) {
  const KernelInfo& info = h.kernel->info();
  OdeintOptions<double> o = odeint_tolerance(1e-10);
  o.stage_modes = stage_modes;
  OdeintIntegrator<double> ode(*h.kernel, m, o);
  rk_test::setup(ode, h);
  HorusFlight f;
  std::vector<double> g_before(info.events.size(), 0.0);
  do {
    const double t0 = ode.time();
    const std::size_t logged = ode.event_log().size();
    // The event functions at the step start (the tape holds the last
    // evaluation: the previous step's end).
    for (std::size_t j = 0; j < info.events.size(); ++j) g_before[j] = ode.rhs().value(info.events[j].var);
    f.last = ode.step(1e4 - t0);
    for (std::size_t i = logged; i < ode.event_log().size(); ++i)
      if (is_reversal(ode.event_name(ode.event_log()[i]))) f.step_start.push_back(t0);
  } while (f.last.status == IntegratorStatus::Success);
  f.outcome = ode.outcome(f.last.status, f.last.stop_event);
  f.t = ode.time();
  f.state = ode.state();
  if (f.last.stop_event >= 0) {
    f.g_end = ode.rhs().value(info.events[static_cast<std::size_t>(f.last.stop_event)].var);
    f.g_start = g_before[static_cast<std::size_t>(f.last.stop_event)];
  }
  for (const auto& e : ode.event_log()) {
    if (!is_reversal(ode.event_name(e))) continue;
    f.reversals.push_back(e);
    f.names.push_back(ode.event_name(e));
  }
  f.steps = ode.accepted_steps();
  f.rejected = ode.rejected_steps();
  f.rhs = ode.rhs_evaluations();
  return f;
}

// HORUS without wind, dopri5 and rkf78 at 1e-10 against the Taylor
// integrator at 1e-13, with and without stage modes. No G-stop: the
// atmosphere layers, the table knots of the control profile and the bank
// reversals (mode assignments) are stepped over.
//   - stage_modes = false: each reversal takes effect at the end of the step
//     that crossed it, up to a step late (rkf78's steps are tens of
//     seconds), so the trajectory drifts from the Taylor one by far more
//     than the tolerance (dopri5 2e-2; rkf78 3e-1 and it ends on low_mach,
//     not taem). What holds: a terminal event located to rounding, the
//     Taylor sequence of reversals, the first logged at the end of the step
//     over the Taylor reversal time.
//   - stage_modes (default): every stage flies the bank sign its own state
//     implies, and both methods end on taem. dopri5's error estimate sees
//     the jump inside a step and the controller shrinks the steps onto each
//     reversal (130 more rejections): the reversals are logged within 1e-4 s
//     of the Taylor times, taem 3e-4 s early, the final state 4e-6 from the
//     Taylor one (RKF5(6) with stage modes: 3.7e-3 at this tolerance).
//     rkf78's estimate, err = 41/840 h (k1 + k11 - k12 - k13), is blind to a
//     jump of f inside a step (stages 1, 12 at its start, 11, 13 at its end:
//     the jump cancels, as in RKF5(6)), so it keeps its long steps over the
//     knots and reversals with an error limited by the jumps: its own roots
//     come 0.5 s after the Taylor ones (at the first reversal already: the
//     step that crossed it started 0.23 s after the Taylor time), taem
//     0.4 s late, the final state at 3e-3 -- still 100 times better than
//     with the reversals at the step ends.
TEST(OdeintEvents, HorusWithStageModesFliesToTaemWithTheTaylorReversals) {
  const rk_test::Horus h = rk_test::horus();
  TaylorOptions<double> to;
  to.tol_abs = to.tol_rel = 1e-13;
  TaylorIntegrator<double> ti(*h.kernel, to);
  rk_test::setup(ti, h);
  const auto rt = ti.propagate_until(1e4);
  ASSERT_EQ(rt.status, IntegratorStatus::Stopped);
  ASSERT_EQ(ti.outcome(rt), "taem");
  std::vector<std::pair<std::string, double>> reversals;
  for (const auto& e : ti.event_log())
    if (e.kind == EventKind::user && is_reversal(ti.event_name(e)))
      reversals.emplace_back(ti.event_name(e), static_cast<double>(e.t));
  ASSERT_GE(reversals.size(), 2u);

  // With stage modes, per method: bounds on the final state's relative
  // difference from the Taylor one, on |t_taem - t_taem,Taylor| and on the
  // reversals' lag (about 10 times what they are).
  struct Bounds {
    double diff, t_end, lag;
  };
  for (OdeintMethod m : kMethods) {
    const Bounds b = m == OdeintMethod::dopri5 ? Bounds{4e-5, 3e-3, 1e-3} : Bounds{1.5e-2, 4.0, 5.0};
    double diff[2] = {0, 0};
    for (bool stage_modes : {false, true}) {
      const HorusFlight f = fly_horus(h, m, stage_modes);
      ASSERT_EQ(f.last.status, IntegratorStatus::Stopped) << to_string(f.last.status);
      // Located: the stopping function is at its rounding level at the end.
      EXPECT_LE(std::abs(f.g_end), 1e-10 * std::abs(f.g_start)) << f.g_end << " " << f.g_start;
      ASSERT_EQ(f.reversals.size(), reversals.size()) << to_string(m) << " " << stage_modes;
      std::string lags;
      double worst_lag = 0;
      for (std::size_t i = 0; i < f.reversals.size(); ++i) {
        EXPECT_EQ(f.names[i], reversals[i].first) << i;
        const double lag = f.reversals[i].t - reversals[i].second;
        worst_lag = std::max(worst_lag, std::abs(lag));
        lags.append(" ").append(std::to_string(lag));  // not " " + s: GCC 12's -Wstringop-overflow false positive
      }
      diff[stage_modes] = rk_test::max_relative_difference(f.state, ti.state());
      std::printf(
          "  HORUS %s tol 1e-10, stage modes %s: %s at t = %.6f (Taylor 1e-13: taem at %.6f), %lld steps, "
          "%lld rejected, %lld RHS; reversals late by%s s; max relative state difference %.2e\n",
          to_string(m), stage_modes ? "on " : "off", f.outcome.c_str(), f.t, static_cast<double>(rt.t),
          static_cast<long long>(f.steps), static_cast<long long>(f.rejected), static_cast<long long>(f.rhs),
          lags.c_str(), diff[stage_modes]);
      std::printf("    state:");
      for (Eigen::Index i = 0; i < f.state.size(); ++i) std::printf(" %.9g (%.9g)", f.state[i], ti.state()[i]);
      std::printf("\n");
      if (!stage_modes) {
        // Up to the first reversal the flights are the same; its step
        // started before the Taylor time and the reversal came at its end.
        EXPECT_LE(f.step_start[0], reversals[0].second);
        EXPECT_GE(f.reversals[0].t, reversals[0].second);
        EXPECT_GT(diff[0], 1e-6);  // far more than the tolerance
        EXPECT_LT(diff[0], 1.0);
        continue;
      }
      EXPECT_EQ(f.outcome, "taem") << to_string(m);
      EXPECT_LT(std::abs(f.t - static_cast<double>(rt.t)), b.t_end) << to_string(m);
      EXPECT_LT(worst_lag, b.lag) << to_string(m);
      EXPECT_LT(diff[1], b.diff) << to_string(m);
    }
    EXPECT_LT(20 * diff[1], diff[0]) << to_string(m);
  }
}

}  // namespace
}  // namespace taylorc::rk
