#include "runtime/tables/table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace taylorc::tables {

Table::Table(Eigen::VectorXd knots, SegmentCoefficients coefficients)
    : knots_(std::move(knots)), coefficients_(std::move(coefficients)) {
  const Eigen::Index n_knots = knots_.size();
  if (n_knots < 2) throw std::invalid_argument("table: needs at least 2 knots, got " + std::to_string(n_knots));
  if (coefficients_.rows() != n_knots - 1)
    throw std::invalid_argument("table: " + std::to_string(n_knots) + " knots need " + std::to_string(n_knots - 1) +
                                " coefficient rows, got " + std::to_string(coefficients_.rows()));
  for (Eigen::Index i = 0; i < n_knots; ++i) {
    if (!std::isfinite(knots_[i])) throw std::invalid_argument("table: knot " + std::to_string(i) + " is not finite");
    if (i > 0 && !(knots_[i] > knots_[i - 1]))
      throw std::invalid_argument("table: knots must increase strictly (x[" + std::to_string(i) + "] <= x[" +
                                  std::to_string(i - 1) + "])");
  }
  if (!coefficients_.allFinite()) throw std::invalid_argument("table: coefficients must be finite");
  back_value_ = value_in(segments() - 1, back());
}

int Table::segment(double x) const {
  if (std::isnan(x)) throw std::invalid_argument("table: lookup of NaN");
  const int n = segments();
  if (x < front()) return -1;
  if (x > back()) return n;
  // First knot > x, minus one; x_n itself belongs to the last segment.
  const double* begin = knots_.data();
  const int i = static_cast<int>(std::upper_bound(begin, begin + n + 1, x) - begin) - 1;
  return std::min(i, n - 1);
}

int Table::segment_ahead(double x, int direction) const {
  const int i = segment(x);
  if (direction > 0) return x == back() ? segments() : i;
  // Moving down from knot x_i (x_n aside, which segment() already gives to
  // the segment below it) enters segment i - 1.
  return i >= 0 && i < segments() && x == knots_[i] ? i - 1 : i;
}

double Table::value_in(int i, double x) const {
  const double d = x - knots_[i];
  const auto c = coefficients_.row(i);
  return c[0] + d * (c[1] + d * (c[2] + d * c[3]));
}

double Table::evaluate(double x) const {
  if (std::isnan(x)) return x;
  const int i = segment(x);
  if (i < 0) return coefficients_(0, 0);
  if (i >= segments()) return back_value_;
  return value_in(i, x);
}

double Table::derivative(double x) const {
  if (std::isnan(x)) return x;
  const int i = segment(x);
  if (i < 0 || i >= segments()) return 0.0;
  const double d = x - knots_[i];
  const auto c = coefficients_.row(i);
  return c[1] + d * (2.0 * c[2] + d * 3.0 * c[3]);
}

double Table::integral(double a, double b) const {
  if (std::isnan(a) || std::isnan(b)) return std::nan("");
  if (b < a) return -integral(b, a);
  double sum = 0.0;
  if (a < front()) sum += coefficients_(0, 0) * (std::min(b, front()) - a);
  if (b > back()) sum += back_value_ * (b - std::max(a, back()));
  const double lo = std::max(a, front()), hi = std::min(b, back());
  if (lo < hi) {
    // Antiderivative of segment i from x_i to x_i + d.
    auto primitive = [&](int i, double d) {
      const auto c = coefficients_.row(i);
      return d * (c[0] + d * (c[1] / 2.0 + d * (c[2] / 3.0 + d * c[3] / 4.0)));
    };
    const int first = segment(lo), last = segment(hi);
    for (int i = first; i <= last; ++i) {
      const double x0 = knots_[i];
      const double from = std::max(lo, x0) - x0;
      const double to = std::min(hi, knots_[i + 1]) - x0;
      sum += primitive(i, to) - (from > 0.0 ? primitive(i, from) : 0.0);
    }
  }
  return sum;
}

SegmentRecord Table::segment_coefficients(int i) const {
  const int n = segments();
  if (i < -1 || i > n)
    throw std::out_of_range("table: segment " + std::to_string(i) + " is not in [-1, " + std::to_string(n) + "]");
  if (i == -1) return {front(), coefficients_(0, 0), 0.0, 0.0, 0.0};
  if (i == n) return {back(), back_value_, 0.0, 0.0, 0.0};
  const auto c = coefficients_.row(i);
  return {knots_[i], c[0], c[1], c[2], c[3]};
}

}  // namespace taylorc::tables
