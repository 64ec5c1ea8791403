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

}  // namespace taylorc::tables
