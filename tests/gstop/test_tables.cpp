// Runtime tables: knot crossings are G-stops, the ends are held constant.
#include <cmath>

#include "runtime/tables/table_builders.hpp"
#include "tests/gstop/gstop_support.hpp"

namespace taylorc {
namespace {

using gstop_test::kernel_from;
using gstop_test::tolerance;

tables::Table spline_of_t() {
  Eigen::VectorXd x(7), y(7);
  x << 0.0, 0.7, 1.5, 2.2, 3.0, 4.1, 5.0;
  y << 1.0, 2.0, 0.5, -1.0, 0.3, 1.7, 0.9;
  return tables::natural_spline_table(x, y);
}

// x' = s(t): x(T) - x(t0) is the spline's integral.
const char* kQuadrature = R"(model quadrature
state x = 0
table s(t)
der x = s(t)
)";

TEST(Tables, IntegralOfASplineOfTimeIsExact) {
  const auto k = kernel_from(kQuadrature);
  const tables::Table s = spline_of_t();
  for (double t0 : {-1.0, 0.0, 0.3}) {
    TaylorIntegrator<double> ti(*k, tolerance(1e-15));
    ti.set_table("s", s);
    ti.set_time(t0);
    const double T = 6.5;  // past the last knot: the end value held
    const auto r = ti.propagate_until(T);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    const double exact = s.integral(t0, T);
    EXPECT_LT(std::abs(ti.state()[0] - exact), 1e-13) << "t0 = " << t0 << ": " << ti.state()[0] << " vs " << exact;
    // Every knot after t0 is crossed once, upwards; starting on knot 0 is no crossing.
    int expected = 0;
    for (Eigen::Index i = 0; i < s.knots().size(); ++i) expected += s.knots()[i] > t0;
    EXPECT_EQ(ti.gstop_count(EventKind::table), expected) << t0;
    EXPECT_EQ(ti.segment(0), s.segments());  // above the last knot
    for (const auto& e : ti.event_log()) {
      EXPECT_EQ(e.kind, EventKind::table);
      EXPECT_EQ(e.crossing, 1);
      EXPECT_NEAR(e.t, s.knots()[e.to], 1e-15);  // knot i + 1 starts segment i + 1
    }
  }
  // Without G-stop the steps run through the knots.
  TaylorOptions<double> o = tolerance(1e-15);
  o.events.gstop = false;
  TaylorIntegrator<double> ti(*k, o);
  ti.set_table("s", s);
  ASSERT_EQ(ti.propagate_until(6.5).status, IntegratorStatus::Success);
  EXPECT_GT(std::abs(ti.state()[0] - s.integral(0.0, 6.5)), 1e-6);
}

// A table of an oscillating state: y = sin t goes up and down through the
// knots (and beyond both ends, where the end values hold).
const char* kOscillating = R"(model oscillating
state y = 0
state z = 1
state x = 0
table s(y)
der y = z
der z = -y
der x = s(y)
)";

tables::Table spline_of_y() {
  Eigen::VectorXd x(5), y(5);
  x << -0.8, -0.3, 0.0, 0.4, 0.9;
  y << 0.5, -0.2, 0.1, 0.8, -0.4;
  return tables::natural_spline_table(x, y);
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, long double).
void gauss_legendre(int n, std::vector<long double>& nodes, std::vector<long double>& weights) {
  nodes.assign(static_cast<std::size_t>(n), 0.0L);
  weights.assign(static_cast<std::size_t>(n), 0.0L);
  const long double pi = 3.141592653589793238462643383279502884L;
  for (int i = 0; i < n; ++i) {
    long double x = std::cos(pi * (i + 0.75L) / (n + 0.5L)), dp = 0.0L;
    for (int it = 0; it < 100; ++it) {
      long double p0 = 1.0L, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0L);
      const long double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-19L) break;
    }
    nodes[static_cast<std::size_t>(i)] = x;
    weights[static_cast<std::size_t>(i)] = 2.0L / ((1.0L - x * x) * dp * dp);
  }
}

// Reference: between consecutive knot-crossing times of sin t the
// integrand s(sin t) is analytic; Gauss-Legendre (30 points) on each piece.
long double reference_integral(const tables::Table& s, double T, int* crossings) {
  std::vector<long double> cuts{0.0L, static_cast<long double>(T)};
  const long double pi = 3.141592653589793238462643383279502884L;
  *crossings = 0;
  for (Eigen::Index i = 0; i < s.knots().size(); ++i) {
    const long double a = std::asin(static_cast<long double>(s.knots()[i]));
    for (int n = -1; n <= static_cast<int>(T / (2 * pi)) + 1; ++n)
      for (long double c : {a + 2 * pi * n, pi - a + 2 * pi * n})
        if (c > 0 && c < T) {
          cuts.push_back(c);
          ++*crossings;
        }
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<long double> nodes, weights;
  gauss_legendre(30, nodes, weights);
  long double sum = 0.0L;
  for (std::size_t j = 1; j < cuts.size(); ++j) {
    const long double a = cuts[j - 1], b = cuts[j], mid = (a + b) / 2, half = (b - a) / 2;
    // The segment of this piece, from its midpoint (the pieces' ends are knots).
    const int seg = s.segment(static_cast<double>(std::sin(mid)));
    const auto rec = s.segment_coefficients(seg);
    for (std::size_t q = 0; q < nodes.size(); ++q) {
      const long double d = std::sin(mid + half * nodes[q]) - rec[0];
      sum += weights[q] * half * (rec[1] + d * (rec[2] + d * (rec[3] + d * rec[4])));
    }
  }
  return sum;
}

TEST(Tables, KnotsCrossedBothWaysMatchAnIndependentReference) {
  const auto k = kernel_from(kOscillating);
  const tables::Table s = spline_of_y();
  const double T = 20.0;
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  ti.set_table("s", s);
  const auto r = ti.propagate_until(T);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  int crossings = 0;
  const long double ref = reference_integral(s, T, &crossings);
  EXPECT_LT(std::abs(static_cast<long double>(ti.state()[2]) - ref), 1e-13L)
      << ti.state()[2] << " vs " << static_cast<double>(ref);
  EXPECT_EQ(ti.gstop_count(EventKind::table), crossings);
  int up = 0, down = 0;
  for (const auto& e : ti.event_log()) {
    (e.crossing > 0 ? up : down)++;
    // Knot crossing times are where sin t is the knot.
    const double knot = s.knots()[std::max(e.from, e.to)];
    EXPECT_NEAR(std::sin(e.t), knot, 1e-14);
  }
  EXPECT_GT(up, 5);
  EXPECT_GT(down, 5);

  // Without G-stop: visibly worse.
  TaylorOptions<double> o = tolerance(1e-15);
  o.events.gstop = false;
  TaylorIntegrator<double> off(*k, o);
  off.set_table("s", s);
  ASSERT_EQ(off.propagate_until(T).status, IntegratorStatus::Success);
  EXPECT_GT(std::abs(static_cast<long double>(off.state()[2]) - ref), 1e-9L);
}

TEST(Tables, InitialSegmentOnAKnotFollowsTheMotion) {
  // y starts on knot 0.0 going up (z = 1): segment 2, no G-stop at t0;
  // going down (z = -1): segment 1.
  const auto k = kernel_from(kOscillating);
  for (double z : {1.0, -1.0}) {
    TaylorIntegrator<double> ti(*k, tolerance(1e-15));
    ti.set_table("s", spline_of_y());
    Vector<double> x0(3);
    x0 << 0.0, z, 0.0;
    ti.set_state(x0);
    ASSERT_EQ(ti.propagate_until(0.1).status, IntegratorStatus::Success);
    EXPECT_EQ(ti.segment(0), z > 0 ? 2 : 1);
    EXPECT_TRUE(ti.event_log().empty());
  }
}

}  // namespace
}  // namespace taylorc
