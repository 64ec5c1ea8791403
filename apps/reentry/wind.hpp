// Wind profiles for horus_wind.ode (horus-model.md §9, the paper's Sec. III B
// recipe with public statistics in place of GRAM99).
//
// A profile is built from a seed:
//   1. samples every 2 km from 0 to 150 km (76 altitudes), per component
//      (north, east, down) = mean + a vertically correlated perturbation:
//        mean      east: s * hwm_absu_mean (HWM14 mean zonal-wind magnitude),
//                  s = +-1 drawn once per profile (the statistics give a
//                  magnitude, not a direction); north, down: 0;
//        1-sigma   north: gram_v_sd_nominal, east: gram_u_sd_nominal,
//                  down: gram_w_sd_nominal (Earth-GRAM nominal 1-sigma);
//        shape     a unit-variance AR(1) process in altitude per component,
//                  z_0 = n_0, z_k = rho z_{k-1} + sqrt(1 - rho^2) n_k,
//                  rho = exp(-2 km / L), L the correlation length (8 km by
//                  default); perturbation = sigma(alt) * z;
//      statistics above 130 km (the file's last row) are held at 130 km;
//   2. a 5-point moving average (centred; at the ends the window is cut to
//      the samples that exist: 3 at the end points, 4 next to them);
//   3. per component a natural cubic spline through the smoothed samples
//      (tables::natural_spline_table; end values held outside 0-150 km).
//
// Random numbers: std::mt19937_64 (its output is fixed by the standard)
// seeded with the seed; normals by the polar form of Box-Muller (Marsaglia),
// whose one transcendental, log, is computed here with + - * / only (this
// file is compiled with -ffp-contract=off), so a seed gives bit-identical
// samples on every platform and compiler. (std::normal_distribution and
// libm's log and exp are not portable to the last bit; the correlation
// rho uses portable_exp.) Draw order: the sign s, then
// for each component (north, east, down) the 76 normals bottom-up.
//
// File format of a profile (--wind-file, --export-wind): CSV with header
// `altitude_m,v_north,v_east,v_down` (m, m/s, NED), one sample per line,
// altitudes strictly increasing, at least 2; '#' comment and blank lines
// ignored. Export writes 17 significant digits, so a loaded export is the
// same doubles and gives bit-identical flights.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "apps/reentry/csv.hpp"
#include "runtime/tables/table.hpp"

namespace taylorc::reentry {

// Per-altitude statistics (models/data/wind_statistics_summary.csv).
struct WindStatistics {
  std::vector<double> alt_m;
  std::vector<double> mean_east;                   // hwm_absu_mean_ms
  std::vector<double> sd_north, sd_east, sd_down;  // gram_{v,u,w}_sd_nominal_ms

  // Linear interpolation in altitude; the end rows held outside.
  double interp(const std::vector<double>& column, double alt) const;
};

// Reads the summary CSV (columns by header name). Throws std::runtime_error
// with file:line on bad input.
WindStatistics read_wind_statistics(const std::string& path);
WindStatistics wind_statistics_from_csv(const CsvTable& t);  // the same from a parsed file

struct WindGeneratorOptions {
  double top_m = 150000.0;
  double spacing_m = 2000.0;
  double correlation_km = 8.0;
  int window = 5;  // moving-average points (odd)
};

// Wind samples: altitude and the three NED components.
struct WindSamples {
  std::vector<double> alt_m;
  std::array<std::vector<double>, 3> v;  // north, east, down

  std::size_t size() const { return alt_m.size(); }
};

// Every stage of a generated profile (for plots and tests).
struct GeneratedWind {
  std::uint64_t seed = 0;
  double east_sign = 1.0;
  WindSamples mean;      // the means at the sample altitudes
  WindSamples raw;       // mean + perturbation
  WindSamples smoothed;  // after the moving average: the profile
};

GeneratedWind generate_wind(const WindStatistics& stats, std::uint64_t seed, const WindGeneratorOptions& opts = {});

// Centred moving average of `window` points, the window cut at the ends.
std::vector<double> moving_average(const std::vector<double>& y, int window);

// The three tables (north, east, down) of a profile: natural cubic splines.
std::array<tables::Table, 3> wind_tables(const WindSamples& w);

// The profile file format (see above). read throws std::runtime_error
// "<path>:<line>: <what>".
WindSamples read_wind_csv(const std::string& path);
WindSamples wind_from_csv(const CsvTable& t);  // the same from a parsed file
void write_wind_csv(const WindSamples& w, const std::string& path);

// Portable random numbers (see the file comment).
class PortableNormal {
 public:
  explicit PortableNormal(std::uint64_t seed) : engine_(seed) {}
  // Uniform in (0, 1): 53 random bits, never 0 or 1.
  double uniform();
  double normal();

 private:
  std::mt19937_64 engine_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

// Natural logarithm from + - * / and frexp/ldexp only (bit-identical on
// every IEEE-754 platform); x > 0 finite. Relative error ~1 ulp.
double portable_log(double x);
// exp(x) the same way, |x| <= 700 (a few ulp).
double portable_exp(double x);

}  // namespace taylorc::reentry
