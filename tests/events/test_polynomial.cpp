#include "runtime/events/polynomial.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "polynomial_builders.hpp"

namespace taylorc::events {
namespace {

using testing::from_roots;

TEST(Polynomial, EvalAndDerivative) {
  const std::vector<double> c{1, -3, 0, 2};  // 1 - 3s + 2s^3
  const std::span<const double> cs(c);
  EXPECT_DOUBLE_EQ(poly_eval(cs, 2.0), 1 - 6 + 16);
  double v, d;
  poly_eval_with_derivative(cs, 2.0, v, d);
  EXPECT_DOUBLE_EQ(v, 11);
  EXPECT_DOUBLE_EQ(d, -3 + 6 * 4);
  EXPECT_DOUBLE_EQ(poly_eval_abs(cs, -2.0), 1 + 6 + 16);
  EXPECT_EQ(poly_eval(std::span<const double>(), 1.0), 0.0);
}

TEST(Polynomial, TaylorShiftRecentres) {
  std::vector<double> c{1, -3, 0, 2};
  const std::vector<double> original = c;
  taylor_shift(std::span<double>(c), 0.5);
  for (double y : {-1.0, 0.0, 0.25, 2.0})
    EXPECT_NEAR(poly_eval(std::span<const double>(c), y), poly_eval(std::span<const double>(original), y + 0.5), 1e-14);
  std::vector<double> d = original;
  taylor_shift_by_one(std::span<double>(d));
  EXPECT_DOUBLE_EQ(poly_eval(std::span<const double>(d), 0.0), 0.0);  // c(1) = 0
}

TEST(Polynomial, ReflectNegatesOddPowers) {
  std::vector<double> c{1, 2, 3, 4};
  reflect(std::span<double>(c));
  EXPECT_EQ(c, (std::vector<double>{1, -2, 3, -4}));
}

TEST(Polynomial, ReciprocalSeriesOfGeometric) {
  // 1 / (1 - s) = 1 + s + s^2 + ...
  const std::vector<double> c{1, -1, 0, 0, 0};
  std::vector<double> w(5);
  reciprocal_series(std::span<const double>(c), std::span<double>(w));
  for (double v : w) EXPECT_DOUBLE_EQ(v, 1.0);
}

TEST(Polynomial, SignChangesSkipZerosAndStopAtCap) {
  const std::vector<double> c{1, 0, -1, 0, 0, 2, -3};
  EXPECT_EQ(sign_changes(std::span<const double>(c), 10), 3);
  EXPECT_EQ(sign_changes(std::span<const double>(c), 2), 2);
}

TEST(Polynomial, ZeroSidesGiveMultiplicityParity) {
  std::vector<double> work(4);
  const auto simple = from_roots({0.5, 2.0});  // crosses down at 0.5
  const ZeroSides a = zero_sides(std::span<const double>(simple), 0.5, std::span<double>(work));
  EXPECT_EQ(a.before, 1);
  EXPECT_EQ(a.after, -1);
  const auto touch = from_roots({0.5, 0.5});  // touches at 0.5
  const ZeroSides b = zero_sides(std::span<const double>(touch), 0.5, std::span<double>(work));
  EXPECT_EQ(b.before, 1);
  EXPECT_EQ(b.after, 1);
  const auto triple = from_roots({0.0, 0.0, 0.0});  // s^3 at 0
  const ZeroSides c = zero_sides(std::span<const double>(triple), 0.0, std::span<double>(work));
  EXPECT_EQ(c.before, -1);
  EXPECT_EQ(c.after, 1);
}

TEST(Polynomial, RescaleToUnitKeepsRatiosForExtremeSteps) {
  // g_3 h^3 = 2e300 * g_0 here, while h^3 = 1e600 alone would overflow.
  const std::vector<double> g{1.0, -3e-200, 0.0, 2e-300};
  std::vector<double> q(4);
  ASSERT_TRUE(rescale_to_unit(std::span<const double>(g), 1e200, std::span<double>(q)));
  EXPECT_GE(q[3], 0.5);
  EXPECT_LT(q[3], 1.0);
  EXPECT_NEAR(q[1] / q[0], -3.0, 1e-14);
  EXPECT_EQ(q[2], 0.0);
  EXPECT_NEAR(q[3] / q[0] / 2e300, 1.0, 1e-14);
  const std::vector<double> bad{1.0, NAN};
  EXPECT_FALSE(rescale_to_unit(std::span<const double>(bad), 1.0, std::span<double>(q)));
  EXPECT_FALSE(rescale_to_unit(std::span<const double>(g), double(INFINITY), std::span<double>(q)));
}

}  // namespace
}  // namespace taylorc::events
