// Tables from CSV files.
//
// Both formats: plain text, '\n' or "\r\n" line ends; blank lines and lines
// whose first non-blank character is '#' are ignored; the first other line
// is the header; fields are comma-separated, surrounding blanks ignored;
// numbers are decimal or scientific (1, -2.5, 3e-4); nan/inf are rejected.
//
// points.csv   header `x,y`; one point per line, at least 2, x strictly
//              increasing. Build the table with table_builders.hpp.
//
// coeffs.csv   header `x,c0,c1,c2,c3`; one line per segment: its left knot
//              x_i and its coefficients in powers of (x - x_i); then one
//              final line with the last knot x_n alone, its coefficient
//              fields absent (`x_n`) or empty (`x_n,,,,`). That line is
//              required (it ends the last segment) and must be the last.
//
//   x,c0,c1,c2,c3
//   0,1,0.5,0,0
//   2,2,0.5,0,0
//   4
//
// Errors throw std::runtime_error with "<source>:<line>: <what>".
#pragma once

#include <iosfwd>
#include <string>

#include <Eigen/Core>

#include "runtime/tables/table.hpp"

namespace taylorc::tables {

struct TablePoints {
  Eigen::VectorXd x, y;
};

TablePoints read_points_csv(const std::string& path);
Table read_coeffs_csv(const std::string& path);
// The same from a stream; `source` names it in messages.
TablePoints parse_points_csv(std::istream& in, const std::string& source);
Table parse_coeffs_csv(std::istream& in, const std::string& source);

// Writes the coeffs.csv format, exactly (17 significant digits).
void write_coeffs_csv(const Table& table, const std::string& path);
void write_coeffs_csv(const Table& table, std::ostream& out);

}  // namespace taylorc::tables
