// The recurrences' sums of products are fused multiply-adds for double (one
// rounding per term, recurrences.hpp), multiply-then-add for long double.
// The operands are chosen so that the two differ: (1 + 2^-27)(1 - 2^-27) - 1
// is -2^-54 exactly, which a rounded product (1.0) loses. Every backend's
// exact comparison with the interpreter then carries this to the JIT and the
// generated C++.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/kernel/recurrences.hpp"

namespace taylorc::testing {
namespace {

const double kUp = 1.0 + std::ldexp(1.0, -27);
const double kDown = 1.0 - std::ldexp(1.0, -27);
const double kFused = -std::ldexp(1.0, -54);  // kUp * kDown - 1, exactly

TEST(FusedSums, MulAddRoundsOnce) {
  EXPECT_EQ(math::mul_add(kUp, kDown, -1.0), kFused);
  // long double: multiply, then add (its 64-bit product of these is exact).
  EXPECT_EQ(math::mul_add(static_cast<long double>(kUp), static_cast<long double>(kDown), -1.0L),
            static_cast<long double>(kFused));
}

TEST(FusedSums, ConvolutionAccumulatesFused) {
  // (a b)_1 = a_0 b_1 + a_1 b_0 = -1 + kUp kDown.
  const double a[] = {1.0, kUp};
  const double b[] = {kDown, -1.0};
  EXPECT_EQ(rec::mul(a, b, 1), kFused);
  EXPECT_EQ(rec::convolution(a, b, 1, 0, 1), kFused);
}

TEST(FusedSums, WeightedTermIsScaledFactorTimesOperand) {
  // exp: w_1 = (1 a_1 w_0) / 1 with one term; two terms at k = 2:
  // (1 a_1 w_1 + 2 a_2 w_0) / 2 with a_1 w_1 = -1 and 2 a_2 w_0 = kUp kDown.
  const double a[] = {0.0, 1.0, kUp / 2.0};
  const double w[] = {kDown, -1.0, 0.0};
  EXPECT_EQ(rec::weighted_convolution(a, w, 2, 2), kFused);
}

TEST(FusedSums, SquareMiddleTermFused) {
  // (a^2)_2 = 2 a_0 a_2 + a_1^2 with 2 a_0 a_2 = -1 and a_1^2 = 1 + 2^-26 + 2^-54.
  const double a[] = {1.0, kUp, -0.5};
  EXPECT_EQ(rec::square(a, 2), std::ldexp(1.0, -26) + std::ldexp(1.0, -54));
}

}  // namespace
}  // namespace taylorc::testing
