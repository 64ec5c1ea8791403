// math::pow takes the exponents +-1.5 from a square root (the
// order-0 value of Kepler's and N-body's (r^2)^-1.5 rows): against powq in
// __float128 (or pow in long double) it stays within 2 ulp, and it keeps
// pow's special values. Every backend's exact comparison with the
// interpreter carries it to the JIT (inline and the compact routine) and the
// generated C++.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "runtime/kernel/scalar_math.hpp"

namespace taylorc::testing {
namespace {

constexpr double kExponents[] = {1.5, -1.5};

// pow in the widest type there is, rounded to double.
double reference_pow(double x, double a) {
#ifdef TAYLORC_HAS_FLOAT128
  return static_cast<double>(powq(static_cast<__float128>(x), static_cast<__float128>(a)));
#else
  return static_cast<double>(std::pow(static_cast<long double>(x), static_cast<long double>(a)));
#endif
}

TEST(PowByRoot, WithinTwoUlpOfTheExactPower) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> log10x(-6.0, 6.0);
  for (double a : kExponents) {
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
      const double x = std::pow(10.0, log10x(rng));
      const double want = reference_pow(x, a), got = math::pow(x, a);
      const double ulp = std::nextafter(want, std::numeric_limits<double>::infinity()) - want;
      worst = std::max(worst, std::fabs(got - want) / ulp);
    }
    EXPECT_LE(worst, 2.0) << "exponent " << a;
    EXPECT_GT(worst, 0.0) << "exponent " << a << ": no rounding difference at all is implausible";
  }
}

TEST(PowByRoot, KeepsPowsSpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  for (double a : kExponents) {
    for (double x : {0.0, -0.0, inf}) {
      const double want = std::pow(x, a), got = math::pow(x, a);
      EXPECT_EQ(got, want) << x << "^" << a;
      EXPECT_EQ(std::signbit(got), std::signbit(want)) << x << "^" << a;
    }
    EXPECT_TRUE(std::isnan(math::pow(-2.0, a)));
    EXPECT_TRUE(std::isnan(math::pow(std::numeric_limits<double>::quiet_NaN(), a)));
    EXPECT_EQ(math::pow(1.0, a), 1.0);
    EXPECT_EQ(math::pow(4.0, a), std::pow(4.0, a));  // exact: 8, 1/8
  }
}

TEST(PowByRoot, OtherExponentsAreTheCLibrarysPow) {
  for (double a : {0.3, -0.7, 2.5, -2.5, 3.5, -0.5, 0.5, 2.0})
    for (double x : {0.37, 1.9, 123.4}) EXPECT_EQ(math::pow(x, a), std::pow(x, a)) << x << "^" << a;
}

TEST(PowByRoot, LongDoubleTakesTheSameOperations) {
  const long double x = 1.7L;
  EXPECT_EQ(math::pow(x, -1.5L), 1.0L / (x * std::sqrt(x)));
  EXPECT_EQ(math::pow(x, 1.5L), x * std::sqrt(x));
  EXPECT_NEAR(static_cast<double>(math::pow(x, -1.5L)), std::pow(1.7, -1.5), 1e-15);
}

}  // namespace
}  // namespace taylorc::testing
