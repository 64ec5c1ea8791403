// A runtime table: a piecewise cubic in one variable.
//
// Knots x_0 < x_1 < ... < x_n; on segment i, [x_i, x_{i+1}],
//     f(x) = c0 + c1 d + c2 d^2 + c3 d^3,   d = x - x_i.
// Segment i covers [x_i, x_{i+1}); the last one also x_n. Outside the knots
// the end values are held constant: "segment" -1 below x_0 and n above x_n,
// each with c0 = the end value and c1 = c2 = c3 = 0. A table need not be
// continuous (coefficients read from a file are taken as they are).
//
// Kernels receive the active segment as {x_i, c0, c1, c2, c3}
// (kTableSegmentStride, runtime/kernel/kernel.hpp); the integrator switches
// segments at knot crossings, which are G-stop events.
#pragma once

#include <Eigen/Core>
#include <array>

#include "runtime/kernel/kernel.hpp"

namespace taylorc::tables {

// Row i: c0, c1, c2, c3 of segment i.
using SegmentCoefficients = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

using SegmentRecord = std::array<double, kTableSegmentStride>;  // x_i, c0, c1, c2, c3

class Table {
 public:
  // Throws std::invalid_argument unless there are >= 2 finite, strictly
  // increasing knots and one row of finite coefficients per segment.
  Table(Eigen::VectorXd knots, SegmentCoefficients coefficients);

  int segments() const { return static_cast<int>(coefficients_.rows()); }
  const Eigen::VectorXd& knots() const { return knots_; }
  const SegmentCoefficients& coefficients() const { return coefficients_; }
  double front() const { return knots_[0]; }
  double back() const { return knots_[knots_.size() - 1]; }

  // -1 below x_0, 0 .. n-1 inside, n above x_n. Throws for NaN.
  int segment(double x) const;
  // The segment that x enters when it moves in `direction` (> 0: up,
  // otherwise down): as segment(x), except that at a knot the tie goes that
  // way (up from x_n is n, down from x_i is i - 1, down from x_0 is -1).
  int segment_ahead(double x, int direction) const;

  double evaluate(double x) const;    // NaN for NaN
  double derivative(double x) const;  // 0 outside the knots, NaN for NaN
  // Exact integral over [a, b] (its negative if b < a), ends held constant.
  double integral(double a, double b) const;

  // {x_i, c0, c1, c2, c3} for i in [-1, n]; for -1 and n: the end knot, the
  // end value, zeros. Throws std::out_of_range otherwise.
  SegmentRecord segment_coefficients(int i) const;
  template <class T>
  void write_segment(int i, T* out) const {
    const SegmentRecord r = segment_coefficients(i);
    for (int k = 0; k < kTableSegmentStride; ++k) out[k] = static_cast<T>(r[k]);
  }

 private:
  double value_in(int i, double x) const;

  Eigen::VectorXd knots_;
  SegmentCoefficients coefficients_;
  double back_value_;  // the last segment's value at x_n
};

}  // namespace taylorc::tables
