// reentry simulate: one flight, its report, optionally its trajectory CSV.
#include <iostream>
#include <sstream>

#include "apps/common/number_checks.hpp"
#include "apps/reentry/commands.hpp"
#include "apps/reentry/csv.hpp"
#include "apps/reentry/report.hpp"
#include "apps/reentry/simulate_run.hpp"

namespace taylorc::reentry {

std::array<double, 6> parse_nodes(const std::string& text, const std::string& option) {
  std::vector<std::string> fields;
  std::string cur;
  for (char c : text) {
    if (c == ',') {
      fields.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  fields.push_back(cur);
  if (fields.size() != 6)
    throw std::invalid_argument(option + ": expected 6 comma-separated node values in degrees, got " +
                                std::to_string(fields.size()));
  std::array<double, 6> out{};
  for (std::size_t i = 0; i < 6; ++i)
    if (!parse_number(fields[i], out[i]))
      throw std::invalid_argument(option + ": node " + std::to_string(i + 1) + " ('" + fields[i] +
                                  "') is not a number");
  return out;
}

std::optional<WindSamples> load_wind(const WindChoice& w, const std::string& models_dir) {
  if (w.seed && !w.file.empty()) throw std::invalid_argument("--wind-seed and --wind-file exclude each other");
  if (!w.file.empty()) return read_wind_csv(w.file);
  if (!w.seed) return std::nullopt;
  const std::string stats = w.stats_file.empty() ? (models_dir.empty() ? default_models_dir() : models_dir) +
                                                       "/data/wind_statistics_summary.csv"
                                                 : w.stats_file;
  WindGeneratorOptions o;
  o.correlation_km = w.correlation_km;
  return generate_wind(read_wind_statistics(stats), *w.seed, o).smoothed;
}

Profile choose_profile(const Simulator& sim, const std::string& name, const std::string& alpha,
                       const std::string& sigma) {
  Profile p;
  if (name == "reference") p = reference_profile();
  else if (name == "model") p = sim.default_profile();
  else throw std::invalid_argument("--profile: '" + name + "' (reference or model)");
  if (!alpha.empty()) p.alpha_deg = parse_nodes(alpha, "--alpha");
  if (!sigma.empty()) p.sigma_deg = parse_nodes(sigma, "--sigma");
  check_profile(p);
  return p;
}

void add_profile_options(CLI::App& cmd, std::string& profile, std::string& alpha, std::string& sigma,
                         const std::string& what) {
  cmd.add_option("--profile", profile,
                 what + ": reference (the optimised profile, docs/reentry.md) or model (the model's default nodes)")
      ->check(CLI::IsMember({"reference", "model"}))
      ->capture_default_str();
  cmd.add_option("--alpha", alpha,
                 "angle-of-attack nodes a1,..,a6 [deg] at E_1..E_6, in [15, 40] (replace the profile's)");
  cmd.add_option("--sigma", sigma, "bank-angle magnitude nodes s1,..,s6 [deg], in [0, 90] (replace the profile's)");
}

void add_wind_options(CLI::App& cmd, WindChoice& w) {
  cmd.add_option_function<std::uint64_t>(
      "--wind-seed", [&w](const std::uint64_t& v) { w.seed = v; },
      "fly horus_wind.ode with the wind profile generated from this seed");
  cmd.add_option("--wind-file", w.file, "fly horus_wind.ode with this profile (altitude_m,v_north,v_east,v_down)");
  cmd.add_option("--wind-stats", w.stats_file, "wind statistics (default: <models>/data/wind_statistics_summary.csv)");
  cmd.add_option("--wind-corr-km", w.correlation_km, "vertical correlation length of the perturbations [km]")
      ->check(cli_checks::positive())
      ->capture_default_str();
}

namespace {

struct SimulateOptions {
  SimulateRequest run;
  std::string export_wind;
  std::string csv;
  double csv_dt = 1.0;
  bool json = false;
  bool timing = false;
};

int simulate(const SimulateOptions& o) {
  if (!o.export_wind.empty() && !o.run.wind.any())
    throw std::invalid_argument("--export-wind needs --wind-seed or --wind-file");
  if (!o.csv.empty()) cli_checks::grid_points(o.run.t_max, o.csv_dt, "--csv-dt");
  SimulateRequest request = o.run;
  request.samples_dt = o.csv.empty() ? 0.0 : o.csv_dt;
  const SimulateRun run = run_simulate(request);
  const FlightResult& r = run.result;

  if (!o.csv.empty()) write_trajectory_csv(r, o.csv);
  if (!o.export_wind.empty()) write_wind_csv(*run.wind, o.export_wind);

  const LoadedKernel& k = run.kernel;
  if (o.json) {
    nlohmann::ordered_json j = json_report(r, run.context);
    if (o.timing) j["timing"] = {{"kernel_ms", k.load_ms}, {"flight_ms", run.flight_ms}, {"kernel", k.detail}};
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << text_summary(r, run.context);
    if (o.timing)
      std::cout << "timing: kernel " << k.load_ms << " ms (" << k.detail << "), flight " << run.flight_ms << " ms\n";
  }
  // A flight that ended on a model event is a result, whatever the event;
  // an integrator failure (non-finite state, step limit, ...) is not.
  return r.terminal ? 0 : 3;
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "fly the HORUS entry (Table 1 initial state) to its terminal event");
  auto o = std::make_shared<SimulateOptions>();
  add_wind_options(*cmd, o->run.wind);
  cmd->add_option("--export-wind", o->export_wind, "write the wind profile flown (altitude_m,v_north,v_east,v_down)");
  add_profile_options(*cmd, o->run.profile, o->run.alpha, o->run.sigma, "control profile");
  cmd->add_option("--tol", o->run.tol, "relative = absolute tolerance")
      ->check(cli_checks::tolerance())
      ->capture_default_str();
  cmd->add_option("--order", o->run.order, "Taylor order (0: automatic)")
      ->check(CLI::Range(0, 60))
      ->capture_default_str();
  cmd->add_option("--backend", o->run.backend, "cpp (build-time C++), jit (LLVM) or interp")
      ->check(CLI::IsMember({"cpp", "jit", "interp"}))
      ->capture_default_str();
  cmd->add_option("--integrator", o->run.integrator,
                  "tsi (Taylor, G-stop), rkf56 (RKF5(6) without G-stop, as the paper's), rkf56-gstop, "
                  "dopri5 or rkf78 (boost::odeint, no G-stop)")
      ->check(CLI::IsMember({"tsi", "rkf56", "rkf56-gstop", "dopri5", "rkf78"}))
      ->capture_default_str();
  cmd->add_flag("--cartesian", o->run.cartesian,
                "fly horus_cartesian.ode: the same physics in Earth-fixed Cartesian states (no wind)");
  cmd->add_option("--csv", o->csv,
                  "write the trajectory on a time grid to this file (tsi: dense output; the Runge-Kutta "
                  "integrators step onto the grid times, which shortens their steps)");
  cmd->add_option("--csv-dt", o->csv_dt, "time step of the --csv grid [s]")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print the final report as JSON");
  cmd->add_flag("--timing", o->timing, "add kernel and flight times to the report (no longer deterministic)");
  cmd->add_option("--jit-shape", o->run.jit_shape,
                  "JIT code shape (auto: unrolled when its cold compile fits a 1 s budget or it is in the disk cache)")
      ->check(CLI::IsMember({"auto", "unrolled", "compact"}))
      ->capture_default_str();
  cmd->add_option("--models", o->run.models_dir, "folder with horus.ode, horus_wind.ode and data/ (jit, interp)");
  cmd->add_option("--t-max", o->run.t_max, "safety bound on the flight time [s]")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->callback([o] {
    const int rc = simulate(*o);
    if (rc != 0) throw ExitStatus{rc};
  });
}

}  // namespace taylorc::reentry
