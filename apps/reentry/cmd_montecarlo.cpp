// reentry montecarlo: a campaign of random flights on every core and, under
// mpirun, on every rank (campaign.hpp: what trajectory i is;
// campaign_runner.hpp: the threads; campaign_mpi.hpp: the ranks;
// campaign_writer.hpp: the file in index order, the checkpoint;
// campaign_manifest.hpp: what --resume checks; campaign_summary.hpp).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "apps/reentry/campaign_csv.hpp"
#include "apps/reentry/campaign_manifest.hpp"
#include "apps/reentry/campaign_mpi.hpp"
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
  bool wind = false, no_wind = false, resume = false;
  std::string controls = "dispersed", integrator = "tsi", backend = "jit", batch = "auto";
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
  o.batch = parse_batch_option(a.batch);
  check_campaign_options(o);
  return o;
}

// Where the run starts: the rows already in --out (--resume) and the
// bytes of them; the manifest written.
struct Checkpoint {
  std::vector<CampaignRow> rows;
  std::size_t valid_bytes = 0;
  bool resume = false;
};

Checkpoint open_checkpoint(const CampaignOptions& o, const MonteCarloArgs& a) {
  Checkpoint cp;
  if (a.out.empty()) {
    if (a.resume) throw std::invalid_argument("--resume needs --out (the file to complete)");
    return cp;
  }
  const CampaignManifest here = make_manifest(o);
  const std::string mpath = manifest_path(a.out);
  if (a.resume && std::filesystem::exists(a.out)) {
    const std::optional<CampaignManifest> there = read_manifest(mpath);
    if (!there) throw std::invalid_argument("--resume: '" + mpath + "' is missing: not a campaign to resume");
    check_same_campaign(here, *there, a.out);
    CampaignFile f = read_campaign_csv(a.out);
    for (std::size_t i = 0; i < f.rows.size(); ++i)
      if (f.rows[i].index != static_cast<std::int64_t>(i) || f.rows[i].index >= o.n)
        throw std::invalid_argument("--resume: '" + a.out + "' row " + std::to_string(i + 2) + " has index " +
                                    std::to_string(f.rows[i].index) + " (expected the indices 0, 1, ... in order)");
    cp.rows = std::move(f.rows);
    cp.valid_bytes = f.valid_bytes;
    cp.resume = true;
    return cp;
  }
  write_manifest(here, mpath);
  return cp;
}

int montecarlo(const MonteCarloArgs& a) {
  const MpiSession mpi;
  const bool root = mpi.rank() == 0;
  try {
    const CampaignOptions o = campaign_options(a);
    require_at_least("--threads", a.threads, 0);
    require_at_least("--chunk", static_cast<double>(a.chunk), 0);
    const ProgressMode progress_mode = parse_progress_mode(a.progress);
    const auto wall0 = std::chrono::steady_clock::now();

    // Rank 0 alone reads and writes the files.
    Checkpoint cp = root ? open_checkpoint(o, a) : Checkpoint{};
    const Campaign campaign(o);
    RunInfo run;
    run.ranks = mpi.size();
    run.batch = campaign.batch_width();
    run.threads = resolve_threads(a.threads);
    run.resumed_rows = static_cast<std::int64_t>(cp.rows.size());
    const auto begin = static_cast<std::int64_t>(cp.rows.size());
    OrderedRowWriter writer(root ? a.out : std::string(), begin, cp.resume, cp.valid_bytes);
    ProgressBar bar(root ? progress_mode : ProgressMode::off, o.n, "montecarlo");
    {
      const InterruptGuard guard;
      const std::int64_t workers = static_cast<std::int64_t>(run.threads) * mpi.size();
      ChunkQueue queue(
          begin, o.n,
          a.chunk > 0 ? a.chunk : default_chunk_size(o.n, static_cast<int>(workers), campaign.batch_width()));
      run.threads_total = fly_chunks_mpi(
          mpi, campaign, queue, run.threads,
          [&](const Chunk& c, std::vector<CampaignRow>&& rows) {
            writer.put(c.first, std::move(rows));
            bar.update(writer.next_index());
          },
          &InterruptGuard::flag());
      run.interrupted = InterruptGuard::requested() && writer.next_index() < o.n;
    }
    if (!root) return 0;
    writer.finish();
    bar.finish();
    run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

    std::vector<CampaignRow> rows = std::move(cp.rows);
    rows.insert(rows.end(), writer.rows().begin(), writer.rows().end());
    if (!a.summary.empty()) {
      std::ofstream s(a.summary);
      s << campaign_summary(o, rows, run).dump(2) << '\n';
      if (!s) throw std::runtime_error("cannot write '" + a.summary + "'");
    }
    std::cout << "montecarlo: " << campaign_one_line(rows, run) << '\n';
    return run.interrupted ? 130 : 0;
  } catch (const std::exception& e) {
    if (!root) throw ExitStatus{2};  // rank 0 reports it
    // Under mpirun the session aborts the job on the way out: say why first.
    if (mpi.size() > 1) std::cerr << "reentry: error: " << e.what() << std::endl;
    throw;
  }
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
  cmd->add_option("--batch", a->batch,
                  "trajectories per kernel call, in SIMD lanes (docs/batch.md): auto (the host's widest for tsi on "
                  "jit), 1, 2, 4 or 8; same rows")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "threads (0: all cores)")->capture_default_str();
  cmd->add_option("--chunk", a->chunk, "trajectories per chunk handed to a thread (0: automatic)");
  cmd->add_option("--out", a->out, "CSV, one row per trajectory in index order (docs/reentry.md)");
  cmd->add_option("--summary", a->summary, "summary JSON: counts, statistics, percentiles, times");
  cmd->add_flag("--resume", a->resume,
                "complete the campaign in --out (killed or interrupted): fly only the missing trajectories");
  cmd->add_option("--progress", a->progress, "progress bar on stderr: auto (when a terminal), on or off")
      ->capture_default_str();
  cmd->callback([a] {
    const int rc = montecarlo(*a);
    if (rc != 0) throw ExitStatus{rc};
  });
}

}  // namespace taylorc::reentry
