// reentry bench: time per reference trajectory (no wind, wind) for the
// cpp and jit backends over a range of tolerances.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/reentry/commands.hpp"
#include "apps/reentry/csv.hpp"
#include "runtime/integrator/step_control.hpp"

namespace taylorc::reentry {

namespace {

struct BenchOptions {
  std::string backends = "cpp,jit";
  std::string tols = "1e-5,1e-6,1e-7,1e-8,1e-10,1e-12,1e-14";
  std::string winds = "none,seed";
  WindChoice wind;
  double min_time = 0.3;
  int min_runs = 5;
  std::string json;
  std::string models_dir;
  std::string jit_shape = "auto";
  std::string profile = "reference", alpha, sigma;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Median time of one flight [us], at least min_runs and min_time seconds.
double time_flights(const Simulator& sim, const FlightSpec& spec, const BenchOptions& o, FlightResult& last) {
  last = sim.fly(spec);  // warm-up
  std::vector<double> us;
  const auto begin = std::chrono::steady_clock::now();
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    last = sim.fly(spec);
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (static_cast<int>(us.size()) >= o.min_runs && std::chrono::duration<double>(t1 - begin).count() >= o.min_time)
      break;
  }
  return median(us);
}

void run_bench(const BenchOptions& o) {
  std::vector<double> tols;
  for (const auto& t : split(o.tols)) {
    double v = 0;
    if (!parse_number(t, v) || !(v > 0)) throw std::invalid_argument("--tols: '" + t + "' is not a positive number");
    tols.push_back(v);
  }
  std::vector<Backend> backends;
  for (const auto& b : split(o.backends)) backends.push_back(parse_backend(b));
  std::vector<bool> wind_cases;
  for (const auto& w : split(o.winds)) {
    if (w == "none") wind_cases.push_back(false);
    else if (w == "seed") wind_cases.push_back(true);
    else throw std::invalid_argument("--winds: '" + w + "' (none or seed)");
  }
  WindChoice wc = o.wind;
  if (!wc.any()) wc.seed = 1;
  const std::optional<WindSamples> wind = load_wind(wc, o.models_dir);

  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::printf("%-7s %-5s %-7s %5s %6s %12s %12s %10s %9s %8s %8s\n", "backend", "wind", "tol", "order", "steps",
              "us/traj", "us/traj-bare", "kernel_ms", "outcome", "H_km", "Mach");
  for (const Backend b : backends)
    for (const bool with_wind : wind_cases)
      for (const double tol : tols) {
        KernelRequest req;
        req.backend = b;
        req.wind = with_wind;
        req.order = automatic_order(tol);
        req.models_dir = o.models_dir;
        req.jit_shape = o.jit_shape;
        const LoadedKernel k = load_horus_kernel(req);
        const Simulator sim(k.kernel);
        FlightSpec spec;
        spec.profile = choose_profile(sim, o.profile, o.alpha, o.sigma);
        spec.tol = tol;
        if (with_wind) spec.wind = wind;
        FlightResult full, bare;
        const double us = time_flights(sim, spec, o, full);
        spec.track = false;
        const double us_bare = time_flights(sim, spec, o, bare);
        std::printf("%-7s %-5s %-7.0e %5d %6lld %12.1f %12.1f %10.1f %9s %8.3f %8.4f\n", to_string(b),
                    with_wind ? "seed" : "none", tol, full.order, static_cast<long long>(full.steps), us, us_bare,
                    k.load_ms, full.outcome.c_str(), full.H / 1000.0, full.mach);
        std::fflush(stdout);
        rows.push_back({{"backend", to_string(b)},
                        {"wind", with_wind},
                        {"tol", tol},
                        {"order", full.order},
                        {"steps", full.steps},
                        {"us_per_trajectory", us},
                        {"us_per_trajectory_bare", us_bare},
                        {"kernel_ms", k.load_ms},
                        {"kernel", k.detail},
                        {"outcome", full.outcome},
                        {"t", full.t},
                        {"H", full.H},
                        {"mach", full.mach},
                        {"Q", full.state[6]}});
      }
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    if (!out) throw std::runtime_error("cannot write '" + o.json + "'");
    out << rows.dump(2) << '\n';
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "time the reference trajectory per backend, wind case and tolerance");
  auto o = std::make_shared<BenchOptions>();
  cmd->add_option("--backends", o->backends, "comma-separated: cpp, jit, interp")->capture_default_str();
  cmd->add_option("--tols", o->tols, "comma-separated tolerances")->capture_default_str();
  cmd->add_option("--winds", o->winds, "comma-separated: none, seed (the wind profile below)")->capture_default_str();
  add_wind_options(*cmd, o->wind);
  add_profile_options(*cmd, o->profile, o->alpha, o->sigma, "control profile");
  cmd->add_option("--min-time", o->min_time, "seconds of timed flights per row, at least")->capture_default_str();
  cmd->add_option("--min-runs", o->min_runs, "timed flights per row, at least")->capture_default_str();
  cmd->add_option("--json", o->json, "also write the rows as JSON to this file");
  cmd->add_option("--jit-shape", o->jit_shape, "JIT code shape (auto: unrolled when small)")
      ->check(CLI::IsMember({"auto", "unrolled", "compact"}))
      ->capture_default_str();
  cmd->add_option("--models", o->models_dir, "folder with horus.ode, horus_wind.ode and data/");
  cmd->callback([o] { run_bench(*o); });
}

}  // namespace taylorc::reentry
