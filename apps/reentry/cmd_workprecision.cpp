// reentry workprecision: error against the high-precision reference versus
// CPU time per trajectory (workprecision.hpp), JSON and a log-log PNG
// (scripts/plot_workprecision.py, matplotlib).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "apps/reentry/commands.hpp"
#include "apps/reentry/csv.hpp"
#include "apps/reentry/option_checks.hpp"
#include "apps/reentry/workprecision.hpp"

#ifndef TAYLORC_SCRIPTS_DIR
#define TAYLORC_SCRIPTS_DIR "scripts"
#endif

namespace taylorc::reentry {

namespace {

struct WorkPrecisionArgs {
  CampaignOptions draw;
  std::string controls = "dispersed";
  std::string tols = "1e-5,1e-6,1e-7,1e-8,1e-10,1e-12,1e-14";
  std::string methods = "tsi-cpp,tsi-jit,rkf56,rkf56-gstop,dopri5,rkf78";
  int threads = 0;
  std::string json, png;
};

// The script beside the sources ($TAYLORC_SCRIPTS_DIR overrides).
std::string script_path(const std::string& name) {
  const char* dir = std::getenv("TAYLORC_SCRIPTS_DIR");
  return std::string(dir && *dir ? dir : TAYLORC_SCRIPTS_DIR) + "/" + name;
}

void workprecision(const WorkPrecisionArgs& a) {
  WorkPrecisionOptions o;
  o.draw = a.draw;
  o.draw.controls = parse_control_draw(a.controls);
  require_at_least("--threads", a.threads, 0);
  o.threads = a.threads;
  o.tols = parse_positive_list("--tols", a.tols);
  o.methods = split_commas(a.methods);
  check_campaign_options(o.draw);
  const WorkPrecisionResult r = compute_workprecision(o);
  const nlohmann::ordered_json j = workprecision_json(o, r);
  std::string json_path = a.json;
  if (json_path.empty() && !a.png.empty()) json_path = a.png + ".json";
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << j.dump(2) << '\n';
    if (!out) throw std::runtime_error("cannot write '" + json_path + "'");
  }
  std::printf("%-12s %8s %12s %12s %12s %s\n", "method", "tol", "cpu_us", "err_median", "err_max", "mismatched");
  for (const WorkPrecisionPoint& p : r.points)
    std::printf("%-12s %8.0e %12.1f %12.3e %12.3e %lld\n", p.method.c_str(), p.tol, p.cpu_us, p.error_median,
                p.error_max, static_cast<long long>(p.mismatched));
  if (!a.png.empty()) {
    const std::string cmd =
        "python3 '" + script_path("plot_workprecision.py") + "' --json '" + json_path + "' --out '" + a.png + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("the plot failed: " + cmd);
  }
}

}  // namespace

void add_workprecision_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("workprecision",
                                 "final-state error against the high-precision reference vs CPU time per trajectory");
  auto a = std::make_shared<WorkPrecisionArgs>();
  a->draw.n = 50;
  cmd->add_option("--n", a->draw.n, "random trajectories")->capture_default_str();
  cmd->add_flag("--wind", a->draw.wind, "each trajectory through its own random wind profile");
  add_campaign_draw_options(*cmd, a->draw, a->controls);
  cmd->add_option("--tols", a->tols, "tolerances")->capture_default_str();
  cmd->add_option("--methods", a->methods, "tsi-cpp, tsi-jit, rkf56, rkf56-gstop, dopri5, rkf78")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "threads (0: all cores)")->capture_default_str();
  cmd->add_option("--json", a->json, "write the points as JSON");
  cmd->add_option("--png", a->png, "write the log-log diagram (python3 + matplotlib)");
  cmd->callback([a] { workprecision(*a); });
}

}  // namespace taylorc::reentry
