// Model events with RKF5(6): located by Muller's method on the step with
// G-stop, at the step ends without (terminal ones located); actions, modes,
// directions, two events in a step, events at a step boundary, right after
// a switch, assignments that jump an argument, Zeno; the log in
// TaylorIntegrator's form, compared with it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/rk/rkf_integrator.hpp"
#include "runtime/tables/table_builders.hpp"
#include "tests/rk/rk_support.hpp"

namespace taylorc::rk {
namespace {

using taylorc::testing::kFreeBall;
using taylorc::testing::kIssueBall;

template <class I>
std::vector<double> times_of(const I& in, const std::string& name) {
  std::vector<double> out;
  for (const auto& r : in.event_log())
    if (in.event_name(r) == name) out.push_back(static_cast<double>(r.t));
  return out;
}

TEST(RkfEvents, BouncingBallImpactAndApexTimes) {
  const auto k = rk_test::kernel_from(kFreeBall);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  const int n = 20;
  const auto [impacts, apexes] = testing::ball_times(10.0, 9.81, 0.9, n);
  const double t_end = impacts.back() + 0.5 * (apexes.back() - impacts.back());
  const auto r = rkf.propagate_until(t_end);
  ASSERT_EQ(r.status, IntegratorStatus::Success) << to_string(r.status);
  const auto got_i = times_of(rkf, "bounce"), got_a = times_of(rkf, "apex");
  ASSERT_EQ(got_i.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(got_a.size(), static_cast<std::size_t>(n));
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    worst = std::max(worst, std::abs(got_i[static_cast<std::size_t>(i)] - impacts[static_cast<std::size_t>(i)]) /
                                impacts[static_cast<std::size_t>(i)]);
    if (i > 0)
      worst = std::max(worst, std::abs(got_a[static_cast<std::size_t>(i)] - apexes[static_cast<std::size_t>(i)]) /
                                  apexes[static_cast<std::size_t>(i)]);
  }
  EXPECT_EQ(got_a[0], 0.0);
  std::printf("  ball: %lld steps, %lld events, %lld RHS (%lld locating), worst relative time error %.2e\n",
              static_cast<long long>(r.n_steps), static_cast<long long>(r.n_events), static_cast<long long>(r.n_rhs),
              static_cast<long long>(r.n_locate_rhs), worst);
  EXPECT_LT(worst, 1e-12);  // the solution is quadratic: RKF is exact, the location is to rounding
  for (std::size_t i = 1; i < rkf.event_log().size(); ++i) EXPECT_LE(rkf.event_log()[i - 1].t, rkf.event_log()[i].t);
}

TEST(RkfEvents, PaperRootCriterionLocatesToTheTolerance) {
  // polish_roots = false: Muller stops at |g| <= max(rel |g|, abs) (paper
  // Sec. IV B); the impact times are then right to ~tol, for fewer samples.
  const auto k = rk_test::kernel_from(kFreeBall);
  const auto [impacts, apexes] = testing::ball_times(10.0, 9.81, 0.9, 10);
  std::int64_t locate[2] = {0, 0};
  for (bool polish : {false, true}) {
    RkOptions<double> o = rk_test::tolerance(1e-10);
    o.polish_roots = polish;
    RkfIntegrator<double> rkf(*k, o);
    const auto r = rkf.propagate_until(impacts.back() + 0.01);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    const auto got = times_of(rkf, "bounce");
    ASSERT_EQ(got.size(), impacts.size());
    double worst = 0;
    for (std::size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::abs(got[i] - impacts[i]));
    locate[polish] = r.n_locate_rhs;
    std::printf("  polish %d: worst impact time error %.2e, %lld RHS locating\n", polish, worst,
                static_cast<long long>(r.n_locate_rhs));
    EXPECT_LT(worst, polish ? 1e-13 : 1e-9);
  }
  EXPECT_LT(locate[0], locate[1]);
}

TEST(RkfEvents, ZenoEndsWithAClearStatus) {
  const auto k = rk_test::kernel_from(kFreeBall);
  // The guard's step bound is set for the scales RKF resolves here: its
  // landings are exact to rounding, but below flights of ~1e-9 s the state
  // (h ~ 1e-19 m) is rounding, the error estimate rejects on rounding and
  // the ball can leave through the floor (with the default bound, 1024 eps
  // |t| = 6e-12 s, not reached by then).
  RkOptions<double> o = rk_test::tolerance(1e-12);
  o.zeno_step = 1e-7;
  RkfIntegrator<double> rkf(*k, o);
  const double g = 9.81, c = 0.9, t1 = std::sqrt(2.0 * 10.0 / g);
  const double t_zeno = t1 * (1.0 + 2.0 * c / (1.0 - c));
  const auto r = rkf.propagate_until(100.0);
  EXPECT_EQ(r.status, IntegratorStatus::Zeno) << to_string(r.status) << " at " << r.t;
  EXPECT_NEAR(r.t, t_zeno, 2e-6);
  EXPECT_GT(times_of(rkf, "bounce").size(), 100u);
  EXPECT_LT(std::abs(rkf.state()[1]), 1e-5);  // at rest
}

TEST(RkfEvents, MaxEventsBoundsTheCall) {
  const auto k = rk_test::kernel_from(kFreeBall);
  RkOptions<double> o = rk_test::tolerance(1e-12);
  o.zeno_steps = 0;
  o.max_events = 50;
  RkfIntegrator<double> rkf(*k, o);
  const auto r = rkf.propagate_until(100.0);
  EXPECT_EQ(r.status, IntegratorStatus::TooManyEvents);
  EXPECT_EQ(r.n_events, 50);
}

TEST(RkfEvents, IssueBallMatchesTheTaylorIntegratorsLog) {
  const auto k = rk_test::kernel_from(kIssueBall);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  rkf.set_table("wind", testing::issue_ball_wind());
  rkf.set_params(std::vector<double>{9.81, 0.97});
  const auto r = rkf.propagate_until(100.0);
  ASSERT_EQ(r.status, IntegratorStatus::Stopped) << to_string(r.status) << " at " << r.t;
  EXPECT_EQ(rkf.outcome(r), "timeout");
  EXPECT_NEAR(r.t, 30.0, 1e-12);
  const auto bounces = times_of(rkf, "bounce");
  EXPECT_GT(bounces.size(), 3u);
  EXPECT_EQ(rkf.modes()[0], static_cast<double>(bounces.size()));
  // Each G-stop moves one branch/segment; consecutive entries chain.
  int branch = -100, segment = -100;
  for (const auto& e : rkf.event_log()) {
    if (e.kind == EventKind::user) continue;
    EXPECT_EQ(std::abs(e.to - e.from), 1);
    int& current = e.kind == EventKind::piecewise ? branch : segment;
    if (current != -100) {
      EXPECT_EQ(e.from, current);
    }
    current = e.to;
    EXPECT_EQ(e.to - e.from, e.crossing);
  }
  EXPECT_EQ(branch, rkf.branch(0));
  EXPECT_EQ(segment, rkf.segment(0));

  // The Taylor integrator on the same kernel: same log, times agree.
  TaylorOptions<double> to;
  to.tol_abs = to.tol_rel = 1e-15;
  TaylorIntegrator<double> ti(*k, to);
  ti.set_table("wind", testing::issue_ball_wind());
  ti.set_params(std::vector<double>{9.81, 0.97});
  ASSERT_EQ(ti.propagate_until(100.0).status, IntegratorStatus::Stopped);
  ASSERT_EQ(ti.event_log().size(), rkf.event_log().size());
  double worst = 0;
  for (std::size_t i = 0; i < ti.event_log().size(); ++i) {
    const auto &a = ti.event_log()[i], &b = rkf.event_log()[i];
    EXPECT_EQ(a.kind, b.kind) << i;
    EXPECT_EQ(a.index, b.index) << i;
    EXPECT_EQ(a.crossing, b.crossing) << i;
    EXPECT_EQ(a.from, b.from) << i;
    EXPECT_EQ(a.to, b.to) << i;
    worst = std::max(worst, std::abs(a.t - b.t));
  }
  std::printf("  issue ball: %zu log entries, %lld steps, %lld RHS (%lld locating); worst |t_RKF - t_Taylor| %.2e\n",
              rkf.event_log().size(), static_cast<long long>(r.n_steps), static_cast<long long>(r.n_rhs),
              static_cast<long long>(r.n_locate_rhs), worst);
  EXPECT_LT(worst, 1e-8);
  EXPECT_LT((rkf.state() - ti.state()).norm(), 1e-8);
}

TEST(RkfEvents, WithoutGstopEventsFireAtStepEndsAndStopIsLocated) {
  const auto k = rk_test::kernel_from(kIssueBall);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12, false));
  rkf.set_table("wind", testing::issue_ball_wind());
  rkf.set_params(std::vector<double>{9.81, 0.97});
  const auto r = rkf.propagate_until(100.0);
  ASSERT_EQ(r.status, IntegratorStatus::Stopped);
  EXPECT_NEAR(r.t, 30.0, 1e-12);  // located
  EXPECT_EQ(rkf.gstop_count(EventKind::piecewise), 0);
  EXPECT_EQ(rkf.gstop_count(EventKind::table), 0);
  EXPECT_GT(times_of(rkf, "bounce").size(), 3u);
  // Bounces are applied at the end of the step that went below the ground.
  RkfIntegrator<double> g(*k, rk_test::tolerance(1e-12));
  g.set_table("wind", testing::issue_ball_wind());
  g.set_params(std::vector<double>{9.81, 0.97});
  ASSERT_EQ(g.propagate_until(100.0).status, IntegratorStatus::Stopped);
  const auto a = times_of(rkf, "bounce"), b = times_of(g, "bounce");
  ASSERT_GE(a.size(), 1u);
  EXPECT_GT(a[0], b[0]);  // later than the root
  std::printf("  no G-stop: first bounce at %.10f (located with G-stop: %.10f)\n", a[0], b[0]);
  // Without locating the stop either, the run ends past 30.
  RkOptions<double> o = rk_test::tolerance(1e-12, false);
  o.locate_stop_events = false;
  RkfIntegrator<double> late(*k, o);
  late.set_table("wind", testing::issue_ball_wind());
  late.set_params(std::vector<double>{9.81, 0.97});
  const auto rl = late.propagate_until(100.0);
  ASSERT_EQ(rl.status, IntegratorStatus::Stopped);
  EXPECT_GT(rl.t, 30.0);
}

TEST(RkfEvents, WithoutGstopModesHoldPerStage) {
  // x' = m, m = 1 -> 2 when x reaches 1: x = t up to t = 1, then 2t - 1.
  const char* src = R"(model flip
state x = 0
mode m = 1
der x = m
event flip: x - 1 up -> m = 2
)";
  const auto k = rk_test::kernel_from(src);
  const double t_end = 3.0, exact = 2 * t_end - 1;
  double err[3];
  for (int variant = 0; variant < 3; ++variant) {
    RkOptions<double> o = rk_test::tolerance(1e-10, variant == 2);
    o.stage_modes = variant == 1;
    RkfIntegrator<double> rkf(*k, o);
    const auto r = rkf.propagate_until(t_end);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    ASSERT_EQ(rkf.event_log().size(), 1u);
    EXPECT_EQ(rkf.modes()[0], 2.0);
    err[variant] = std::abs(rkf.state()[0] - exact);
    std::printf("  mode flip, %s: error %.2e, event logged at %.6f, %lld steps, %lld rejected\n",
                variant == 0   ? "no G-stop, modes at step ends"
                : variant == 1 ? "no G-stop, modes per stage  "
                               : "G-stop                       ",
                err[variant], rkf.event_log()[0].t, static_cast<long long>(r.n_steps),
                static_cast<long long>(r.n_rejected));
    if (variant < 2) {
      EXPECT_GE(rkf.event_log()[0].t, 1.0);  // fires at the end of the step that crossed
    }
  }
  EXPECT_LT(err[2], 1e-12);
  EXPECT_LT(err[1], err[0]);
  EXPECT_GT(err[1], 100 * err[2]);
}

// x = cos t (x'' = -x): up-crossings of x at 3pi/2 + 2 pi k, down at pi/2 + 2 pi k.
const char* kHarmonic = R"(model osc
state x = 1
state v = 0
der x = v
der v = -x
event rise: x up -> record
event fall: x down -> record
event turn: v any -> record
)";

TEST(RkfEvents, DirectionsForwardAndBackward) {
  const auto k = rk_test::kernel_from(kHarmonic);
  const double pi = testing::pi<double>();
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  ASSERT_EQ(rkf.propagate_until(10.0).status, IntegratorStatus::Success);
  const auto up = times_of(rkf, "rise"), down = times_of(rkf, "fall"), any = times_of(rkf, "turn");
  ASSERT_EQ(up.size(), 1u);    // 3pi/2 = 4.71 (7pi/2 = 11.0 > 10)
  ASSERT_EQ(down.size(), 2u);  // pi/2, 5pi/2
  // v = -sin t: 0 (v = 0 at the start, moving down: a crossing at the
  // start fires), pi, 2pi, 3pi.
  ASSERT_EQ(any.size(), 4u);
  EXPECT_NEAR(up[0], 1.5 * pi, 1e-10);
  EXPECT_NEAR(down[0], 0.5 * pi, 1e-10);
  EXPECT_NEAR(down[1], 2.5 * pi, 1e-10);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(any[static_cast<std::size_t>(i)], i * pi, 1e-10);
  // Crossing signs in time.
  for (const auto& e : rkf.event_log()) {
    if (rkf.event_name(e) == "rise") {
      EXPECT_EQ(e.crossing, 1);
    }
    if (rkf.event_name(e) == "fall") {
      EXPECT_EQ(e.crossing, -1);
    }
  }
  // Backward from 10 to 0.5: the same events in reverse time order,
  // directions still in time.
  rkf.clear_event_log();
  ASSERT_EQ(rkf.propagate_until(0.5).status, IntegratorStatus::Success);
  const auto up_b = times_of(rkf, "rise"), down_b = times_of(rkf, "fall");
  ASSERT_EQ(up_b.size(), 1u);
  ASSERT_EQ(down_b.size(), 2u);
  EXPECT_NEAR(up_b[0], 1.5 * pi, 1e-9);
  EXPECT_NEAR(down_b[0], 2.5 * pi, 1e-9);
  EXPECT_NEAR(down_b[1], 0.5 * pi, 1e-9);
  for (const auto& e : rkf.event_log()) {
    if (rkf.event_name(e) == "rise") {
      EXPECT_EQ(e.crossing, 1);
    }
    if (rkf.event_name(e) == "fall") {
      EXPECT_EQ(e.crossing, -1);
    }
  }
}

TEST(RkfEvents, TwoEventsInOneStepTheEarlierWins) {
  const char* src = R"(model two
state x = 0
der x = 1
event a: t - 0.7 up -> record
event b: t - 0.7000001 up -> record
event c: x - 0.3 up -> record
)";
  const auto k = rk_test::kernel_from(src);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-6));  // x = t: one long step
  ASSERT_EQ(rkf.propagate_until(1.0).status, IntegratorStatus::Success);
  ASSERT_EQ(rkf.event_log().size(), 3u);
  EXPECT_EQ(rkf.event_name(rkf.event_log()[0]), "c");
  EXPECT_EQ(rkf.event_name(rkf.event_log()[1]), "a");
  EXPECT_EQ(rkf.event_name(rkf.event_log()[2]), "b");
  EXPECT_NEAR(rkf.event_log()[0].t, 0.3, 1e-14);
  EXPECT_NEAR(rkf.event_log()[1].t, 0.7, 1e-14);
  EXPECT_NEAR(rkf.event_log()[2].t, 0.7000001, 1e-14);
}

TEST(RkfEvents, EventExactlyAtAStepEndFiresOnce) {
  const char* src = "model edge\nstate x = 0\nder x = 1\nevent hit: t - 1 up -> record\n";
  const auto k = rk_test::kernel_from(src);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-10));
  ASSERT_EQ(rkf.propagate_until(1.0).status, IntegratorStatus::Success);
  ASSERT_EQ(rkf.event_log().size(), 1u);
  EXPECT_EQ(rkf.event_log()[0].t, 1.0);
  ASSERT_EQ(rkf.propagate_until(2.0).status, IntegratorStatus::Success);
  EXPECT_EQ(rkf.event_log().size(), 1u);
}

TEST(RkfEvents, EventRightAfterASwitchAndAnAssignmentAcrossABreakpoint) {
  // x' = 1 below 1, 2 above; at x = 2 reset to 0 (the argument jumps back
  // over the breakpoint): period 1.5, x(4.2) = 1 + 2 * 0.2.
  const char* src = R"(model saw
state x = 0
der x = piecewise(x) {
    < 1 : 1
    else : 2
}
event at_one: x - 1 up -> record
event reset: x - 2 up -> x = 0
)";
  const auto k = rk_test::kernel_from(src);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  const auto r = rkf.propagate_until(4.2);
  ASSERT_EQ(r.status, IntegratorStatus::Success) << to_string(r.status);
  EXPECT_NEAR(rkf.state()[0], 1.4, 1e-11);
  const auto ones = times_of(rkf, "at_one"), resets = times_of(rkf, "reset");
  ASSERT_EQ(ones.size(), 3u);
  ASSERT_EQ(resets.size(), 2u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ones[static_cast<std::size_t>(i)], 1.0 + 1.5 * i, 1e-11);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(resets[static_cast<std::size_t>(i)], 1.5 + 1.5 * i, 1e-11);
  // Switch and event at x = 1 in the same cut; the reset's jump is a G-stop
  // with crossing 0.
  int jumps = 0;
  for (const auto& e : rkf.event_log())
    if (e.kind == EventKind::piecewise && e.crossing == 0) {
      ++jumps;
      EXPECT_EQ(e.from, 1);
      EXPECT_EQ(e.to, 0);
    }
  EXPECT_EQ(jumps, 2);
  EXPECT_EQ(rkf.gstop_count(EventKind::piecewise), 5);  // 3 crossings + 2 jumps
}

TEST(RkfEvents, StopEventEndsOnTheRoot) {
  const char* src = R"(model fall
state h = 100
state v = 0
der h = v
der v = -9.81 + 0.01 * v^2
event ground: h down -> stop
)";
  const auto k = rk_test::kernel_from(src);
  for (bool gstop : {true, false}) {
    RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12, gstop));
    const auto r = rkf.propagate_until(1000.0);
    ASSERT_EQ(r.status, IntegratorStatus::Stopped);
    EXPECT_EQ(rkf.outcome(r), "ground");
    EXPECT_LT(std::abs(rkf.state()[0]), 1e-9) << gstop;
    EXPECT_EQ(r.stop_event, 0);
  }
}

// A sliding surface (as OdeintEvents.StageModesLatchACrossingTheStepEndDoesNotShow): after `flip` the new mode
// drives x back below 1, so a step whose stages pass x = 1 ends with x < 1. The stage's crossing is latched and
// fires with the step; before, RKF5(6) without G-stop fired it late (x(3) = +1.137 instead of -1 at both
// tolerances). Exact: x = t up to 1, then 2 - t.
// x' = m, m = 1 from x = 0, with the event `flip: x - 1 <event>`, flown by RKF5(6) without G-stop to t = 3
// at tolerances 1e-8 and 1e-12; check(rkf, result, tol) after each flight that succeeded.
template <class Check>
void fly_sliding_surface(const std::string& event, Check&& check) {
  const auto k =
      rk_test::kernel_from("model slide\nstate x = 0\nmode m = 1\nder x = m\nevent flip: x - 1 " + event + "\n");
  for (double tol : {1e-8, 1e-12}) {
    RkOptions<double> o = rk_test::tolerance(tol);
    o.gstop = false;
    RkfIntegrator<double> rkf(*k, o);
    const auto r = rkf.propagate_until(3.0);
    ASSERT_EQ(r.status, IntegratorStatus::Success) << tol;
    check(rkf, r, tol);
  }
}

TEST(RkfEvents, StageModesLatchACrossingTheStepEndDoesNotShow) {
  fly_sliding_surface("up -> m = -1", [](const RkfIntegrator<double>& rkf, const auto& r, double tol) {
    ASSERT_EQ(rkf.event_log().size(), 1u) << tol;
    EXPECT_EQ(rkf.modes()[0], -1.0);
    const double t_flip = rkf.event_log()[0].t;
    std::printf("  sliding surface rkf56 tol %.0e: flip logged at t - 1 = %.2e, x(3) + 1 = %.2e (%lld steps)\n", tol,
                t_flip - 1.0, rkf.state()[0] + 1.0, static_cast<long long>(r.n_steps));
    // RKF5(6)'s estimate is blind to the jump, and its steps grow 5x over a piecewise-constant f: the flip fires
    // at the end of the step over the root (t = 1.95), x(3) within a unit of -1 (before: +1.137).
    EXPECT_GT(t_flip, 1.0);
    EXPECT_LT(t_flip, 2.0);
    EXPECT_NEAR(rkf.state()[0], -1.0, 1.0);
  });
}

// The same surface with an `any` event that toggles the mode: fired on a stage's crossing, the step end is still
// below x = 1 and the function falls away from the root from there on. That is not a second crossing (down): the
// sign after the latched crossing holds until the function reaches it or moves away without crossing. Before, the
// next step end fired `flip` again and m went back to +1.
TEST(RkfEvents, AnyDirectionEventLatchedOnAStageFiresOnce) {
  fly_sliding_surface("any -> m = -m", [](const RkfIntegrator<double>& rkf, const auto&, double tol) {
    EXPECT_EQ(rkf.event_log().size(), 1u) << tol;
    EXPECT_EQ(rkf.modes()[0], -1.0) << tol;
    EXPECT_NEAR(rkf.state()[0], -1.0, 1.0) << tol;
  });
}

}  // namespace
}  // namespace taylorc::rk
