// reentry bench: time per reference trajectory (no wind, wind) per backend,
// integrator and tolerance, and the Runge-Kutta/TSI time ratios next to the
// paper's (experiments.md E2, E3). The Runge-Kutta integrators fly the
// spherical model and, without wind, also the Cartesian one (the paper's
// fastest for RKF there); the ratio takes the faster of the two.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/common/number_checks.hpp"
#include "apps/reentry/bench_paper.hpp"
#include "apps/reentry/commands.hpp"
#include "apps/reentry/csv.hpp"
#include "runtime/integrator/step_control.hpp"

namespace taylorc::reentry {

namespace {

struct BenchOptions {
  std::string backends = "cpp,jit";
  std::string integrators = "tsi,rkf56,rkf56-gstop";
  bool cartesian = true;  // Runge-Kutta also on horus_cartesian.ode (no wind)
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

// A kernel of the bench: a backend and, for the JIT, its code shape.
// "jit-unrolled" times the Taylor integrator only: unrolled code is compiled
// for one Taylor order, the Runge-Kutta methods evaluate order 0.
struct KernelChoice {
  std::string label;  // cpp, jit, jit-unrolled, jit-compact, interp
  Backend backend;
  std::string shape;  // JIT shape of the Taylor kernels
  bool taylor_only = false;
};

KernelChoice parse_kernel_choice(const std::string& name, const std::string& jit_shape) {
  if (name == "jit-unrolled") return {name, Backend::jit, "unrolled", true};
  if (name == "jit-compact") return {name, Backend::jit, "compact", false};
  const Backend b = parse_backend(name);  // throws for anything else
  return {name, b, b == Backend::jit ? jit_shape : "auto", false};
}

struct Row {
  std::string kernel_label;
  Backend backend;
  bool wind;
  double tol;
  Integrator integrator;
  bool cartesian;
  FlightResult full;
  double us, us_bare, kernel_ms;
  std::string kernel;
};

// One timed row: the kernel, a flight with tracking (the report's) and one
// without (the integrator alone).
Row time_row(const BenchOptions& o, const KernelChoice& kc, bool with_wind, double tol, Integrator integ,
             bool cartesian, const std::optional<WindSamples>& wind) {
  const Backend b = kc.backend;
  KernelRequest req;
  req.backend = b;
  req.wind = with_wind;
  req.cartesian = cartesian;
  req.order = integ == Integrator::tsi ? automatic_order(tol) : 0;
  req.models_dir = o.models_dir;
  req.jit_shape = integ == Integrator::tsi ? kc.shape : "auto";  // order-0 kernels: compact
  const LoadedKernel k = load_horus_kernel(req);
  const Simulator sim(k.kernel);
  FlightSpec spec;
  spec.profile = choose_profile(sim, o.profile, o.alpha, o.sigma);
  spec.tol = tol;
  spec.integrator = integ;
  if (with_wind) spec.wind = wind;
  Row row{kc.label, b, with_wind, tol, integ, cartesian, {}, 0, 0, k.load_ms, k.detail};
  FlightResult bare;
  row.us = time_flights(sim, spec, o, row.full);
  spec.track = false;
  row.us_bare = time_flights(sim, spec, o, bare);
  return row;
}

void print_ratios(const std::vector<Row>& rows) {
  // Per Taylor kernel and wind case: RK bare time / TSI bare time per
  // tolerance, each Runge-Kutta integrator on its fastest kernel and model
  // (spherical or Cartesian).
  std::printf("\nRunge-Kutta / TSI time per trajectory (integrator alone; paper's Tables 5-6 in brackets)\n");
  for (const Row& t : rows) {
    if (t.integrator != Integrator::tsi) continue;
    std::printf("%-12s %-5s %-7.0e TSI %9.1f us:", t.kernel_label.c_str(), t.wind ? "seed" : "none", t.tol, t.us_bare);
    for (Integrator integ : {Integrator::rkf56, Integrator::rkf56_gstop, Integrator::dopri5, Integrator::rkf78}) {
      const Row* best = nullptr;
      for (const Row& r : rows)
        if (r.integrator == integ && r.wind == t.wind && r.tol == t.tol && (!best || r.us_bare < best->us_bare))
          best = &r;
      if (!best) continue;
      std::printf("  %s%s %.2f", to_string(integ), best->cartesian ? "(cart)" : "", best->us_bare / t.us_bare);
      if (best->backend != t.backend) std::printf(" (%s)", best->kernel_label.c_str());
      if (integ == Integrator::rkf56 || integ == Integrator::rkf56_gstop) {
        const auto p = paper_ratio(t.tol, integ == Integrator::rkf56_gstop, t.wind);
        if (p) std::printf(" [%.2f]", *p);
      }
    }
    std::printf("\n");
  }
}

void run_bench(const BenchOptions& o) {
  std::vector<double> tols;
  for (const auto& t : split(o.tols)) {
    double v = 0;
    if (std::string why = cli_checks::tolerance_problem(t); !why.empty()) throw std::invalid_argument("--tols: " + why);
    parse_number(t, v);
    tols.push_back(v);
  }
  std::vector<KernelChoice> kernels;
  for (const auto& b : split(o.backends)) kernels.push_back(parse_kernel_choice(b, o.jit_shape));
  std::vector<Integrator> integrators;
  for (const auto& i : split(o.integrators)) integrators.push_back(parse_integrator(i));
  std::vector<bool> wind_cases;
  for (const auto& w : split(o.winds)) {
    if (w == "none") wind_cases.push_back(false);
    else if (w == "seed") wind_cases.push_back(true);
    else throw std::invalid_argument("--winds: '" + w + "' (none or seed)");
  }
  WindChoice wc = o.wind;
  if (!wc.any()) wc.seed = 1;
  const std::optional<WindSamples> wind = load_wind(wc, o.models_dir);

  std::vector<Row> rows;
  std::printf("%-12s %-5s %-7s %-16s %5s %6s %12s %12s %10s %9s %8s %8s\n", "backend", "wind", "tol", "integrator",
              "order", "steps", "us/traj", "us/traj-bare", "kernel_ms", "outcome", "H_km", "Mach");
  for (const KernelChoice& kc : kernels)
    for (const bool with_wind : wind_cases)
      for (const double tol : tols)
        for (const Integrator integ : integrators)
          for (const bool cart : {false, true}) {
            if (cart && (integ == Integrator::tsi || with_wind || !o.cartesian)) continue;
            if (integ != Integrator::tsi && kc.taylor_only) continue;
            rows.push_back(time_row(o, kc, with_wind, tol, integ, cart, wind));
            const Row& r = rows.back();
            const std::string name = std::string(to_string(integ)) + (cart ? "(cart)" : "");
            std::printf("%-12s %-5s %-7.0e %-16s %5d %6lld %12.1f %12.1f %10.1f %9s %8.3f %8.4f\n", kc.label.c_str(),
                        with_wind ? "seed" : "none", tol, name.c_str(), r.full.order,
                        static_cast<long long>(r.full.steps), r.us, r.us_bare, r.kernel_ms, r.full.outcome.c_str(),
                        r.full.H / 1000.0, r.full.mach);
            std::fflush(stdout);
          }
  print_ratios(rows);

  if (!o.json.empty()) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const Row& r : rows)
      out.push_back({{"backend", r.kernel_label},
                     {"wind", r.wind},
                     {"tol", r.tol},
                     {"integrator", to_string(r.integrator)},
                     {"model", r.wind        ? "horus_wind"
                               : r.cartesian ? "horus_cartesian"
                                             : "horus"},
                     {"order", r.full.order},
                     {"steps", r.full.steps},
                     {"rejected_steps", r.full.rejected_steps},
                     {"rhs_calls", r.full.rhs_calls},
                     {"us_per_trajectory", r.us},
                     {"us_per_trajectory_bare", r.us_bare},
                     {"kernel_ms", r.kernel_ms},
                     {"kernel", r.kernel},
                     {"outcome", r.full.outcome},
                     {"t", r.full.t},
                     {"H", r.full.H},
                     {"mach", r.full.mach},
                     {"Q", r.full.state[6]}});
    std::ofstream f(o.json);
    if (!f) throw std::runtime_error("cannot write '" + o.json + "'");
    f << out.dump(2) << '\n';
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bench", "time the reference trajectory per backend, integrator, wind case and tolerance (RK/TSI ratios)");
  auto o = std::make_shared<BenchOptions>();
  cmd->add_option("--backends", o->backends,
                  "comma-separated: cpp, jit (its shape: --jit-shape), jit-unrolled, jit-compact, interp; "
                  "jit-unrolled times TSI only")
      ->capture_default_str();
  cmd->add_option("--integrators", o->integrators, "comma-separated: tsi, rkf56, rkf56-gstop, dopri5, rkf78")
      ->capture_default_str();
  cmd->add_flag("--cartesian,!--no-cartesian", o->cartesian,
                "also fly the Runge-Kutta integrators on horus_cartesian.ode without wind (default: yes)");
  cmd->add_option("--tols", o->tols, "comma-separated tolerances")->capture_default_str();
  cmd->add_option("--winds", o->winds, "comma-separated: none, seed (the wind profile below)")->capture_default_str();
  add_wind_options(*cmd, o->wind);
  add_profile_options(*cmd, o->profile, o->alpha, o->sigma, "control profile");
  cmd->add_option("--min-time", o->min_time, "seconds of timed flights per row, at least")
      ->check(cli_checks::non_negative())
      ->capture_default_str();
  cmd->add_option("--min-runs", o->min_runs, "timed flights per row, at least")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->add_option("--json", o->json, "also write the rows as JSON to this file");
  cmd->add_option("--jit-shape", o->jit_shape,
                  "JIT code shape of the Taylor kernels (auto: unrolled when its cold compile fits a 1 s budget or it "
                  "is in the disk cache)")
      ->check(CLI::IsMember({"auto", "unrolled", "compact"}))
      ->capture_default_str();
  cmd->add_option("--models", o->models_dir, "folder with horus.ode, horus_wind.ode and data/");
  cmd->callback([o] { run_bench(*o); });
}

}  // namespace taylorc::reentry
