#include "runtime/tables/table_builders.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace taylorc::tables {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double a : v) out[i++] = a;
  return out;
}

// Value, first and second derivative at the right end of segment i.
struct Ends {
  double value, slope, curvature;
};
Ends right_end(const Table& t, int i) {
  const auto c = t.coefficients().row(i);
  const double h = t.knots()[i + 1] - t.knots()[i];
  return {c[0] + h * (c[1] + h * (c[2] + h * c[3])), c[1] + h * (2 * c[2] + 3 * h * c[3]), 2 * c[2] + 6 * h * c[3]};
}

TEST(LinearTable, InterpolatesStraightLines) {
  const Table t = linear_table(vec({0, 1, 3}), vec({1, 3, 2}));
  EXPECT_DOUBLE_EQ(t.evaluate(0.5), 2.0);
  EXPECT_DOUBLE_EQ(t.evaluate(2.0), 2.5);
  EXPECT_DOUBLE_EQ(t.derivative(2.0), -0.5);
  EXPECT_DOUBLE_EQ(t.evaluate(3.0), 2.0);
  EXPECT_NEAR(t.integral(0, 3), 2.0 + 5.0, 1e-15);
}

TEST(NaturalSpline, ReproducesLinearFunctionsExactly) {
  const Eigen::VectorXd x = vec({-1, 0.5, 0.7, 2, 4.5, 5});
  const Eigen::VectorXd y = 3.0 * x.array() - 2.0;
  const Table t = natural_spline_table(x, y);
  for (double s = -1; s <= 5; s += 0.173) {
    EXPECT_NEAR(t.evaluate(s), 3 * s - 2, 1e-14);
    EXPECT_NEAR(t.derivative(s), 3, 1e-14);
  }
  EXPECT_NEAR(t.coefficients().col(2).cwiseAbs().maxCoeff(), 0.0, 1e-14);
  EXPECT_NEAR(t.coefficients().col(3).cwiseAbs().maxCoeff(), 0.0, 1e-14);
}

TEST(NaturalSpline, HandSolvedThreePoints) {
  // x = 0, 1, 2; y = 0, 1, 0: 4 M_1 = 6 (-1 - 1), M_1 = -3, so segment 0 is
  // 1.5 d - 0.5 d^3 and S(0.5) = 0.6875.
  const Table t = natural_spline_table(vec({0, 1, 2}), vec({0, 1, 0}));
  EXPECT_NEAR(t.coefficients()(0, 1), 1.5, 1e-15);
  EXPECT_NEAR(t.coefficients()(0, 2), 0.0, 1e-15);
  EXPECT_NEAR(t.coefficients()(0, 3), -0.5, 1e-15);
  EXPECT_NEAR(t.evaluate(0.5), 0.6875, 1e-15);
  EXPECT_NEAR(t.evaluate(1.5), 0.6875, 1e-15);
  // Integral: 2 * int_0^1 (1.5 d - 0.5 d^3) = 2 * (0.75 - 0.125).
  EXPECT_NEAR(t.integral(0, 2), 1.25, 1e-15);
}

TEST(NaturalSpline, InterpolatesIsC2AndHasNaturalEnds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> gap(0.05, 2.0), value(-3, 3);
  const int n = 40;
  Eigen::VectorXd x(n + 1), y(n + 1);
  x[0] = -1;
  for (int i = 0; i <= n; ++i) {
    if (i > 0) x[i] = x[i - 1] + gap(rng);
    y[i] = value(rng);
  }
  const Table t = natural_spline_table(x, y);
  for (int i = 0; i < n; ++i) {
    EXPECT_DOUBLE_EQ(t.coefficients()(i, 0), y[i]);
    const Ends e = right_end(t, i);
    EXPECT_NEAR(e.value, y[i + 1], 1e-12);
    if (i + 1 < n) {
      EXPECT_NEAR(e.slope, t.coefficients()(i + 1, 1), 1e-11) << i;
      EXPECT_NEAR(e.curvature, 2 * t.coefficients()(i + 1, 2), 1e-10) << i;
    } else {
      EXPECT_NEAR(e.curvature, 0.0, 1e-10);
    }
  }
  EXPECT_EQ(t.coefficients()(0, 2), 0.0);
}

TEST(NaturalSpline, IntegralMatchesSimpsonOnEachPiece) {
  // Simpson's rule is exact for cubics: applied between consecutive knots
  // (and the interval ends) it is an independent exact integral.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> gap(0.1, 1.5), value(-2, 2);
  const int n = 25;
  Eigen::VectorXd x(n + 1), y(n + 1);
  x[0] = 0;
  for (int i = 0; i <= n; ++i) {
    if (i > 0) x[i] = x[i - 1] + gap(rng);
    y[i] = value(rng);
  }
  const Table t = natural_spline_table(x, y);
  auto simpson = [&](double a, double b) {
    std::vector<double> cuts{a};
    for (int i = 0; i <= n; ++i)
      if (x[i] > a && x[i] < b) cuts.push_back(x[i]);
    cuts.push_back(b);
    double sum = 0;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double l = cuts[i], r = cuts[i + 1], m = (l + r) / 2;
      sum += (r - l) / 6 * (t.evaluate(l) + 4 * t.evaluate(m) + t.evaluate(r));
    }
    return sum;
  };
  std::uniform_real_distribution<double> where(-2.0, x[n] + 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double a = where(rng), b = where(rng);
    EXPECT_NEAR(t.integral(a, b), a < b ? simpson(a, b) : -simpson(b, a), 1e-13 * (1 + x[n]));
  }
}

TEST(NaturalSpline, TwoPointsIsTheLine) {
  const Table t = natural_spline_table(vec({1, 3}), vec({2, 6}));
  EXPECT_DOUBLE_EQ(t.evaluate(2), 4);
}

TEST(Pchip, MatlabSlopesForAnOscillatingExample) {
  // x = 1..5, y = [1 3 2 4 2]: slopes del = [2 -1 2 -2] change sign at every
  // interior point, so d_2..d_4 = 0. Ends (pchipend, h1 = h2 = 1):
  // d_1 = ((2+1) 2 - (-1)) / 2 = 3.5, d_5 = ((2+1)(-2) - 2) / 2 = -4; neither
  // exceeds 3 |del| so neither is clamped.
  const Eigen::VectorXd x = vec({1, 2, 3, 4, 5}), y = vec({1, 3, 2, 4, 2});
  const Eigen::VectorXd d = pchip_slopes(x, y);
  const Eigen::VectorXd expected = vec({3.5, 0, 0, 0, -4});
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(d[i], expected[i]) << i;
  const Table t = pchip_table(x, y);
  // Hermite on [1, 2] with d = 3.5, 0: c2 = 3*2 - 7 = -1, c3 = 3.5 - 4 = -0.5.
  EXPECT_DOUBLE_EQ(t.evaluate(1.5), 1 + 1.75 - 0.25 - 0.0625);  // 2.4375
  EXPECT_DOUBLE_EQ(t.evaluate(2.5), 2.5);                       // 3 - 3/4 + 2/8
  EXPECT_DOUBLE_EQ(t.evaluate(4.5), 3.5);                       // 4 - 2/4 + 0
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(t.evaluate(x[i]), y[i]);
  EXPECT_DOUBLE_EQ(t.derivative(5.0), -4);
}

TEST(Pchip, MatlabSlopesWithUnequalSpacing) {
  // x = [0 1 3 4], y = [0 2 3 7]: h = [1 2 1], del = [2 0.5 4].
  // d_2 = 1 / (w1/del_2 + w2/del_1), w1 = (2 h_1 + h_2)/(3 hs) = 4/9,
  //   w2 = (h_1 + 2 h_2)/(3 hs) = 5/9: 1 / (8/9 + 5/18) = 6/7.
  // d_3: w1 = (2*2 + 1)/9 = 5/9 on del_3 = 4, w2 = 4/9 on del_2: 36/37.
  // d_1 = ((2+2) 2 - 0.5)/3 = 2.5; d_4 = ((2+2) 4 - 0.5)/3 = 31/6.
  const Eigen::VectorXd d = pchip_slopes(vec({0, 1, 3, 4}), vec({0, 2, 3, 7}));
  EXPECT_DOUBLE_EQ(d[0], 2.5);
  EXPECT_DOUBLE_EQ(d[1], 6.0 / 7.0);
  EXPECT_DOUBLE_EQ(d[2], 36.0 / 37.0);
  EXPECT_DOUBLE_EQ(d[3], 31.0 / 6.0);
}

TEST(Pchip, EndSlopeSafeguards) {
  // del = [1 -10]: the three-point end slope 6.5 exceeds 3 del_1 with a
  // sign change next to it: clamped to 3. Right end: -15.5, kept.
  const Eigen::VectorXd a = pchip_slopes(vec({0, 1, 2}), vec({0, 1, -9}));
  EXPECT_DOUBLE_EQ(a[0], 3.0);
  EXPECT_DOUBLE_EQ(a[1], 0.0);
  EXPECT_DOUBLE_EQ(a[2], -15.5);
  // del = [1 5]: the end formula gives -1, against the sign of del_1: 0.
  // Interior: 1 / (0.5/5 + 0.5/1) = 5/3. Right end: (3*5 - 1)/2 = 7.
  const Eigen::VectorXd b = pchip_slopes(vec({0, 1, 2}), vec({0, 1, 6}));
  EXPECT_DOUBLE_EQ(b[0], 0.0);
  EXPECT_DOUBLE_EQ(b[1], 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(b[2], 7.0);
  // Two points: the line.
  const Eigen::VectorXd c = pchip_slopes(vec({0, 2}), vec({1, 2}));
  EXPECT_DOUBLE_EQ(c[0], 0.5);
  EXPECT_DOUBLE_EQ(c[1], 0.5);
}

TEST(Pchip, MonotoneDataStaysMonotone) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> gap(0.01, 3.0), rise(0.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 30;
    Eigen::VectorXd x(n + 1), y(n + 1);
    x[0] = 0;
    y[0] = 0;
    for (int i = 1; i <= n; ++i) {
      x[i] = x[i - 1] + gap(rng);
      y[i] = y[i - 1] + (i % 7 == 0 ? 0.0 : rise(rng) * rise(rng) * rise(rng));  // flat parts too
    }
    const Table t = pchip_table(x, y);
    double previous = t.evaluate(x[0]);
    for (double s = x[0]; s <= x[n]; s += (x[n] - x[0]) / 5000) {
      const double v = t.evaluate(s);
      ASSERT_GE(v, previous - 1e-12) << "trial " << trial << " at " << s;
      previous = v;
    }
    // Flat data segments stay exactly flat.
    for (int i = 0; i < n; ++i) {
      if (y[i + 1] == y[i]) {
        EXPECT_DOUBLE_EQ(t.evaluate((x[i] + x[i + 1]) / 2), y[i]);
      }
    }
  }
}

TEST(Pchip, IsC1) {
  const Table t = pchip_table(vec({0, 0.3, 1, 2.5, 2.6, 4}), vec({1, -1, 0.5, 0.7, 3, -2}));
  for (int i = 0; i + 1 < t.segments(); ++i) {
    const Ends e = right_end(t, i);
    EXPECT_NEAR(e.value, t.coefficients()(i + 1, 0), 1e-13);
    EXPECT_NEAR(e.slope, t.coefficients()(i + 1, 1), 1e-12);
  }
}

TEST(TableBuilders, RejectBadPoints) {
  for (Interpolation kind : {Interpolation::linear, Interpolation::natural_spline, Interpolation::pchip}) {
    EXPECT_THROW(make_table(kind, vec({1}), vec({1})), std::invalid_argument);
    EXPECT_THROW(make_table(kind, vec({1, 2}), vec({1})), std::invalid_argument);
    EXPECT_THROW(make_table(kind, vec({1, 1}), vec({1, 2})), std::invalid_argument);
    EXPECT_THROW(make_table(kind, vec({2, 1}), vec({1, 2})), std::invalid_argument);
    EXPECT_THROW(make_table(kind, vec({1, 2}), vec({1, NAN})), std::invalid_argument);
    EXPECT_THROW(make_table(kind, vec({1, INFINITY}), vec({1, 2})), std::invalid_argument);
  }
  try {
    natural_spline_table(vec({0, 1, 1}), vec({0, 1, 2}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "table points: x must increase strictly (x[2] <= x[1])");
  }
}

}  // namespace
}  // namespace taylorc::tables
