// reentry montecarlo: a campaign of random flights on every core
// (campaign.hpp: what trajectory i is; campaign_runner.hpp: the threads;
// campaign_writer.hpp: the file in index order; campaign_summary.hpp).
#include <chrono>
#include <fstream>
#include <iostream>

#include "apps/reentry/campaign_runner.hpp"
#include "apps/reentry/campaign_summary.hpp"
#include "apps/reentry/campaign_writer.hpp"
#include "apps/reentry/commands.hpp"
#include "apps/reentry/interrupt.hpp"
#include "apps/reentry/option_checks.hpp"
#include "apps/reentry/progress.hpp"

namespace taylorc::reentry {

namespace {

struct MonteCarloArgs {
  CampaignOptions campaign;
  bool wind = false, no_wind = false;
  std::string controls = "dispersed", integrator = "tsi", backend = "jit";
  int threads = 0;
  std::int64_t chunk = 0;
  std::string out, summary, progress = "auto";
};

CampaignOptions campaign_options(const MonteCarloArgs& a) {
  if (a.wind && a.no_wind) throw std::invalid_argument("--wind and --no-wind exclude each other");
  CampaignOptions o = a.campaign;
  o.wind = a.wind;
  o.controls = parse_control_draw(a.controls);
  o.integrator = parse_integrator(a.integrator);
  o.backend = parse_backend(a.backend);
  check_campaign_options(o);
  return o;
}

int montecarlo(const MonteCarloArgs& a) {
  const CampaignOptions o = campaign_options(a);
  require_at_least("--threads", a.threads, 0);
  require_at_least("--chunk", static_cast<double>(a.chunk), 0);
  const ProgressMode progress_mode = parse_progress_mode(a.progress);
  const auto wall0 = std::chrono::steady_clock::now();

  const Campaign campaign(o);
  RunInfo run;
  run.threads = resolve_threads(a.threads);
  OrderedRowWriter writer(a.out, 0, false, 0);
  ProgressBar bar(progress_mode, o.n, "montecarlo");
  {
    const InterruptGuard guard;
    ChunkQueue queue(0, o.n, a.chunk > 0 ? a.chunk : default_chunk_size(o.n, run.threads));
    fly_chunks(
        campaign, queue, run.threads,
        [&](const Chunk& c, std::vector<CampaignRow>&& rows) {
          writer.put(c.first, std::move(rows));
          bar.update(writer.next_index());
        },
        &InterruptGuard::flag());
    run.interrupted = InterruptGuard::requested() && writer.next_index() < o.n;
  }
  writer.finish();
  bar.finish();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  if (!a.summary.empty()) {
    std::ofstream s(a.summary);
    s << campaign_summary(o, writer.rows(), run).dump(2) << '\n';
    if (!s) throw std::runtime_error("cannot write '" + a.summary + "'");
  }
  std::cout << "montecarlo: " << campaign_one_line(writer.rows(), run) << '\n';
  return run.interrupted ? 130 : 0;
}

}  // namespace

void add_campaign_draw_options(CLI::App& cmd, CampaignOptions& c, std::string& controls) {
  cmd.add_option("--seed", c.seed, "campaign seed S: trajectory i draws from the stream of (S, i) only")
      ->capture_default_str();
  cmd.add_option("--controls", controls,
                 "dispersed (the reference profile's nodes +- the spreads) or uniform (each node over its box)")
      ->capture_default_str();
  cmd.add_option("--alpha-spread", c.alpha_spread_deg, "dispersed: +- range of the alpha nodes [deg]")
      ->capture_default_str();
  cmd.add_option("--sigma-spread", c.sigma_spread_deg, "dispersed: +- range of the sigma nodes [deg]")
      ->capture_default_str();
  cmd.add_option("--models", c.models_dir, "folder with the model files and data/");
  cmd.add_option("--t-max", c.t_max, "safety bound on the flight time [s]")->capture_default_str();
}

void add_montecarlo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("montecarlo", "a campaign of random flights on every core: CSV rows and a summary");
  auto a = std::make_shared<MonteCarloArgs>();
  cmd->add_option("--n", a->campaign.n, "number of trajectories")->required();
  cmd->add_flag("--wind", a->wind, "each trajectory through its own random wind profile (horus_wind.ode)");
  cmd->add_flag("--no-wind", a->no_wind, "no wind (the default)");
  add_campaign_draw_options(*cmd, a->campaign, a->controls);
  cmd->add_option("--tol", a->campaign.tol, "relative = absolute tolerance")->capture_default_str();
  cmd->add_option("--order", a->campaign.order, "Taylor order (0: automatic)")->capture_default_str();
  cmd->add_option("--integrator", a->integrator, "tsi, rkf56, rkf56-gstop, dopri5 or rkf78")->capture_default_str();
  cmd->add_option("--backend", a->backend, "cpp (build-time C++) or jit (LLVM)")->capture_default_str();
  cmd->add_flag("--cartesian", a->campaign.cartesian, "fly horus_cartesian.ode (no wind)");
  cmd->add_option("--jit-shape", a->campaign.jit_shape, "JIT code shape: auto, unrolled or compact (same results)")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "threads (0: all cores)")->capture_default_str();
  cmd->add_option("--chunk", a->chunk, "trajectories per chunk handed to a thread (0: automatic)");
  cmd->add_option("--out", a->out, "CSV, one row per trajectory in index order (docs/reentry.md)");
  cmd->add_option("--summary", a->summary, "summary JSON: counts, statistics, percentiles, times");
  cmd->add_option("--progress", a->progress, "progress bar on stderr: auto (when a terminal), on or off")
      ->capture_default_str();
  cmd->callback([a] {
    const int rc = montecarlo(*a);
    if (rc != 0) throw ExitStatus{rc};
  });
}

}  // namespace taylorc::reentry
