// reentry simulate: one flight, its report, optionally its trajectory CSV.
#include <chrono>
#include <iostream>
#include <sstream>

#include "apps/common/number_checks.hpp"
#include "apps/reentry/commands.hpp"
#include "apps/reentry/csv.hpp"
#include "apps/reentry/report.hpp"
#include "runtime/integrator/step_control.hpp"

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

void check_nodes_syntax(const std::string& text, const std::string& option) { (void)parse_nodes(text, option); }

struct SimulateOptions {
  WindChoice wind;
  std::string export_wind;
  std::string profile = "reference", alpha, sigma;
  double tol = 1e-10;
  int order = 0;
  std::string backend = "jit";
  std::string integrator = "tsi";
  bool cartesian = false;
  std::string csv;
  double csv_dt = 1.0;
  bool json = false;
  bool timing = false;
  std::string models_dir;
  std::string jit_shape = "auto";
  double t_max = 1e4;
};

int simulate(const SimulateOptions& o) {
  // Everything that can be checked before the (possibly slow) kernel.
  const Backend backend = parse_backend(o.backend);
  const Integrator integrator = parse_integrator(o.integrator);
  const std::optional<WindSamples> wind = load_wind(o.wind, o.models_dir);
  if (!o.export_wind.empty() && !wind) throw std::invalid_argument("--export-wind needs --wind-seed or --wind-file");
  if (!o.alpha.empty()) check_nodes_syntax(o.alpha, "--alpha");
  if (!o.sigma.empty()) check_nodes_syntax(o.sigma, "--sigma");
  if (o.profile == "reference") {  // checkable before the kernel
    Profile p = reference_profile();
    if (!o.alpha.empty()) p.alpha_deg = parse_nodes(o.alpha, "--alpha");
    if (!o.sigma.empty()) p.sigma_deg = parse_nodes(o.sigma, "--sigma");
    check_profile(p);
  }
  if (!o.csv.empty()) cli_checks::grid_points(o.t_max, o.csv_dt, "--csv-dt");

  KernelRequest req;
  req.backend = backend;
  req.wind = wind.has_value();
  req.cartesian = o.cartesian;
  if (req.wind && req.cartesian) throw std::invalid_argument("--cartesian flies the model without wind");
  if (integrator != Integrator::tsi && o.order != 0)
    throw std::invalid_argument("--order is the Taylor order (tsi only)");
  req.order = o.order > 0 ? o.order : automatic_order(o.tol);
  req.models_dir = o.models_dir;
  req.jit_shape = o.jit_shape;
  const LoadedKernel k = load_horus_kernel(req);
  const Simulator sim(k.kernel);

  FlightSpec spec;
  spec.profile = choose_profile(sim, o.profile, o.alpha, o.sigma);
  spec.wind = wind;
  spec.integrator = integrator;
  spec.tol = o.tol;
  spec.order = o.order;
  spec.t_max = o.t_max;
  spec.csv_dt = o.csv.empty() ? 0.0 : o.csv_dt;

  const auto start = std::chrono::steady_clock::now();
  const FlightResult r = sim.fly(spec);
  const double flight_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  if (!o.csv.empty()) write_trajectory_csv(r, o.csv);
  if (!o.export_wind.empty()) write_wind_csv(*wind, o.export_wind);

  RunContext ctx;
  ctx.model = model_name(req);
  ctx.integrator = o.integrator;
  ctx.backend = o.backend;
  ctx.tol = o.tol;
  ctx.wind_seed = o.wind.seed;
  ctx.wind_file = o.wind.file;
  ctx.profile = spec.profile;
  ctx.energy_nodes = sim.energy_nodes();
  if (o.json) {
    nlohmann::ordered_json j = json_report(r, ctx);
    if (o.timing) j["timing"] = {{"kernel_ms", k.load_ms}, {"flight_ms", flight_ms}, {"kernel", k.detail}};
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << text_summary(r, ctx);
    if (o.timing)
      std::cout << "timing: kernel " << k.load_ms << " ms (" << k.detail << "), flight " << flight_ms << " ms\n";
  }
  // A flight that ended on a model event is a result, whatever the event;
  // an integrator failure (non-finite state, step limit, ...) is not.
  return r.terminal ? 0 : 3;
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "fly the HORUS entry (Table 1 initial state) to its terminal event");
  auto o = std::make_shared<SimulateOptions>();
  add_wind_options(*cmd, o->wind);
  cmd->add_option("--export-wind", o->export_wind, "write the wind profile flown (altitude_m,v_north,v_east,v_down)");
  add_profile_options(*cmd, o->profile, o->alpha, o->sigma, "control profile");
  cmd->add_option("--tol", o->tol, "relative = absolute tolerance")
      ->check(cli_checks::tolerance())
      ->capture_default_str();
  cmd->add_option("--order", o->order, "Taylor order (0: automatic)")->check(CLI::Range(0, 60))->capture_default_str();
  cmd->add_option("--backend", o->backend, "cpp (build-time C++), jit (LLVM) or interp")
      ->check(CLI::IsMember({"cpp", "jit", "interp"}))
      ->capture_default_str();
  cmd->add_option("--integrator", o->integrator,
                  "tsi (Taylor, G-stop), rkf56 (RKF5(6) without G-stop, as the paper's), rkf56-gstop, "
                  "dopri5 or rkf78 (boost::odeint, no G-stop)")
      ->check(CLI::IsMember({"tsi", "rkf56", "rkf56-gstop", "dopri5", "rkf78"}))
      ->capture_default_str();
  cmd->add_flag("--cartesian", o->cartesian,
                "fly horus_cartesian.ode: the same physics in Earth-fixed Cartesian states (no wind)");
  cmd->add_option("--csv", o->csv,
                  "write the trajectory on a time grid to this file (tsi: dense output; the Runge-Kutta "
                  "integrators step onto the grid times, which shortens their steps)");
  cmd->add_option("--csv-dt", o->csv_dt, "time step of the --csv grid [s]")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print the final report as JSON");
  cmd->add_flag("--timing", o->timing, "add kernel and flight times to the report (no longer deterministic)");
  cmd->add_option("--jit-shape", o->jit_shape, "JIT code shape (auto: unrolled when small)")
      ->check(CLI::IsMember({"auto", "unrolled", "compact"}))
      ->capture_default_str();
  cmd->add_option("--models", o->models_dir, "folder with horus.ode, horus_wind.ode and data/ (jit, interp)");
  cmd->add_option("--t-max", o->t_max, "safety bound on the flight time [s]")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->callback([o] {
    const int rc = simulate(*o);
    if (rc != 0) throw ExitStatus{rc};
  });
}

}  // namespace taylorc::reentry
