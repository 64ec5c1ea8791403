#include "runtime/tables/table_builders.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace taylorc::tables {
namespace {

void check_points(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  if (x.size() != y.size())
    throw std::invalid_argument("table points: " + std::to_string(x.size()) + " x values but " +
                                std::to_string(y.size()) + " y values");
  if (x.size() < 2) throw std::invalid_argument("table points: need at least 2, got " + std::to_string(x.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("table points: point " + std::to_string(i) + " is not finite");
    if (i > 0 && !(x[i] > x[i - 1]))
      throw std::invalid_argument("table points: x must increase strictly (x[" + std::to_string(i) + "] <= x[" +
                                  std::to_string(i - 1) + "])");
  }
}

double sign(double v) { return (v > 0) - (v < 0); }

// MATLAB's pchipend: one-sided three-point slope, kept shape-preserving.
double pchip_end_slope(double h1, double h2, double del1, double del2) {
  double d = ((2 * h1 + h2) * del1 - h1 * del2) / (h1 + h2);
  if (sign(d) != sign(del1)) d = 0;
  else if (sign(del1) != sign(del2) && std::fabs(d) > std::fabs(3 * del1)) d = 3 * del1;
  return d;
}

}  // namespace

Table hermite_table(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& d) {
  check_points(x, y);
  if (d.size() != x.size())
    throw std::invalid_argument("table points: " + std::to_string(d.size()) + " slopes for " +
                                std::to_string(x.size()) + " points");
  const Eigen::Index n = x.size() - 1;
  SegmentCoefficients c(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = x[i + 1] - x[i];
    const double delta = (y[i + 1] - y[i]) / h;
    c(i, 0) = y[i];
    c(i, 1) = d[i];
    c(i, 2) = (3 * delta - 2 * d[i] - d[i + 1]) / h;
    c(i, 3) = (d[i] - 2 * delta + d[i + 1]) / (h * h);
  }
  return Table(x, std::move(c));
}

Table linear_table(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  check_points(x, y);
  const Eigen::Index n = x.size() - 1;
  SegmentCoefficients c = SegmentCoefficients::Zero(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    c(i, 0) = y[i];
    c(i, 1) = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  }
  return Table(x, std::move(c));
}

Table natural_spline_table(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  check_points(x, y);
  const Eigen::Index n = x.size() - 1;
  const Eigen::VectorXd h = x.tail(n) - x.head(n);
  const Eigen::VectorXd delta = (y.tail(n) - y.head(n)).cwiseQuotient(h);

  // Second derivatives M_i, M_0 = M_n = 0; for i = 1..n-1:
  // h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (delta_i - delta_{i-1}).
  // Symmetric, strictly diagonally dominant: LDLT in natural order has no fill.
  Eigen::VectorXd M = Eigen::VectorXd::Zero(n + 1);
  const Eigen::Index m = n - 1;
  if (m > 0) {
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<std::size_t>(3 * m));
    Eigen::VectorXd rhs(m);
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::Index i = j + 1;
      entries.emplace_back(j, j, 2 * (h[i - 1] + h[i]));
      if (j > 0) entries.emplace_back(j, j - 1, h[i - 1]);
      if (j + 1 < m) entries.emplace_back(j, j + 1, h[i]);
      rhs[j] = 6 * (delta[i] - delta[i - 1]);
    }
    Eigen::SparseMatrix<double> A(m, m);
    A.setFromTriplets(entries.begin(), entries.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> solver(A);
    if (solver.info() != Eigen::Success)
      throw std::invalid_argument("natural spline: the tridiagonal system could not be factorised");
    M.segment(1, m) = solver.solve(rhs);
  }
  SegmentCoefficients c(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    c(i, 0) = y[i];
    c(i, 1) = delta[i] - h[i] * (2 * M[i] + M[i + 1]) / 6;
    c(i, 2) = M[i] / 2;
    c(i, 3) = (M[i + 1] - M[i]) / (6 * h[i]);
  }
  return Table(x, std::move(c));
}

Eigen::VectorXd pchip_slopes(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  check_points(x, y);
  const Eigen::Index n = x.size() - 1;  // segments
  const Eigen::VectorXd h = x.tail(n) - x.head(n);
  const Eigen::VectorXd delta = (y.tail(n) - y.head(n)).cwiseQuotient(h);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n + 1);
  if (n == 1) {
    d.setConstant(delta[0]);
    return d;
  }
  // Interior: zero at a local extremum or flat part, else the weighted
  // harmonic mean of the neighbouring slopes (written as MATLAB does, scaled
  // by the larger slope so that it cannot overflow).
  for (Eigen::Index i = 1; i < n; ++i) {
    if (sign(delta[i - 1]) * sign(delta[i]) <= 0) continue;
    const double hs = h[i - 1] + h[i];
    const double w1 = (h[i - 1] + hs) / (3 * hs);
    const double w2 = (hs + h[i]) / (3 * hs);
    const double dmax = std::max(std::fabs(delta[i - 1]), std::fabs(delta[i]));
    const double dmin = std::min(std::fabs(delta[i - 1]), std::fabs(delta[i]));
    d[i] = dmin / (w1 * (delta[i - 1] / dmax) + w2 * (delta[i] / dmax));
  }
  d[0] = pchip_end_slope(h[0], h[1], delta[0], delta[1]);
  d[n] = pchip_end_slope(h[n - 1], h[n - 2], delta[n - 1], delta[n - 2]);
  return d;
}

Eigen::MatrixXd pchip_slope_jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  check_points(x, y);
  const Eigen::Index n = x.size() - 1;
  const Eigen::VectorXd h = x.tail(n) - x.head(n);
  const Eigen::VectorXd delta = (y.tail(n) - y.head(n)).cwiseQuotient(h);
  // ddelta_i/dy = (e_{i+1} - e_i) / h_i.
  const auto ddelta = [&](Eigen::Index i) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n + 1);
    r[i] = -1 / h[i];
    r[i + 1] = 1 / h[i];
    return r;
  };
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n + 1, n + 1);
  if (n == 1) {
    J.row(0) = J.row(1) = ddelta(0);
    return J;
  }
  // Interior: d = delta1 delta2 / (w1 delta1 + w2 delta2) (the harmonic
  // mean, same-signed slopes), so dd = (w2 delta2^2 ddelta1 + w1 delta1^2
  // ddelta2) / (w1 delta1 + w2 delta2)^2; zero where pchip_slopes sets 0.
  for (Eigen::Index i = 1; i < n; ++i) {
    if (sign(delta[i - 1]) * sign(delta[i]) <= 0) continue;
    const double hs = h[i - 1] + h[i];
    const double w1 = (h[i - 1] + hs) / (3 * hs);
    const double w2 = (hs + h[i]) / (3 * hs);
    const double den = w1 * delta[i - 1] + w2 * delta[i];
    J.row(i) = (w2 * delta[i] * delta[i] * ddelta(i - 1) + w1 * delta[i - 1] * delta[i - 1] * ddelta(i)) / (den * den);
  }
  // Ends: the three-point formula, or its limited values 0 and 3 delta1.
  const auto end = [&](Eigen::Index row, Eigen::Index i1, Eigen::Index i2) {
    const double h1 = h[i1], h2 = h[i2];
    const double d = ((2 * h1 + h2) * delta[i1] - h1 * delta[i2]) / (h1 + h2);
    if (sign(d) != sign(delta[i1])) return;
    if (sign(delta[i1]) != sign(delta[i2]) && std::fabs(d) > std::fabs(3 * delta[i1])) J.row(row) = 3 * ddelta(i1);
    else J.row(row) = ((2 * h1 + h2) * ddelta(i1) - h1 * ddelta(i2)) / (h1 + h2);
  };
  end(0, 0, 1);
  end(n, n - 1, n - 2);
  return J;
}

Table knot_derivative_table(Interpolation kind, const Eigen::VectorXd& x, const Eigen::VectorXd& y, int k) {
  check_points(x, y);
  if (k < 0 || k >= x.size())
    throw std::invalid_argument("knot derivative: knot " + std::to_string(k) + " is out of range (the table has " +
                                std::to_string(x.size()) + " knots)");
  const Eigen::VectorXd e = Eigen::VectorXd::Unit(x.size(), k);
  switch (kind) {
    case Interpolation::linear: return linear_table(x, e);
    case Interpolation::natural_spline: return natural_spline_table(x, e);
    case Interpolation::pchip: return hermite_table(x, e, pchip_slope_jacobian(x, y).col(k));
  }
  throw std::invalid_argument("table: unknown interpolation");
}

Table pchip_table(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  return hermite_table(x, y, pchip_slopes(x, y));
}

Table make_table(Interpolation kind, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  switch (kind) {
    case Interpolation::linear: return linear_table(x, y);
    case Interpolation::natural_spline: return natural_spline_table(x, y);
    case Interpolation::pchip: return pchip_table(x, y);
  }
  throw std::invalid_argument("table: unknown interpolation");
}

}  // namespace taylorc::tables
