// The bouncing ball: impact and apex times against the closed form, the
// Zeno limit, and the issue's full model (piecewise drag, wind table, mode,
// terminal event).
#include <cmath>

#include "runtime/tables/table_builders.hpp"
#include "tests/gstop/gstop_support.hpp"
#include "tests/support/reference_real.hpp"

namespace taylorc {
namespace {

using gstop_test::kernel_from;
using gstop_test::relative_error;
using gstop_test::times_of;
using gstop_test::tolerance;
using testing::kFreeBall;
using testing::kIssueBall;

TEST(BouncingBall, ImpactAndApexTimesMatchTheClosedForm) {
  const auto k = kernel_from(kFreeBall);
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const int n = 20;
  const testing::BallTimes ref = testing::ball_times(10.0, 9.81, 0.9, n);
  // Just past impact 20, before its apex.
  const double t_end = ref.impacts.back() + 0.5 * (ref.apexes.back() - ref.impacts.back());
  const auto r = ti.propagate_until(t_end);
  ASSERT_EQ(r.status, IntegratorStatus::Success) << to_string(r.status);
  EXPECT_EQ(ti.outcome(r), "t_end");
  const auto impacts = times_of(ti, "bounce");
  const auto apexes = times_of(ti, "apex");
  ASSERT_EQ(impacts.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(apexes.size(), static_cast<std::size_t>(n));  // apex_0 .. apex_19
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    worst = std::max(worst, relative_error(impacts[i], ref.impacts[i]));
    EXPECT_LT(relative_error(impacts[i], ref.impacts[i]), 1e-12) << "impact " << i + 1;
    if (i == 0) EXPECT_EQ(apexes[0], 0.0);
    else EXPECT_LT(relative_error(apexes[i], ref.apexes[i]), 1e-12) << "apex " << i;
  }
  RecordProperty("worst_relative_impact_error", std::to_string(worst));
  // The log is in time order, alternating apex and impact.
  const auto& log = ti.event_log();
  for (std::size_t i = 1; i < log.size(); ++i) EXPECT_LE(log[i - 1].t, log[i].t);
  EXPECT_EQ(ti.gstop_count(EventKind::piecewise), 0);
}

// The same in extended precision: impact times to ~100 ulp of the type.
template <class T>
void extended_ball(T tol, double max_ulps) {
  const auto k = kernel_from<T>(kFreeBall);
  TaylorIntegrator<T> ti(*k, tolerance<T>(tol));
  const T g = T(9.81), c = T(0.9), t1 = math::sqrt(T(2) * T(10) / g);
  ASSERT_EQ(ti.propagate_until(T(25)).status, IntegratorStatus::Success);
  T expected = t1, cn = T(1);
  int n = 0;
  double worst = 0;
  for (const auto& e : ti.event_log()) {
    if (ti.event_name(e) != "bounce") continue;
    worst = std::max(worst, static_cast<double>(math::fabs(e.t - expected) / expected / math::epsilon<T>()));
    cn *= c;
    expected += T(2) * cn * t1;
    ++n;
  }
  EXPECT_GE(n, 10);
  EXPECT_LT(worst, max_ulps) << "worst error in ulps";
}

TEST(BouncingBall, LongDoubleImpactTimes) { extended_ball<long double>(1e-19L, 50); }
TEST(BouncingBall, Float128ImpactTimes) {
#ifdef TAYLORC_HAS_FLOAT128
  extended_ball<__float128>(__float128(1e-33), 50);
#else
  TAYLORC_SKIP_WITHOUT_FLOAT128();
#endif
}

TEST(BouncingBall, ZenoEndsWithAClearStatusAtTheAccumulationTime) {
  const auto k = kernel_from(kFreeBall);
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  const double g = 9.81, c = 0.9, t1 = std::sqrt(2.0 * 10.0 / g);
  const double t_zeno = t1 * (1.0 + 2.0 * c / (1.0 - c));  // t1 + 2 t1 sum c^n
  const auto r = ti.propagate_until(100.0);
  EXPECT_EQ(r.status, IntegratorStatus::Zeno) << to_string(r.status) << " at t = " << r.t;
  EXPECT_EQ(ti.outcome(r), "zeno");
  EXPECT_NEAR(r.t, t_zeno, 1e-9);
  const std::size_t bounces = times_of(ti, "bounce").size();
  EXPECT_GT(bounces, 200u);
  EXPECT_LT(bounces, 2000u);
  // |v| at the end is tiny: the ball has come to rest.
  EXPECT_LT(std::abs(ti.state()[1]), 1e-8);
}

TEST(BouncingBall, ZenoGuardOffMaxEventsStillBoundsTheCall) {
  const auto k = kernel_from(kFreeBall);
  TaylorOptions<double> o = tolerance(1e-15);
  o.events.zeno_steps = 0;
  o.events.max_events = 500;
  TaylorIntegrator<double> ti(*k, o);
  const auto r = ti.propagate_until(100.0);
  EXPECT_EQ(r.status, IntegratorStatus::TooManyEvents);
  EXPECT_EQ(r.n_events, 500);
}

TEST(BouncingBall, IssueModelStopsOnTimeoutWithConsistentLog) {
  const auto k = kernel_from(kIssueBall);
  TaylorIntegrator<double> ti(*k, tolerance(1e-14));
  ti.set_table("wind", testing::issue_ball_wind());
  // c = 0.97: drag and bounces do not come to rest (Zeno) before t = 30.
  ti.set_params(std::vector<double>{9.81, 0.97});
  const auto r = ti.propagate_until(100.0);
  ASSERT_EQ(r.status, IntegratorStatus::Stopped) << to_string(r.status) << " at " << r.t;
  EXPECT_EQ(ti.outcome(r), "timeout");
  EXPECT_EQ(r.t, 30.0);
  const auto bounces = times_of(ti, "bounce");
  EXPECT_GT(bounces.size(), 3u);
  EXPECT_EQ(ti.modes()[0], static_cast<double>(bounces.size()));
  EXPECT_GT(ti.gstop_count(EventKind::piecewise), 2);
  EXPECT_GT(ti.gstop_count(EventKind::table), 2);
  // Each G-stop moves one branch/segment; consecutive entries chain.
  int branch = -100, segment = -100;
  for (const auto& e : ti.event_log()) {
    if (e.kind == EventKind::user) continue;
    EXPECT_EQ(std::abs(e.to - e.from), 1);
    int& current = e.kind == EventKind::piecewise ? branch : segment;
    if (current != -100) {
      EXPECT_EQ(e.from, current);
    }
    current = e.to;
    // Up-crossings go to the next branch.
    EXPECT_EQ(e.to - e.from, e.crossing);
  }
  EXPECT_EQ(branch, ti.branch(0));
  EXPECT_EQ(segment, ti.segment(0));
  for (std::size_t i = 1; i < ti.event_log().size(); ++i) EXPECT_LE(ti.event_log()[i - 1].t, ti.event_log()[i].t);
}

TEST(BouncingBall, MissingTableDataIsAnErrorNamingTheTable) {
  const auto k = kernel_from(kIssueBall);
  TaylorIntegrator<double> ti(*k, tolerance(1e-14));
  try {
    ti.propagate_until(1.0);
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'wind'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ti.set_table("nope", tables::linear_table(Eigen::Vector2d(0, 1), Eigen::Vector2d(0, 1))),
               std::out_of_range);
}

}  // namespace
}  // namespace taylorc
