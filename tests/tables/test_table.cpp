#include "runtime/tables/table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace taylorc::tables {
namespace {

// Knots 0, 1, 3; f = 1 + 2d on [0, 1), 3 - d + d^2 + 0.5 d^3 on [1, 3].
Table two_segments() {
  Eigen::VectorXd x(3);
  x << 0, 1, 3;
  SegmentCoefficients c(2, 4);
  c << 1, 2, 0, 0,  //
      3, -1, 1, 0.5;
  return Table(x, c);
}

TEST(Table, SegmentLookup) {
  const Table t = two_segments();
  EXPECT_EQ(t.segments(), 2);
  EXPECT_EQ(t.segment(-5.0), -1);
  EXPECT_EQ(t.segment(0.0), 0);
  EXPECT_EQ(t.segment(0.999), 0);
  EXPECT_EQ(t.segment(1.0), 1);
  EXPECT_EQ(t.segment(3.0), 1);  // x_n belongs to the last segment
  EXPECT_EQ(t.segment(3.0000001), 2);
  EXPECT_THROW(t.segment(NAN), std::invalid_argument);
}

TEST(Table, SegmentAheadBreaksTiesAtKnots) {
  const Table t = two_segments();
  EXPECT_EQ(t.segment_ahead(0.0, +1), 0);
  EXPECT_EQ(t.segment_ahead(0.0, -1), -1);
  EXPECT_EQ(t.segment_ahead(1.0, +1), 1);
  EXPECT_EQ(t.segment_ahead(1.0, -1), 0);
  EXPECT_EQ(t.segment_ahead(3.0, +1), 2);
  EXPECT_EQ(t.segment_ahead(3.0, -1), 1);
  EXPECT_EQ(t.segment_ahead(2.0, -1), 1);
  EXPECT_EQ(t.segment_ahead(7.0, -1), 2);
}

TEST(Table, EvaluateDerivativeAndHeldEnds) {
  const Table t = two_segments();
  EXPECT_DOUBLE_EQ(t.evaluate(0.5), 2.0);
  EXPECT_DOUBLE_EQ(t.evaluate(2.0), 3 - 1 + 1 + 0.5);
  EXPECT_DOUBLE_EQ(t.derivative(2.0), -1 + 2 + 1.5);
  const double end = 3 - 2 + 4 + 4;  // d = 2
  EXPECT_DOUBLE_EQ(t.evaluate(3.0), end);
  EXPECT_DOUBLE_EQ(t.evaluate(100.0), end);
  EXPECT_DOUBLE_EQ(t.evaluate(-100.0), 1.0);
  EXPECT_EQ(t.derivative(-1.0), 0.0);
  EXPECT_EQ(t.derivative(4.0), 0.0);
  EXPECT_TRUE(std::isnan(t.evaluate(NAN)));
}

TEST(Table, SegmentCoefficientsInKernelLayout) {
  const Table t = two_segments();
  EXPECT_EQ(t.segment_coefficients(1), (SegmentRecord{1, 3, -1, 1, 0.5}));
  EXPECT_EQ(t.segment_coefficients(-1), (SegmentRecord{0, 1, 0, 0, 0}));
  EXPECT_EQ(t.segment_coefficients(2), (SegmentRecord{3, 9, 0, 0, 0}));
  EXPECT_THROW(t.segment_coefficients(3), std::out_of_range);
  EXPECT_THROW(t.segment_coefficients(-2), std::out_of_range);
  long double out[kTableSegmentStride];
  t.write_segment(0, out);
  EXPECT_EQ(out[0], 0.0L);
  EXPECT_EQ(out[2], 2.0L);
  // The record evaluates like the table, wherever the segment applies.
  for (double x : {-3.0, 0.25, 1.5, 2.9, 5.0}) {
    const SegmentRecord r = t.segment_coefficients(t.segment(x));
    const double d = x - r[0];
    EXPECT_DOUBLE_EQ(r[1] + d * (r[2] + d * (r[3] + d * r[4])), t.evaluate(x)) << x;
  }
}

TEST(Table, IntegralIsExact) {
  const Table t = two_segments();
  // Segment 0: int_0^1 1 + 2d = 2. Segment 1: int_0^2 3 - d + d^2 + d^3/2
  // = 6 - 2 + 8/3 + 2.
  const double inside = 2.0 + (6.0 - 2.0 + 8.0 / 3.0 + 2.0);
  EXPECT_NEAR(t.integral(0, 3), inside, 1e-15);
  EXPECT_NEAR(t.integral(3, 0), -inside, 1e-15);
  EXPECT_NEAR(t.integral(0.25, 0.75), 0.5 + (0.75 * 0.75 - 0.25 * 0.25), 1e-15);
  // Across a knot: int_0.5^1 (1 + 2d) + int_1^2 (...).
  EXPECT_NEAR(t.integral(0.5, 2.0), (0.5 + 0.75) + (3 - 0.5 + 1.0 / 3 + 0.125), 1e-15);
  // Held ends: value 1 below, 9 above.
  EXPECT_NEAR(t.integral(-2, 5), 2.0 + inside + 18.0, 1e-14);
  EXPECT_NEAR(t.integral(4, 6), 18.0, 1e-15);
  EXPECT_NEAR(t.integral(-3, -1), 2.0, 1e-15);
  EXPECT_EQ(t.integral(1.5, 1.5), 0.0);
  // Additivity.
  EXPECT_NEAR(t.integral(-1, 0.3) + t.integral(0.3, 2.2) + t.integral(2.2, 4), t.integral(-1, 4), 1e-14);
}

TEST(Table, RejectsBadInput) {
  Eigen::VectorXd one(1);
  one << 0;
  EXPECT_THROW(Table(one, SegmentCoefficients(0, 4)), std::invalid_argument);
  Eigen::VectorXd x(3);
  x << 0, 1, 1;
  EXPECT_THROW(Table(x, SegmentCoefficients::Zero(2, 4)), std::invalid_argument);
  x << 0, 1, 2;
  EXPECT_THROW(Table(x, SegmentCoefficients::Zero(3, 4)), std::invalid_argument);
  SegmentCoefficients c = SegmentCoefficients::Zero(2, 4);
  c(1, 2) = NAN;
  EXPECT_THROW(Table(x, c), std::invalid_argument);
  x << 0, NAN, 2;
  EXPECT_THROW(Table(x, SegmentCoefficients::Zero(2, 4)), std::invalid_argument);
  try {
    Eigen::VectorXd y(3);
    y << 0, 2, 1;
    Table(y, SegmentCoefficients::Zero(2, 4));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "table: knots must increase strictly (x[2] <= x[1])");
  }
}

}  // namespace
}  // namespace taylorc::tables
