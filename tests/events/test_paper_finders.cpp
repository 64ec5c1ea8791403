// The paper's finders (ratio, Muller, Newton) and the common find_root.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "polynomial_builders.hpp"
#include "runtime/events/find_root.hpp"

namespace taylorc::events {
namespace {

using testing::exp_series;
using testing::from_roots;
using testing::sin_series;

constexpr FinderKind kAll[] = {FinderKind::polynomial, FinderKind::ratio, FinderKind::muller, FinderKind::newton};
constexpr FinderKind kPaper[] = {FinderKind::ratio, FinderKind::muller, FinderKind::newton};

RootResult<double> find(FinderKind kind, const std::vector<double>& g, double h, Direction d = Direction::any,
                        const RootOptions<double>& o = {}) {
  return find_root(kind, std::span<const double>(g), h, d, o);
}

struct SingleCrossing {
  std::string name;
  std::vector<double> g;
  double h;
  double root;
  Direction crossing;
};

std::vector<SingleCrossing> single_crossings() {
  std::vector<double> scaled = from_roots({0.37, 1.9, -0.8});
  for (std::size_t k = 0; k < scaled.size(); ++k) scaled[k] /= std::pow(1e-9, double(k));
  std::vector<double> huge = from_roots({0.37, 1.9});
  for (std::size_t k = 0; k < huge.size(); ++k) huge[k] /= std::pow(1e9, double(k));
  return {
      {"linear", from_roots({0.3}), 1.0, 0.3, Direction::up},
      {"cubic", from_roots({0.61, 1.4, -0.3}, -2.0), 1.0, 0.61, Direction::up},
      {"sine", sin_series(3.0, -0.5, 40), 1.0, 0.5 / 3.0, Direction::up},
      {"sine down", sin_series(3.0, 1.0, 40), 1.5, (M_PI - 1.0) / 3.0, Direction::down},
      {"exp", exp_series(1.0, 1.0, -2.0, 30), 1.0, std::log(2.0), Direction::up},
      {"backward", from_roots({-0.45, 0.8}), -1.0, -0.45, Direction::down},
      {"backward sine", sin_series(2.0, 0.3, 40), -1.0, -0.15, Direction::up},
      {"tiny step", scaled, 1e-9, 0.37e-9, Direction::down},
      {"huge step", huge, 1e9, 0.37e9, Direction::down},
      {"near start", from_roots({1e-7, 3.0}), 1.0, 1e-7, Direction::down},
      {"near end", from_roots({1.0 - 1e-9, -2.0}), 1.0, 1.0 - 1e-9, Direction::up},
  };
}

TEST(FindRoot, AllFindersAgreeOnASingleCrossing) {
  for (const auto& c : single_crossings()) {
    for (FinderKind kind : kAll) {
      const auto r = find(kind, c.g, c.h);
      ASSERT_TRUE(r.found) << c.name << " / " << to_string(kind);
      EXPECT_EQ(r.status, RootStatus::ok) << c.name << " / " << to_string(kind);
      EXPECT_NEAR(r.s, c.root, 1e-12 * std::fabs(c.root)) << c.name << " / " << to_string(kind);
      EXPECT_EQ(r.crossing, c.crossing) << c.name << " / " << to_string(kind);
      // Few iterations: guards against creeping or bisecting near the root
      // when rounding puts an iterate on the wrong side (as with FMA).
      EXPECT_GT(r.iterations, 0) << c.name << " / " << to_string(kind);
      EXPECT_LE(r.iterations, kind == FinderKind::ratio ? 14 : 8) << c.name << " / " << to_string(kind);
    }
  }
}

TEST(FindRoot, DirectionFilter) {
  const auto g = from_roots({0.3});  // up
  for (FinderKind kind : kAll) {
    EXPECT_TRUE(find(kind, g, 1.0, Direction::up).found) << to_string(kind);
    EXPECT_FALSE(find(kind, g, 1.0, Direction::down).found) << to_string(kind);
  }
}

TEST(FindRoot, EndPointFindersMissADipInsideOneStep) {
  // g(0) > 0 and g(h) > 0, negative on (0.4, 0.6).
  const auto g = from_roots({0.4, 0.6});
  const auto poly = find(FinderKind::polynomial, g, 1.0);
  ASSERT_TRUE(poly.found);
  EXPECT_NEAR(poly.s, 0.4, 1e-15);
  EXPECT_EQ(poly.crossing, Direction::down);
  EXPECT_NEAR(find(FinderKind::polynomial, g, 1.0, Direction::up).s, 0.6, 1e-15);
  for (FinderKind kind : kPaper) EXPECT_FALSE(find(kind, g, 1.0).found) << to_string(kind);
}

TEST(FindRoot, ExactEndPointRoots) {
  const auto at_start = from_roots({0.0, 2.0});   // crosses down at 0
  const auto at_end = from_roots({1.0, -2.0});    // crosses up at 1
  const auto touch_end = from_roots({1.0, 1.0});  // touches at 1
  for (FinderKind kind : kAll) {
    const auto a = find(kind, at_start, 1.0);
    ASSERT_TRUE(a.found) << to_string(kind);
    EXPECT_EQ(a.s, 0.0) << to_string(kind);
    EXPECT_EQ(a.crossing, Direction::down) << to_string(kind);
    const auto b = find(kind, at_end, 1.0);
    ASSERT_TRUE(b.found) << to_string(kind);
    EXPECT_EQ(b.s, 1.0) << to_string(kind);
    EXPECT_EQ(b.crossing, Direction::up) << to_string(kind);
    EXPECT_FALSE(find(kind, touch_end, 1.0).found) << to_string(kind);
  }
}

TEST(FindRoot, ZeroAndNonFiniteInput) {
  for (FinderKind kind : kAll) {
    const auto z = find(kind, {0.0, 0.0, 0.0}, 1.0);
    EXPECT_FALSE(z.found);
    EXPECT_EQ(z.status, RootStatus::zero_polynomial) << to_string(kind);
    for (double bad : {NAN, INFINITY}) {
      const auto n = find(kind, {-1.0, bad, 1.0}, 1.0);
      EXPECT_FALSE(n.found) << to_string(kind);
      EXPECT_EQ(n.status, RootStatus::non_finite_input) << to_string(kind);
      EXPECT_EQ(find(kind, {-1.0, 1.0}, bad).status, RootStatus::non_finite_input);
      EXPECT_EQ(find(kind, {bad, 1.0}, 1.0).status, RootStatus::non_finite_input);
    }
  }
}

TEST(FindRoot, IterationsAreBounded) {
  const auto g = sin_series(3.0, -0.5, 40);
  RootOptions<double> o;
  o.max_iterations = 2;
  for (FinderKind kind : kPaper) {
    const auto r = find(kind, g, 1.0, Direction::any, o);
    EXPECT_TRUE(r.found) << to_string(kind);
    EXPECT_EQ(r.status, RootStatus::iteration_limit) << to_string(kind);
    EXPECT_LE(r.iterations, 2) << to_string(kind);
    EXPECT_GE(r.s, 0.0);
    EXPECT_LE(r.s, 1.0);
  }
}

TEST(FindRoot, EpsAbsStopsEarly) {
  const auto g = from_roots({0.61, 1.4, -0.3}, -2.0);
  RootOptions<double> o;
  o.eps_abs = 1e-6;
  for (FinderKind kind : kPaper) {
    const auto r = find(kind, g, 1.0, Direction::any, o);
    ASSERT_TRUE(r.found);
    EXPECT_LE(std::fabs(poly_eval(std::span<const double>(g), r.s)), 1e-6) << to_string(kind);
  }
}

TEST(RatioFinder, SafetyDistanceEndsJustPastTheRoot) {
  const auto g = from_roots({0.61, 1.4, -0.3}, -2.0);  // up at 0.61
  RootOptions<double> o;
  o.safety_distance = 1e-9;
  const auto r = ratio_root(std::span<const double>(g), 1.0, Direction::up, o);
  ASSERT_TRUE(r.found);
  const double value = poly_eval(std::span<const double>(g), r.s);
  EXPECT_GT(value, 0.0);  // the switch has happened
  EXPECT_NEAR(value, 1e-9, 1e-15);
  // If the target lies beyond the step, the step end is the answer.
  const auto late = from_roots({1.0 - 1e-12, -2.0});
  const auto e = ratio_root(std::span<const double>(late), 1.0, Direction::up, o);
  ASSERT_TRUE(e.found);
  EXPECT_EQ(e.s, 1.0);
}

TEST(RatioFinder, BackwardSafetyDistance) {
  const auto g = from_roots({-0.45, 0.8});  // down in time at -0.45
  RootOptions<double> o;
  o.safety_distance = 1e-9;
  const auto r = ratio_root(std::span<const double>(g), -1.0, Direction::any, o);
  ASSERT_TRUE(r.found);
  // Integrating backward, "past the root" is earlier in time: g > 0 there.
  EXPECT_LT(r.s, -0.45);
  EXPECT_NEAR(poly_eval(std::span<const double>(g), r.s), 1e-9, 1e-15);
}

TEST(RatioFinder, UsesTheReexpansionCallback) {
  const auto g = sin_series(3.0, -0.5, 40);
  int calls = 0;
  const TaylorShiftExpansion<double> shift{std::span<const double>(g)};
  auto counting = [&](double s, std::span<double> out) {
    ++calls;
    shift(s, out);
  };
  const auto r = ratio_root(std::span<const double>(g), 1.0, Direction::any, {}, counting);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.s, 0.5 / 3.0, 1e-14);
  EXPECT_GE(calls, r.iterations - 1);
  // An expansion of the exact function (not the truncated polynomial) too.
  auto exact = [](double s, std::span<double> out) {
    const auto c = sin_series(3.0, 3.0 * s - 0.5, static_cast<int>(out.size()) - 1);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = c[k];
  };
  const auto e = ratio_root(std::span<const double>(g), 1.0, Direction::any, {}, exact);
  ASSERT_TRUE(e.found);
  EXPECT_NEAR(e.s, 0.5 / 3.0, 1e-14);
}

TEST(FindRoot, LongDoubleAgreement) {
  const auto g = from_roots<long double>({0.61L, 1.4L, -0.3L}, -2.0L);
  for (FinderKind kind : kAll) {
    const auto r = find_root(kind, std::span<const long double>(g), 1.0L, Direction::any, RootOptions<long double>{});
    ASSERT_TRUE(r.found) << to_string(kind);
    EXPECT_LT(std::fabs(static_cast<double>(r.s - 0.61L)), 1e-17) << to_string(kind);
  }
}

#ifdef TAYLORC_HAS_FLOAT128
TEST(FindRoot, Float128Instantiates) {
  const std::vector<__float128> g{-0.3Q, 1.0Q, 0.5Q};  // one up-crossing in [0, 1]
  for (FinderKind kind : kAll) {
    const auto r =
        find_root(kind, std::span<const __float128>(g), __float128(1), Direction::up, RootOptions<__float128>{});
    ASSERT_TRUE(r.found) << to_string(kind);
    const __float128 residual = poly_eval(std::span<const __float128>(g), r.s);
    EXPECT_LT(std::fabs(static_cast<double>(residual)), 1e-30) << to_string(kind);
  }
}
#endif

}  // namespace
}  // namespace taylorc::events
