// Run-time tables from the command line:
//   --spline NAME=points.csv   natural cubic spline through x,y points
//   --pchip NAME=points.csv    shape-preserving cubic (MATLAB pchip)
//   --linear NAME=points.csv   straight segments
//   --table NAME=coeffs.csv    per-segment coefficients x,c0,c1,c2,c3
// (formats: runtime/tables/table_csv.hpp). Every table of the model needs
// exactly one; a missing, unknown or repeated NAME is an error naming it.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "runtime/kernel/kernel.hpp"
#include "runtime/tables/table.hpp"

namespace taylorc::cli {

struct TableSources {
  std::vector<std::string> spline, pchip, linear, coeffs;
};

void add_table_options(CLI::App& cmd, TableSources& sources);

// One table per KernelInfo::tables entry, in that order. Throws
// std::invalid_argument (bad NAME=FILE, unknown/missing/repeated table) or
// std::runtime_error (a file that cannot be read or parsed, with file:line).
std::vector<tables::Table> load_tables(const TableSources& sources, const KernelInfo& info);

}  // namespace taylorc::cli
