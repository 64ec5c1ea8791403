// reentry optimize: the reference control profile (optimize.hpp).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/common/number_checks.hpp"
#include "apps/reentry/commands.hpp"
#include "apps/reentry/optimize.hpp"
#include "apps/reentry/report.hpp"
#include "runtime/integrator/step_control.hpp"

namespace taylorc::reentry {

namespace {

struct OptimizeCli {
  OptimizeOptions opt;
  std::string profile = "model", alpha, sigma;
  std::string backend = "jit";
  WindChoice wind;
  std::string models_dir;
  std::string json;
  bool verbose = false;
  bool gradient = false;
};

std::string nodes_text(const std::array<double, 6>& v) {
  std::string s;
  char buf[32];
  for (std::size_t i = 0; i < 6; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.4f", i ? "," : "", v[i]);
    s += buf;
  }
  return s;
}

std::array<double, 6> rounded(const std::array<double, 6>& v) {
  std::array<double, 6> r{};
  for (std::size_t i = 0; i < 6; ++i) r[i] = std::round(v[i] * 1e4) / 1e4;
  return r;
}

void run_optimize(OptimizeCli& c) {
  if (!nlopt_available()) throw std::runtime_error("reentry was built without NLopt (install libnlopt-cxx-dev)");
  if (!(c.opt.margin >= 0 && c.opt.margin < 0.5)) throw std::invalid_argument("--margin must be in [0, 0.5)");
  c.opt.wind = load_wind(c.wind, c.models_dir);
  KernelRequest req;
  req.backend = parse_backend(c.backend);
  req.wind = c.opt.wind.has_value();
  req.order = automatic_order(c.opt.tol);
  req.models_dir = c.models_dir;
  const Simulator sim(load_horus_kernel(req).kernel);
  const Profile start = choose_profile(sim, c.profile, c.alpha, c.sigma);
  if (c.gradient && (c.opt.algorithm == "sbplx" || c.opt.algorithm == "neldermead"))
    throw std::invalid_argument("--gradient: the algorithm is slsqp or mma");
  if (!c.gradient && (c.opt.algorithm == "slsqp" || c.opt.algorithm == "mma"))
    throw std::invalid_argument("--algorithm " + c.opt.algorithm + " needs --gradient");
  if (c.gradient && c.opt.algorithm == "cobyla") c.opt.algorithm = "slsqp";
  // --gradient: HORUS augmented with the 12 control nodes, JIT-compiled
  // here (interp with --backend interp; there is no generated C++ of it).
  std::unique_ptr<GradientSimulator> gsim;
  double compile_ms = 0;
  if (c.gradient) {
    KernelRequest greq = req;
    if (greq.backend == Backend::cpp) greq.backend = Backend::jit;
    request_gradients(greq);
    LoadedKernel k = load_horus_kernel(greq);
    compile_ms = k.load_ms;
    gsim = std::make_unique<GradientSimulator>(k.kernel);
  }
  if (c.verbose)
    c.opt.progress = [every = c.gradient ? 1 : 50](int n, const Profile&, const FlightResult& r, bool feasible) {
      if (n % every == 0)
        std::fprintf(stderr, "  eval %d: %s Q = %.6e, q_c %.1f kW/m^2, n_g %.3f, q_bar %.1f Pa%s\n", n,
                     r.outcome.c_str(), r.state[6], r.q_c.value / 1e3, r.n_g.value, r.q_bar.value,
                     feasible ? " (feasible)" : "");
    };
  const auto t0 = std::chrono::steady_clock::now();
  const OptimizeResult res =
      gsim ? optimize_profile_gradient(sim, *gsim, start, c.opt) : optimize_profile(sim, start, c.opt);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The profile as shipped: 4 decimals; check it at several tolerances.
  Profile shipped;
  shipped.alpha_deg = rounded(res.best.alpha_deg);
  shipped.sigma_deg = rounded(res.best.sigma_deg);
  std::printf("optimize (%s, tol %g, margin %g): %d evaluations in %.2f s, %s; best %s\n", c.opt.algorithm.c_str(),
              c.opt.tol, c.opt.margin, res.evals, seconds, res.stop_reason.c_str(),
              res.feasible ? "feasible" : "NOT feasible");
  if (gsim)
    std::printf(
        "  gradients: %d COBYLA flights, then %d %s flights in %d runs of HORUS with 12 node sensitivities "
        "(compiled in %.0f ms)\n",
        res.prephase_evals, res.evals - res.prephase_evals, c.opt.algorithm.c_str(), res.gradient_runs, compile_ms);
  if (!res.feasible)
    std::printf("  NO feasible profile found: the profile below (the least violation met) is not an optimum\n");
  std::printf("  --alpha %s --sigma %s\n", nodes_text(shipped.alpha_deg).c_str(),
              nodes_text(shipped.sigma_deg).c_str());
  nlohmann::ordered_json checks = nlohmann::ordered_json::array();
  for (double tol : {c.opt.tol, 1e-10, 1e-12, 1e-14}) {
    FlightSpec spec;
    spec.profile = shipped;
    spec.tol = tol;
    spec.wind = c.opt.wind;
    const FlightResult r = sim.fly(spec);
    const auto cv = constraint_values(r, 0.0, c.opt.h_end_min, c.opt.h_end_max, c.opt.mach_end_min);
    std::printf(
        "  tol %-6g %s t = %.3f s, H = %.3f km, Mach %.4f, Q = %.6e J/m^2; q_c %.2f kW/m^2, n_g %.4f, q_bar "
        "%.2f Pa; %zu reversals, %zu violations\n",
        tol, r.outcome.c_str(), r.t, r.H / 1e3, r.mach, r.state[6], r.q_c.value / 1e3, r.n_g.value, r.q_bar.value,
        r.reversals.size(), r.violations.size());
    checks.push_back({{"tol", tol},
                      {"outcome", r.outcome},
                      {"t", r.t},
                      {"H", r.H},
                      {"mach", r.mach},
                      {"Q", r.state[6]},
                      {"max_q_c", r.q_c.value},
                      {"max_n_g", r.n_g.value},
                      {"max_q_bar", r.q_bar.value},
                      {"violations", r.violations.size()},
                      {"limit_slack", {-cv[0], -cv[1], -cv[2]}}});
  }
  std::printf("  model defaults (models/horus/guidance.ode, radians):\n");
  const auto ode = [](const char* name, const std::array<double, 6>& v) {
    std::printf("    param %s[6] = [", name);
    for (std::size_t i = 0; i < 6; ++i) std::printf("%s%.4f * pi / 180", i ? ", " : "", v[i]);
    std::printf("]\n");
  };
  ode("alpha_nodes", shipped.alpha_deg);
  ode("sigma_nodes", shipped.sigma_deg);
  if (!c.json.empty()) {
    nlohmann::ordered_json j;
    j["algorithm"] = c.opt.algorithm;
    j["tol"] = c.opt.tol;
    j["margin"] = c.opt.margin;
    j["evaluations"] = res.evals;
    if (c.gradient) {
      j["prephase_evaluations"] = res.prephase_evals;
      j["gradient_evaluations"] = res.evals - res.prephase_evals;
      j["gradient_runs"] = res.gradient_runs;
    }
    j["seconds"] = seconds;
    j["gradient"] = c.gradient;
    j["stop_reason"] = res.stop_reason;
    j["feasible"] = res.feasible;
    j["alpha_nodes_deg"] = shipped.alpha_deg;
    j["sigma_nodes_deg"] = shipped.sigma_deg;
    j["Q"] = res.flight.state[6];
    j["checks"] = checks;
    std::ofstream out(c.json);
    if (!out) throw std::runtime_error("cannot write '" + c.json + "'");
    out << j.dump(2) << '\n';
  }
  if (!res.feasible) throw ExitStatus{4};
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("optimize", "find the control profile of least heat load to TAEM within the constraints");
  auto c = std::make_shared<OptimizeCli>();
  cmd->add_option("--tol", c->opt.tol, "integration tolerance of the evaluations")
      ->check(cli_checks::tolerance())
      ->capture_default_str();
  cmd->add_option("--margin", c->opt.margin, "relative margin on q_c, n_g, q_bar (and Mach at taem)")
      ->check(cli_checks::non_negative())
      ->capture_default_str();
  cmd->add_option("--algorithm", c->opt.algorithm,
                  "cobyla (constraints) or sbplx / neldermead (penalty); with --gradient slsqp (default) or mma")
      ->check(CLI::IsMember({"cobyla", "sbplx", "neldermead", "slsqp", "mma"}))
      ->capture_default_str();
  cmd->add_option("--h-end-min", c->opt.h_end_min, "lowest altitude at the end [m]")
      ->check(cli_checks::finite())
      ->capture_default_str();
  cmd->add_option("--h-end-max", c->opt.h_end_max, "highest altitude at the end [m]")
      ->check(cli_checks::finite())
      ->capture_default_str();
  cmd->add_option("--mach-end-min", c->opt.mach_end_min, "least Mach number at taem (0: 2.5 (1 + margin))")
      ->check(cli_checks::non_negative())
      ->capture_default_str();
  cmd->add_option("--max-evals", c->opt.max_evals, "evaluation limit")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->add_option("--xtol", c->opt.xtol_rel, "relative step tolerance (scaled variables)")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->add_option("--step", c->opt.initial_step, "initial step (scaled variables, 1 = full range)")
      ->check(cli_checks::positive())
      ->capture_default_str();
  add_profile_options(*cmd, c->profile, c->alpha, c->sigma, "start");
  cmd->add_option("--backend", c->backend, "cpp, jit or interp")
      ->check(CLI::IsMember({"cpp", "jit", "interp"}))
      ->capture_default_str();
  add_wind_options(*cmd, c->wind);
  cmd->add_option("--models", c->models_dir, "folder with horus.ode, horus_wind.ode and data/");
  cmd->add_option("--json", c->json, "write the result as JSON to this file");
  cmd->add_flag("--verbose", c->verbose, "progress every 50 evaluations (--gradient: every one) on stderr");
  cmd->add_flag("--gradient", c->gradient,
                "gradient-based (SLSQP or MMA) on the exact derivatives with respect to the nodes");
  cmd->add_option("--prephase", c->opt.prephase_evals,
                  "--gradient: COBYLA flights first, the gradient run starting from their best (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--restarts", c->opt.restarts,
                  "--gradient: restarts from the best point while they lower Q (fresh quasi-Newton matrix)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->callback([c] { run_optimize(*c); });
}

}  // namespace taylorc::reentry
