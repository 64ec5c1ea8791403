#include "apps/taylorc/table_options.hpp"

#include <optional>
#include <stdexcept>

#include "compiler/sensitivity/augment.hpp"
#include "runtime/tables/table_builders.hpp"
#include "runtime/tables/table_csv.hpp"

namespace taylorc::cli {

void add_table_options(CLI::App& cmd, TableSources& s) {
  cmd.add_option("--spline", s.spline, "NAME=points.csv: table NAME, natural cubic spline through x,y points");
  cmd.add_option("--pchip", s.pchip, "NAME=points.csv: table NAME, shape-preserving cubic through x,y points");
  cmd.add_option("--linear", s.linear, "NAME=points.csv: table NAME, linear through x,y points");
  cmd.add_option("--table", s.coeffs, "NAME=coeffs.csv: table NAME from segment coefficients x,c0,c1,c2,c3");
}

namespace {

enum class Source { spline, pchip, linear, coeffs };

const char* option_name(Source s) {
  switch (s) {
    case Source::spline: return "--spline";
    case Source::pchip: return "--pchip";
    case Source::linear: return "--linear";
    case Source::coeffs: return "--table";
  }
  return "?";
}

// A table from points, kept for the knot-value tables of --wrt T[k].
struct FromPoints {
  tables::Interpolation kind;
  tables::TablePoints points;
};

tables::Table build(Source s, const std::string& path, const std::string& name, std::optional<FromPoints>& points) {
  try {
    if (s == Source::coeffs) return tables::read_coeffs_csv(path);
    const tables::TablePoints p = tables::read_points_csv(path);
    const tables::Interpolation kind = s == Source::spline  ? tables::Interpolation::natural_spline
                                       : s == Source::pchip ? tables::Interpolation::pchip
                                                            : tables::Interpolation::linear;
    points = FromPoints{kind, p};
    return tables::make_table(kind, p.x, p.y);
  } catch (const std::invalid_argument& e) {  // points that make no table
    throw std::invalid_argument(std::string(option_name(s)) + " " + name + "=" + path + ": " + e.what());
  }
}

}  // namespace

std::vector<tables::Table> load_tables(const TableSources& sources, const KernelInfo& info) {
  const std::size_t n = info.tables.size();
  std::vector<std::optional<tables::Table>> found(n);
  std::vector<std::optional<FromPoints>> points(n);
  auto take = [&](const std::vector<std::string>& specs, Source kind) {
    for (const std::string& spec : specs) {
      const auto eq = spec.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
        throw std::invalid_argument(std::string(option_name(kind)) + " '" + spec + "': expected NAME=FILE");
      const std::string name = spec.substr(0, eq), path = spec.substr(eq + 1);
      std::size_t i = 0;
      while (i < n && info.tables[i].name != name) ++i;
      if (i == n) {
        std::string known;
        for (const auto& t : info.tables) known += (known.empty() ? "" : ", ") + t.name;
        throw std::invalid_argument(std::string(option_name(kind)) + " " + spec + ": the model has no table '" + name +
                                    "'" + (known.empty() ? " (it has none)" : " (its tables: " + known + ")"));
      }
      if (found[i]) throw std::invalid_argument("table '" + name + "' given twice");
      found[i] = build(kind, path, name, points[i]);
    }
  };
  take(sources.spline, Source::spline);
  take(sources.pchip, Source::pchip);
  take(sources.linear, Source::linear);
  take(sources.coeffs, Source::coeffs);
  // The knot-value tables of an augmented kernel (--wrt T[k]): d(T)/d(T[k])
  // from T's points and interpolation.
  for (std::size_t t = 0; t < n; ++t) {
    if (!points[t]) continue;
    const auto& [kind, p] = *points[t];
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < static_cast<int>(p.x.size()) && !found[i]; ++k)
        if (info.tables[i].name == sensitivity::knot_table_name(info.tables[t].name, k))
          found[i] = tables::knot_derivative_table(kind, p.x, p.y, k);
  }
  std::vector<tables::Table> out;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& name = info.tables[i].name;
    if (!found[i] && name.rfind("d(", 0) == 0)
      throw std::invalid_argument("table '" + name +
                                  "' (a knot value's sensitivity, --wrt T[k]) is made from T's points: give T by "
                                  "--spline, --pchip or --linear, with more than k points");
    if (!found[i])
      throw std::invalid_argument("table '" + name + "' has no data: give --spline " + name + "=FILE, --pchip " + name +
                                  "=FILE, --linear " + name + "=FILE or --table " + name + "=FILE");
    out.push_back(std::move(*found[i]));
  }
  return out;
}

}  // namespace taylorc::cli
