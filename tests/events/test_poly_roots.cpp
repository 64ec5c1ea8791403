#include "runtime/events/poly_roots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "polynomial_builders.hpp"

namespace taylorc::events {
namespace {

using testing::exp_series;
using testing::from_roots;
using testing::sin_series;

PolyRoots<double> roots_of(const std::vector<double>& g, double h, Direction d = Direction::any) {
  return poly_roots(std::span<const double>(g), h, d);
}

std::vector<double> times(const PolyRoots<double>& r) {
  std::vector<double> s;
  for (const auto& root : r.roots) s.push_back(root.s);
  return s;
}

TEST(PolyRoots, SingleRootUpAndDown) {
  const auto up = roots_of(from_roots({0.3}), 1.0);
  ASSERT_EQ(up.roots.size(), 1u);
  EXPECT_NEAR(up.roots[0].s, 0.3, 1e-16);
  EXPECT_EQ(up.roots[0].crossing, Direction::up);
  const auto down = roots_of(from_roots({0.3}, -2.0), 1.0);
  ASSERT_EQ(down.roots.size(), 1u);
  EXPECT_EQ(down.roots[0].crossing, Direction::down);
  EXPECT_EQ(down.status, RootStatus::ok);
}

TEST(PolyRoots, ThreeRootsSortedWithAlternatingDirections) {
  const auto g = from_roots({0.9, 0.2, 0.5});
  const auto all = roots_of(g, 1.0);
  ASSERT_EQ(all.roots.size(), 3u);
  const double expected[] = {0.2, 0.5, 0.9};
  const Direction dirs[] = {Direction::up, Direction::down, Direction::up};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(all.roots[i].s, expected[i], 1e-15);
    EXPECT_EQ(all.roots[i].crossing, dirs[i]);
  }
  EXPECT_EQ(times(roots_of(g, 1.0, Direction::up)).size(), 2u);
  const auto down = roots_of(g, 1.0, Direction::down);
  ASSERT_EQ(down.roots.size(), 1u);
  EXPECT_NEAR(down.roots[0].s, 0.5, 1e-15);
}

TEST(PolyRoots, RootsOutsideTheStepAreIgnored) {
  EXPECT_TRUE(roots_of(from_roots({1.5, -0.5}), 1.0).roots.empty());
  EXPECT_TRUE(roots_of(from_roots({1.0 + 1e-12}), 1.0).roots.empty());
}

TEST(PolyRoots, FastExclusionCostsNoIsolation) {
  const std::vector<double> g{2.0, 0.5, 0.25, -0.125};
  EXPECT_TRUE(excludes_roots(std::span<const double>(g), 1.0));
  const auto r = roots_of(g, 1.0);
  EXPECT_TRUE(r.roots.empty());
  EXPECT_EQ(r.nodes, 0);
  // Not excluded, but no root: one Descartes test settles it.
  const std::vector<double> near{1.0, -1.5, 0.6};  // min 0.0625 at s = 1.25
  EXPECT_FALSE(excludes_roots(std::span<const double>(near), 1.0));
  const auto n = roots_of(near, 1.0);
  EXPECT_TRUE(n.roots.empty());
  EXPECT_GE(n.nodes, 1);
}

TEST(PolyRoots, RootExactlyAtStart) {
  // s (s - 2): crosses down at 0.
  const auto r = roots_of(from_roots({0.0, 2.0}), 1.0);
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_EQ(r.roots[0].s, 0.0);
  EXPECT_EQ(r.roots[0].crossing, Direction::down);
  EXPECT_TRUE(roots_of(from_roots({0.0, 2.0}), 1.0, Direction::up).roots.empty());
}

TEST(PolyRoots, RootExactlyAtEnd) {
  // (s - 1)(s + 2) = s^2 + s - 2: g(1) == 0 in floating point too.
  const auto g = from_roots({1.0, -2.0});
  const auto r = roots_of(g, 1.0);
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_EQ(r.roots[0].s, 1.0);
  EXPECT_EQ(r.roots[0].crossing, Direction::up);
  // The same root as the end of a backward step: s = -2.
  const auto back = roots_of(g, -2.0);
  ASSERT_EQ(back.roots.size(), 1u);
  EXPECT_EQ(back.roots[0].s, -2.0);
  EXPECT_EQ(back.roots[0].crossing, Direction::down);
}

TEST(PolyRoots, TwoRootsInsideOneStep) {
  // A brief dip below zero and back: g(0), g(h) > 0.
  const auto g = from_roots({0.4, 0.6});
  const auto r = roots_of(g, 1.0);
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_NEAR(r.roots[0].s, 0.4, 1e-15);
  EXPECT_EQ(r.roots[0].crossing, Direction::down);
  EXPECT_NEAR(r.roots[1].s, 0.6, 1e-15);
  EXPECT_EQ(r.roots[1].crossing, Direction::up);
  // A much narrower one: the coefficients' rounding (1e-16) moves roots
  // 1e-6 apart by up to 1e-16 / |g'| = 1e-10.
  const auto narrow = roots_of(from_roots({0.5, 0.5 + 1e-6}), 1.0);
  ASSERT_EQ(narrow.roots.size(), 2u);
  EXPECT_NEAR(narrow.roots[0].s, 0.5, 5e-10);
  EXPECT_NEAR(narrow.roots[1].s, 0.5 + 1e-6, 5e-10);
}

TEST(PolyRoots, DoubleRootIsATouchNotACrossing) {
  EXPECT_TRUE(roots_of(from_roots({0.5, 0.5}), 1.0).roots.empty());
  EXPECT_TRUE(roots_of(from_roots({0.5, 0.5}, -1.0), 1.0).roots.empty());
  // Non-dyadic double roots, split into close pairs or complex ones by
  // rounding, next to a simple root: only the simple root is reported.
  for (double r2 : {0.1, 0.3, 1.0 / 3.0, 0.7, 0.9}) {
    const double r1 = r2 < 0.5 ? 0.8 : 0.2;
    const auto r = roots_of(from_roots({r2, r2, r1}), 1.0, Direction::up);
    ASSERT_EQ(r.roots.size(), 1u) << "double root at " << r2;
    EXPECT_NEAR(r.roots[0].s, r1, 1e-14);
    EXPECT_EQ(r.status, RootStatus::ok);
  }
  // A triple root is a crossing.
  const auto t = roots_of(from_roots({0.5, 0.5, 0.5}), 1.0);
  ASSERT_EQ(t.roots.size(), 1u);
  EXPECT_EQ(t.roots[0].crossing, Direction::up);
}

TEST(PolyRoots, ZeroPolynomialReportsNoCrossing) {
  const auto r = roots_of({0.0, 0.0, 0.0}, 1.0);
  EXPECT_TRUE(r.roots.empty());
  EXPECT_EQ(r.status, RootStatus::zero_polynomial);
  EXPECT_EQ(roots_of({}, 1.0).status, RootStatus::zero_polynomial);
}

TEST(PolyRoots, NonFiniteInputIsAnErrorNotAHang) {
  for (double bad : {NAN, INFINITY, -INFINITY}) {
    EXPECT_EQ(roots_of({1.0, bad, 2.0}, 1.0).status, RootStatus::non_finite_input);
    EXPECT_EQ(roots_of({bad, 1.0}, 1.0).status, RootStatus::non_finite_input);
    EXPECT_EQ(roots_of({1.0, -2.0}, bad).status, RootStatus::non_finite_input);
  }
  EXPECT_TRUE(roots_of({1.0, NAN}, 1.0).roots.empty());
}

TEST(PolyRoots, EmptyStepAndConstants) {
  EXPECT_TRUE(roots_of(from_roots({0.0}), 0.0).roots.empty());
  EXPECT_TRUE(roots_of({-3.0}, 1.0).roots.empty());
}

TEST(PolyRoots, BackwardStep) {
  // g = s + 0.3 increases with time: an up crossing at s = -0.3.
  const auto up = roots_of(from_roots({-0.3}), -1.0);
  ASSERT_EQ(up.roots.size(), 1u);
  EXPECT_NEAR(up.roots[0].s, -0.3, 1e-16);
  EXPECT_EQ(up.roots[0].crossing, Direction::up);
  EXPECT_TRUE(roots_of(from_roots({-0.3}), -1.0, Direction::down).roots.empty());
  // Sorted by |s|: the root nearest the start first.
  const auto two = roots_of(from_roots({-0.7, -0.2}), -1.0);
  ASSERT_EQ(two.roots.size(), 2u);
  EXPECT_NEAR(two.roots[0].s, -0.2, 1e-15);
  EXPECT_NEAR(two.roots[1].s, -0.7, 1e-15);
}

TEST(PolyRoots, TinyAndHugeSteps) {
  for (double h : {1e-12, 1e-100, 1e30, 1e100}) {
    // roots at 0.25 h and 0.6 h, with coefficients in the step's own scale
    std::vector<double> g = from_roots({0.25, 0.6});
    for (std::size_t k = 0; k < g.size(); ++k) g[k] /= std::pow(h, double(k));
    const auto r = roots_of(g, h);
    ASSERT_EQ(r.roots.size(), 2u) << h;
    EXPECT_NEAR(r.roots[0].s / h, 0.25, 1e-15) << h;
    EXPECT_NEAR(r.roots[1].s / h, 0.6, 1e-15) << h;
    const auto back = roots_of(g, -h);
    EXPECT_TRUE(back.roots.empty()) << h;
  }
}

TEST(PolyRoots, ManyRoots) {
  std::vector<double> g{1.0};
  for (int i = 0; i < 12; ++i) {
    const auto factor = from_roots({(i + 0.5) / 12.0});
    std::vector<double> next(g.size() + 1, 0.0);
    for (std::size_t k = 0; k < g.size(); ++k)
      for (std::size_t j = 0; j < 2; ++j) next[k + j] += g[k] * factor[j];
    g = next;
  }
  // Wilkinson-like: evaluating g in double is accurate only to
  // eps sum |g_k| s^k >> |g'| 1e-12, so the roots are good to ~1e-9.
  const auto r = roots_of(g, 1.0);
  ASSERT_EQ(r.roots.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(r.roots[i].s, (i + 0.5) / 12.0, 1e-9);
    EXPECT_EQ(r.roots[i].crossing, i % 2 == 0 ? Direction::down : Direction::up);
  }
}

TEST(PolyRoots, TruncatedSineSeries) {
  // sin(3 s - 0.5), order 40: roots (k pi + 0.5)/3 for k = 0, 1 in [0, 2].
  const auto g = sin_series(3.0, -0.5, 40);
  const auto r = roots_of(g, 2.0);
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_NEAR(r.roots[0].s, 0.5 / 3.0, 1e-14);
  EXPECT_EQ(r.roots[0].crossing, Direction::up);
  EXPECT_NEAR(r.roots[1].s, (M_PI + 0.5) / 3.0, 1e-14);
  EXPECT_EQ(r.roots[1].crossing, Direction::down);
}

TEST(PolyRoots, TruncatedExponentialSeries) {
  const auto g = exp_series(1.0, 1.0, -2.0, 30);  // e^s - 2
  const auto r = roots_of(g, 1.0);
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_NEAR(r.roots[0].s, std::log(2.0), 1e-15);
}

TEST(PolyRoots, LongDouble) {
  const auto g = from_roots<long double>({0.1L, 0.7L});
  const auto r = poly_roots(std::span<const long double>(g), 1.0L, Direction::any);
  ASSERT_EQ(r.roots.size(), 2u);
  EXPECT_NEAR(static_cast<double>(r.roots[0].s - 0.1L), 0.0, 1e-18);
  EXPECT_NEAR(static_cast<double>(r.roots[1].s - 0.7L), 0.0, 1e-18);
}

#ifdef TAYLORC_HAS_FLOAT128
TEST(PolyRoots, Float128Instantiates) {
  const std::vector<__float128> g{-0.25Q, 1.0Q};  // root 0.25
  const auto r = poly_roots(std::span<const __float128>(g), __float128(1), Direction::up);
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_EQ(static_cast<double>(r.roots[0].s), 0.25);
}
#endif

}  // namespace
}  // namespace taylorc::events
