// Wind profiles (see wind.hpp). Compiled with -ffp-contract=off: every
// operation of the generator rounds as IEEE-754 says, on every platform.
#include "apps/reentry/wind.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "apps/reentry/csv.hpp"
#include "runtime/tables/table_builders.hpp"

namespace taylorc::reentry {

double portable_log(double x) {
  if (!(x > 0.0) || !std::isfinite(x)) throw std::domain_error("portable_log: argument must be positive and finite");
  int e = 0;
  double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1): exact
  if (m < 0.70710678118654752440) {
    m *= 2.0;  // exact
    --e;
  }
  // log m = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...), |s| <= 0.1716.
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 27.0;
  for (int k = 12; k >= 0; --k) p = p * s2 + 1.0 / (2.0 * k + 1.0);
  const double log_m = 2.0 * s * p;
  // ln 2 split (fdlibm): e * ln2_hi is exact for |e| < 2^11.
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  return de * ln2_hi + (de * ln2_lo + log_m);
}

double portable_exp(double x) {
  if (!std::isfinite(x) || std::fabs(x) > 700.0) throw std::domain_error("portable_exp: argument out of range");
  // x = n ln2 + r, |r| <= ln2 / 2 (Cody-Waite, ln 2 split so that n ln2_hi
  // is exact), exp(r) by its Taylor series (Horner, 22 terms), times 2^n.
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  const double n = std::floor(x / 0.69314718055994530942 + 0.5);
  const double r = (x - n * ln2_hi) - n * ln2_lo;
  double p = 1.0;
  for (int j = 22; j >= 1; --j) p = 1.0 + p * r / static_cast<double>(j);
  return std::ldexp(p, static_cast<int>(n));
}

double PortableNormal::uniform() {
  // 53 random bits, plus one half ulp: (k + 0.5) 2^-53 lies in (0, 1).
  const std::uint64_t k = engine_() >> 11;
  return (static_cast<double>(k) + 0.5) * 0x1.0p-53;
}

double PortableNormal::normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * portable_log(s) / s);  // sqrt: correctly rounded
  spare_ = v * f;
  have_spare_ = true;
  return u * f;
}

double WindStatistics::interp(const std::vector<double>& column, double alt) const {
  if (alt <= alt_m.front()) return column.front();
  if (alt >= alt_m.back()) return column.back();
  const auto it = std::upper_bound(alt_m.begin(), alt_m.end(), alt);
  const std::size_t i = static_cast<std::size_t>(it - alt_m.begin()) - 1;
  const double w = (alt - alt_m[i]) / (alt_m[i + 1] - alt_m[i]);
  return column[i] + w * (column[i + 1] - column[i]);
}

WindStatistics read_wind_statistics(const std::string& path) { return wind_statistics_from_csv(read_csv(path)); }

WindStatistics wind_statistics_from_csv(const CsvTable& t) {
  const std::string& path = t.source;
  const auto col = [&](const std::string& name) { return t.column(name); };
  WindStatistics s;
  for (double km : col("alt_km")) s.alt_m.push_back(km * 1000.0);
  s.mean_east = col("hwm_absu_mean_ms");
  s.sd_north = col("gram_v_sd_nominal_ms");
  s.sd_east = col("gram_u_sd_nominal_ms");
  s.sd_down = col("gram_w_sd_nominal_ms");
  if (s.alt_m.size() < 2) throw std::runtime_error(path + ": fewer than 2 rows of statistics");
  for (std::size_t i = 1; i < s.alt_m.size(); ++i)
    if (!(s.alt_m[i] > s.alt_m[i - 1]))
      throw std::runtime_error(path + ": altitudes not strictly increasing at row " + std::to_string(i + 1));
  return s;
}

std::vector<double> moving_average(const std::vector<double>& y, int window) {
  if (window < 1 || window % 2 == 0) throw std::invalid_argument("moving_average: the window must be odd and >= 1");
  const int n = static_cast<int>(y.size()), half = window / 2;
  std::vector<double> out(y.size());
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - half), hi = std::min(n - 1, i + half);
    double sum = 0.0;
    for (int j = lo; j <= hi; ++j) sum += y[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(i)] = sum / static_cast<double>(hi - lo + 1);
  }
  return out;
}

GeneratedWind generate_wind(const WindStatistics& stats, std::uint64_t seed, const WindGeneratorOptions& opts) {
  if (!(opts.spacing_m > 0) || !(opts.top_m > 0) || !(opts.correlation_km > 0))
    throw std::invalid_argument("wind generator: spacing, top and correlation length must be positive");
  const int n = static_cast<int>(std::floor(opts.top_m / opts.spacing_m + 1e-9)) + 1;
  GeneratedWind g;
  g.seed = seed;
  PortableNormal rng(seed);
  g.east_sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
  const double rho = portable_exp(-opts.spacing_m / (opts.correlation_km * 1000.0));
  const double innov = std::sqrt(1.0 - rho * rho);
  for (WindSamples* w : {&g.mean, &g.raw, &g.smoothed}) {
    w->alt_m.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) w->alt_m[static_cast<std::size_t>(i)] = opts.spacing_m * i;
    for (auto& c : w->v) c.assign(static_cast<std::size_t>(n), 0.0);
  }
  const std::vector<double>* sd[3] = {&stats.sd_north, &stats.sd_east, &stats.sd_down};
  for (int c = 0; c < 3; ++c) {
    double z = 0.0;
    for (int i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const double alt = g.raw.alt_m[k];
      const double nrm = rng.normal();
      z = i == 0 ? nrm : rho * z + innov * nrm;
      const double mean = c == 1 ? g.east_sign * stats.interp(stats.mean_east, alt) : 0.0;
      g.mean.v[static_cast<std::size_t>(c)][k] = mean;
      g.raw.v[static_cast<std::size_t>(c)][k] = mean + stats.interp(*sd[c], alt) * z;
    }
    g.smoothed.v[static_cast<std::size_t>(c)] = moving_average(g.raw.v[static_cast<std::size_t>(c)], opts.window);
  }
  return g;
}

std::array<tables::Table, 3> wind_tables(const WindSamples& w) {
  const Eigen::Index n = static_cast<Eigen::Index>(w.size());
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(w.alt_m.data(), n);
  const auto table = [&](int c) {
    return tables::natural_spline_table(x,
                                        Eigen::Map<const Eigen::VectorXd>(w.v[static_cast<std::size_t>(c)].data(), n));
  };
  return {table(0), table(1), table(2)};
}

WindSamples read_wind_csv(const std::string& path) { return wind_from_csv(read_csv(path)); }

WindSamples wind_from_csv(const CsvTable& t) {
  const std::string& path = t.source;
  const std::vector<std::string> expected = {"altitude_m", "v_north", "v_east", "v_down"};
  if (t.header != expected)
    throw std::runtime_error(path + ":" + std::to_string(t.header_line) +
                             ": expected the header altitude_m,v_north,v_east,v_down");
  WindSamples w;
  w.alt_m = t.column("altitude_m");
  w.v[0] = t.column("v_north");
  w.v[1] = t.column("v_east");
  w.v[2] = t.column("v_down");
  if (w.size() < 2) throw std::runtime_error(path + ": a wind profile needs at least 2 samples");
  for (std::size_t i = 1; i < w.size(); ++i)
    if (!(w.alt_m[i] > w.alt_m[i - 1]))
      throw std::runtime_error(path + ":" + std::to_string(t.row_lines[i]) + ": altitude_m not strictly increasing");
  return w;
}

void write_wind_csv(const WindSamples& w, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << "altitude_m,v_north,v_east,v_down\n";
  char buf[128];
  for (std::size_t i = 0; i < w.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g\n", w.alt_m[i], w.v[0][i], w.v[1][i], w.v[2][i]);
    out << buf;
  }
  if (!out) throw std::runtime_error("error writing '" + path + "'");
}

}  // namespace taylorc::reentry
