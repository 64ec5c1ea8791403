// The reentry subcommands (CLI11): simulate, wind, bench, optimize, compare,
// montecarlo, tables, workprecision. Each
// registers itself on the app and runs from its callback; errors are thrown
// (std::exception) and reported once, in main(), as one line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/reentry/campaign.hpp"
#include "apps/reentry/flight.hpp"
#include "apps/reentry/kernels.hpp"
#include "apps/reentry/wind.hpp"

namespace taylorc::reentry {

// A command that completed but ends with this exit code.
struct ExitStatus {
  int code;
};

void add_simulate_command(CLI::App& app);
void add_wind_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_optimize_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_montecarlo_command(CLI::App& app);
void add_tables_command(CLI::App& app);
void add_workprecision_command(CLI::App& app);

// "a1,a2,...,a6" -> 6 numbers; throws std::invalid_argument naming `option`.
std::array<double, 6> parse_nodes(const std::string& text, const std::string& option);

// The profile flown: `reference` (reference_profile()) or `model` (the
// model's default nodes), then --alpha / --sigma (if non-empty) replace the
// alpha or sigma nodes. Checked (check_profile).
Profile choose_profile(const Simulator& sim, const std::string& name, const std::string& alpha,
                       const std::string& sigma);
void add_profile_options(CLI::App& cmd, std::string& profile, std::string& alpha, std::string& sigma,
                         const std::string& what);

// Wind options shared by simulate, bench and optimize.
struct WindChoice {
  std::optional<std::uint64_t> seed;
  std::string file;
  std::string stats_file;  // empty: <models>/data/wind_statistics_summary.csv
  double correlation_km = 8.0;
  bool any() const { return seed.has_value() || !file.empty(); }
};
void add_wind_options(CLI::App& cmd, WindChoice& w);
// The samples the choice names (none without wind); throws on bad input.
std::optional<WindSamples> load_wind(const WindChoice& w, const std::string& models_dir);

// The options that draw a campaign's trajectories (montecarlo, tables,
// workprecision): --seed, --controls, --alpha-spread, --sigma-spread,
// --models, --t-max.
void add_campaign_draw_options(CLI::App& cmd, CampaignOptions& c, std::string& controls);

}  // namespace taylorc::reentry
