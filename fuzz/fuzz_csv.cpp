// Fuzz target: the CSV readers on arbitrary bytes -- table points and
// segment coefficients (runtime/tables/table_csv.hpp, then the tables built
// from them and evaluated), the reentry app's strict CSV reader and what
// reads wind profiles and wind statistics from it (apps/reentry). Bad input
// may only throw std::runtime_error or std::invalid_argument (the documented
// errors); anything else (another exception, a crash, a non-finite value
// from a table that was accepted) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "apps/reentry/csv.hpp"
#include "apps/reentry/wind.hpp"
#include "runtime/tables/table_builders.hpp"
#include "runtime/tables/table_csv.hpp"

using namespace taylorc;

namespace {

template <class F>
void expect_documented_errors(F&& f) {
  try {
    f();
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {}
}

// A table accepted from finite numbers evaluates to finite numbers at its
// knots, between them and outside them.
void probe(const tables::Table& table, double lo, double hi) {
  for (double x : {lo, hi, 0.5 * (lo + hi), lo - 1.0, hi + 1.0, lo + 0.25 * (hi - lo)})
    if (!std::isfinite(table.evaluate(x))) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  expect_documented_errors([&] {
    std::istringstream in(text);
    const tables::TablePoints p = tables::parse_points_csv(in, "fuzz.csv");
    const double lo = p.x[0], hi = p.x[p.x.size() - 1];
    // Data near the limits of double may give infinite coefficients by plain
    // arithmetic; finiteness is checked on moderate data only.
    bool tame = p.x.cwiseAbs().maxCoeff() < 1e6 && p.y.cwiseAbs().maxCoeff() < 1e6;
    for (Eigen::Index i = 1; i < p.x.size(); ++i) tame = tame && p.x[i] - p.x[i - 1] > 1e-6;
    for (auto kind :
         {tables::Interpolation::linear, tables::Interpolation::natural_spline, tables::Interpolation::pchip})
      expect_documented_errors([&] {
        const tables::Table t = tables::make_table(kind, p.x, p.y);
        if (tame) probe(t, lo, hi);
      });
  });
  expect_documented_errors([&] {
    std::istringstream in(text);
    const tables::Table t = tables::parse_coeffs_csv(in, "fuzz.csv");
    (void)t.evaluate(0.0);
  });
  expect_documented_errors([&] {
    const reentry::CsvTable t = reentry::parse_csv(text, "fuzz.csv");
    expect_documented_errors([&] {
      const reentry::WindSamples w = reentry::wind_from_csv(t);
      (void)reentry::wind_tables(w);
    });
    expect_documented_errors([&] { (void)reentry::wind_statistics_from_csv(t); });
  });
  return 0;
}
