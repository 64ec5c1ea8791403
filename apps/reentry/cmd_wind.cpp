// reentry wind: generate (or load) a wind profile and write its stages, for
// plots (paper Fig. 2) and for reproducing a run elsewhere.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "apps/common/number_checks.hpp"
#include "apps/reentry/commands.hpp"
#include "runtime/tables/table_csv.hpp"

namespace taylorc::reentry {

namespace {

struct WindOptions {
  std::uint64_t seed = 1;
  std::string stats_file, models_dir;
  double correlation_km = 8.0;
  std::string csv, fine, export_file, coeffs;
  double fine_dz = 100.0;
};

void write_line(std::ofstream& out, std::initializer_list<double> values) {
  char buf[64];
  bool first = true;
  for (double v : values) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out << (first ? "" : ",") << buf;
    first = false;
  }
  out << '\n';
}

void run_wind(const WindOptions& o) {
  const std::string stats = o.stats_file.empty() ? (o.models_dir.empty() ? default_models_dir() : o.models_dir) +
                                                       "/data/wind_statistics_summary.csv"
                                                 : o.stats_file;
  WindGeneratorOptions go;
  go.correlation_km = o.correlation_km;
  const GeneratedWind g = generate_wind(read_wind_statistics(stats), o.seed, go);
  const auto tabs = wind_tables(g.smoothed);
  if (!o.csv.empty()) {
    std::ofstream out(o.csv);
    if (!out) throw std::runtime_error("cannot write '" + o.csv + "'");
    out << "altitude_m,mean_north,mean_east,mean_down,raw_north,raw_east,raw_down,smooth_north,smooth_east,smooth_"
           "down\n";
    for (std::size_t i = 0; i < g.raw.size(); ++i)
      write_line(out, {g.raw.alt_m[i], g.mean.v[0][i], g.mean.v[1][i], g.mean.v[2][i], g.raw.v[0][i], g.raw.v[1][i],
                       g.raw.v[2][i], g.smoothed.v[0][i], g.smoothed.v[1][i], g.smoothed.v[2][i]});
  }
  if (!o.fine.empty()) {
    std::ofstream out(o.fine);
    if (!out) throw std::runtime_error("cannot write '" + o.fine + "'");
    out << "altitude_m,v_north,v_east,v_down\n";
    const double top = g.smoothed.alt_m.back();
    const int n = static_cast<int>(cli_checks::grid_points(top, o.fine_dz, "--fine-dz")) - 1;
    for (int i = 0; i <= n; ++i) {
      const double z = i * o.fine_dz;
      write_line(out, {z, tabs[0].evaluate(z), tabs[1].evaluate(z), tabs[2].evaluate(z)});
    }
  }
  if (!o.export_file.empty()) write_wind_csv(g.smoothed, o.export_file);
  if (!o.coeffs.empty()) {
    const char* names[3] = {"north", "east", "down"};
    for (int c = 0; c < 3; ++c)
      tables::write_coeffs_csv(tabs[static_cast<std::size_t>(c)], o.coeffs + "_" + names[c] + ".csv");
  }
  double vmax = 0.0;
  for (std::size_t i = 0; i < g.smoothed.size(); ++i)
    vmax = std::max(vmax, std::hypot(g.smoothed.v[0][i], g.smoothed.v[1][i]));
  std::cout << "wind profile seed " << o.seed << ": " << g.smoothed.size() << " samples 0-"
            << g.smoothed.alt_m.back() / 1000.0 << " km, mean east wind sign " << (g.east_sign > 0 ? "+" : "-")
            << ", max horizontal speed " << vmax << " m/s\n";
}

}  // namespace

void add_wind_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("wind", "generate a wind profile (samples, moving average, spline) and write it");
  auto o = std::make_shared<WindOptions>();
  cmd->add_option("--seed", o->seed, "random seed")->capture_default_str();
  cmd->add_option("--wind-stats", o->stats_file,
                  "wind statistics (default: <models>/data/wind_statistics_summary.csv)");
  cmd->add_option("--models", o->models_dir, "models folder (for the default statistics)");
  cmd->add_option("--wind-corr-km", o->correlation_km, "vertical correlation length [km]")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->add_option("--csv", o->csv, "write the 2-km samples: mean, raw (mean + perturbation), smoothed, per component");
  cmd->add_option("--fine", o->fine, "write the splines through the smoothed samples on a fine altitude grid");
  cmd->add_option("--fine-dz", o->fine_dz, "altitude step of --fine [m]")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->add_option("--export", o->export_file, "write the profile (altitude_m,v_north,v_east,v_down) for --wind-file");
  cmd->add_option("--coeffs", o->coeffs, "write the spline segments PREFIX_{north,east,down}.csv (x,c0,c1,c2,c3)");
  cmd->callback([o] { run_wind(*o); });
}

}  // namespace taylorc::reentry
