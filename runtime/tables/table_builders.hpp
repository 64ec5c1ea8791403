// Tables from points (x_i, y_i), i = 0..n, x strictly increasing:
//   linear          straight segments (c2 = c3 = 0);
//   natural_spline  C2 cubic spline with zero second derivative at both
//                   ends (the tridiagonal system solved with Eigen);
//   pchip           shape-preserving piecewise cubic Hermite, as MATLAB's
//                   pchip: Fritsch-Carlson/Brodlie weighted harmonic mean
//                   slopes inside, the three-point shape-preserving formula
//                   at the ends; linear for two points.
// Invalid points (sizes differ, fewer than 2, NaN/inf, x not strictly
// increasing) throw std::invalid_argument naming the offending index.
#pragma once

#include <Eigen/Core>

#include "runtime/tables/table.hpp"

namespace taylorc::tables {

enum class Interpolation { linear, natural_spline, pchip };

Table linear_table(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
Table natural_spline_table(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
Table pchip_table(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
Table make_table(Interpolation kind, const Eigen::VectorXd& x, const Eigen::VectorXd& y);

// The cubic Hermite segments through (x_i, y_i) with slopes d_i.
Table hermite_table(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& d);

// MATLAB pchip's slopes d_i (exposed for tests and for users who want them).
Eigen::VectorXd pchip_slopes(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
// Their Jacobian J(i, k) = dd_i/dy_k, branch by branch as pchip_slopes
// decides (a slope the limiter set to 0 or 3 delta has that derivative).
Eigen::MatrixXd pchip_slope_jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& y);

// The derivative of the table through (x, y) with respect to the knot value
// y_k, as a table on the same knots: every builder's segment coefficients
// are linear in (y, d), so it is the builder's cubic through the unit vector
// e_k (linear, natural spline) or the Hermite cubic through e_k with slopes
// J e_k (pchip). The end values held outside the knots differentiate to
// e_k's. It is what a kernel augmented with sensitivities wrt "T[k]"
// (compiler/sensitivity) needs as the data of table d(T)/d(T[k]).
// Throws std::invalid_argument for bad points or k out of range.
Table knot_derivative_table(Interpolation kind, const Eigen::VectorXd& x, const Eigen::VectorXd& y, int k);

}  // namespace taylorc::tables
