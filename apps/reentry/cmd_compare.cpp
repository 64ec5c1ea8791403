// reentry compare: TSI against RKF5(6) with and without G-stop, and all
// three against the high-precision reference (compare.hpp): the paper's
// Tables 3-4 and Fig. 4.
#include <iostream>

#include "apps/common/number_checks.hpp"
#include "apps/reentry/commands.hpp"
#include "apps/reentry/compare.hpp"
#include "apps/reentry/csv.hpp"

namespace taylorc::reentry {

namespace {

struct CompareOptions {
  std::string backend = "cpp";
  std::string seeds = "1,2,3,4";
  WindChoice wind;  // statistics and correlation (the seeds come from --seeds)
  std::string profile = "reference", alpha, sigma;
  double tol = 1e-14, figure_tol = 1e-15, figure_dt = 2.0;
  std::string csv;
  bool json = false;
  bool no_figure = false;
  std::string reference = "long-double";
  double reference_tol = 0.0;
  std::string models_dir;
};

std::string marks_path(const std::string& csv) {
  const std::size_t dot = csv.rfind('.');
  const std::size_t slash = csv.rfind('/');
  const std::string stem =
      dot != std::string::npos && (slash == std::string::npos || dot > slash) ? csv.substr(0, dot) : csv;
  return stem + "_marks.csv";
}

void run(const CompareOptions& o) {
  const Backend backend = parse_backend(o.backend);
  CompareSpec spec;
  spec.tol = o.tol;
  spec.figure_tol = o.figure_tol;
  spec.figure_dt = o.figure_dt;
  spec.figure = !o.no_figure;
  if (o.figure_dt <= 0.0) throw std::invalid_argument("--figure-dt must be positive");
  if (o.no_figure && !o.csv.empty()) throw std::invalid_argument("--csv writes the Fig. 4 rows: not with --no-figure");
  if (o.reference == "none") spec.reference = std::nullopt;
  else spec.reference = parse_precision(o.reference);
  spec.reference_tol = o.reference_tol;
  if (spec.reference) check_reference_tol(*spec.reference, spec.reference_tol);
  std::string cur;
  std::vector<std::uint64_t> seeds;
  for (std::size_t i = 0; i <= o.seeds.size(); ++i) {
    if (i == o.seeds.size() || o.seeds[i] == ',') {
      if (!cur.empty()) {
        double v = 0;
        if (!parse_number(cur, v) || v < 0 || v != static_cast<double>(static_cast<std::uint64_t>(v)))
          throw std::invalid_argument("--seeds: '" + cur + "' is not a seed (a non-negative integer)");
        seeds.push_back(static_cast<std::uint64_t>(v));
      }
      cur.clear();
    } else {
      cur += o.seeds[i];
    }
  }
  for (std::uint64_t s : seeds) {
    WindChoice w = o.wind;
    w.seed = s;
    spec.winds.emplace_back(s, *load_wind(w, o.models_dir));
  }

  KernelRequest req;
  req.backend = backend;
  req.models_dir = o.models_dir;
  req.order = 0;
  const Simulator plain(load_horus_kernel(req).kernel);
  std::unique_ptr<Simulator> wind;
  if (!spec.winds.empty()) {
    req.wind = true;
    wind = std::make_unique<Simulator>(load_horus_kernel(req).kernel);
  }
  spec.profile = choose_profile(plain, o.profile, o.alpha, o.sigma);
  const std::size_t n = spec.winds.size() + 1;
  std::cerr << "reentry compare: " << n << (n == 1 ? " trajectory" : " trajectories")
            << " x (TSI, RKF5(6), RKF5(6) G-stop" << (spec.reference ? ", reference" : "") << ") at eps " << spec.tol
            << (spec.figure ? ", then the Fig. 4 flights" : "") << " ...\n";
  const CompareResult r = run_compare(plain, wind.get(), spec);
  if (r.figure && !o.csv.empty()) write_figure_csv(*r.figure, o.csv, marks_path(o.csv));
  if (o.json) std::cout << compare_json(r, spec).dump(2) << '\n';
  else std::cout << compare_tables_text(r, spec);
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "compare", "TSI vs RKF5(6) with and without G-stop and vs a high-precision reference (paper Tables 3-4, Fig. 4)");
  auto o = std::make_shared<CompareOptions>();
  cmd->add_option("--backend", o->backend, "kernel of the double-precision flights: cpp, jit or interp")
      ->check(CLI::IsMember({"cpp", "jit", "interp"}))
      ->capture_default_str();
  cmd->add_option("--seeds", o->seeds,
                  "wind profiles (comma-separated seeds) of the Table 3/4 trajectories; '' for none")
      ->capture_default_str();
  cmd->add_option("--wind-stats", o->wind.stats_file,
                  "wind statistics (default: <models>/data/wind_statistics_summary.csv)");
  cmd->add_option("--wind-corr-km", o->wind.correlation_km, "vertical correlation length of the perturbations [km]")
      ->check(cli_checks::positive())
      ->capture_default_str();
  add_profile_options(*cmd, o->profile, o->alpha, o->sigma, "control profile");
  cmd->add_option("--tol", o->tol, "tolerance of the final-condition tables")
      ->check(cli_checks::tolerance())
      ->capture_default_str();
  cmd->add_option("--figure-tol", o->figure_tol, "tolerance of the Fig. 4 flights")
      ->check(cli_checks::tolerance())
      ->capture_default_str();
  cmd->add_option("--figure-dt", o->figure_dt, "time step of the Fig. 4 grid [s]")
      ->check(cli_checks::positive())
      ->capture_default_str();
  cmd->add_flag("--no-figure", o->no_figure, "skip the Fig. 4 flights");
  cmd->add_option("--csv", o->csv,
                  "write the Fig. 4 differences to this CSV (and the discontinuities to <stem>_marks.csv)");
  cmd->add_flag("--json", o->json, "print the tables as JSON");
  cmd->add_option("--reference", o->reference, "high-precision reference: long-double, float128 or none")
      ->check(CLI::IsMember({"long-double", "float128", "none"}))
      ->capture_default_str();
  cmd->add_option("--reference-tol", o->reference_tol, "its tolerance (0: 1e-18 long double, 1e-28 float128)")
      ->check(cli_checks::non_negative())
      ->capture_default_str();
  cmd->add_option("--models", o->models_dir, "folder with the model files and data/");
  cmd->callback([o] { run(*o); });
}

}  // namespace taylorc::reentry
