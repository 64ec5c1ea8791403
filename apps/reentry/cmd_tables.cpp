// reentry tables: the paper's Tables 2, 5 and 6 from batches of random
// trajectories (tables.hpp), as JSON and Markdown.
#include <fstream>
#include <iostream>
#include <optional>

#include "apps/reentry/commands.hpp"
#include "apps/reentry/csv.hpp"
#include "apps/reentry/interrupt.hpp"
#include "apps/reentry/option_checks.hpp"
#include "apps/reentry/progress.hpp"
#include "apps/reentry/tables.hpp"
#include "apps/reentry/tables_checkpoint.hpp"

namespace taylorc::reentry {

namespace {

struct TablesArgs {
  CampaignOptions draw;
  std::string controls = "dispersed", backend = "jit";
  std::string tols = "1e-5,1e-6,1e-7,1e-8,1e-10,1e-12,1e-14", orders = "5-25", winds = "none,random";
  bool no_extras = false, resume = false, no_flights = false;
  int threads = 0;
  std::string batch = "1", jit_shape = "auto";
  std::int64_t chunk = 50;
  std::string json, markdown, checkpoint, progress = "auto";
};

TablesOptions tables_options(const TablesArgs& a) {
  TablesOptions o;
  o.draw = a.draw;
  o.draw.controls = parse_control_draw(a.controls);
  o.backend = parse_backend(a.backend);
  o.threads = a.threads;
  o.extras = !a.no_extras;
  o.chunk = a.chunk;
  o.batch = parse_batch_option(a.batch);
  o.jit_shape = a.jit_shape;
  require_at_least("--threads", a.threads, 0);
  require_at_least("--chunk", static_cast<double>(a.chunk), 1);
  if (a.resume && a.checkpoint.empty()) throw std::invalid_argument("--resume needs --checkpoint FILE");
  if (a.no_flights && !a.resume) throw std::invalid_argument("--no-flights needs --checkpoint FILE --resume");
  o.tols = parse_positive_list("--tols", a.tols);
  const auto dash = a.orders.find('-');
  double lo = 0, hi = 0;
  if (!parse_number(a.orders.substr(0, dash), lo) ||
      !parse_number(dash == std::string::npos ? a.orders : a.orders.substr(dash + 1), hi) ||
      lo != static_cast<int>(lo) || hi != static_cast<int>(hi) || lo < 1 || hi < lo || hi > 60)
    throw std::invalid_argument("--orders: '" + a.orders + "' (a range lo-hi, 1 <= lo <= hi <= 60, e.g. 5-25)");
  o.order_min = static_cast<int>(lo);
  o.order_max = static_cast<int>(hi);
  o.winds.clear();
  for (const std::string& w : split_commas(a.winds)) {
    if (w == "none") o.winds.push_back(false);
    else if (w == "random") o.winds.push_back(true);
    else throw std::invalid_argument("--winds: '" + w + "' (none, random)");
  }
  return o;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace

void add_tables_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("tables", "the paper's Tables 2, 5 and 6 from batches of random trajectories");
  auto a = std::make_shared<TablesArgs>();
  a->draw.n = 5000;
  cmd->add_option("--n", a->draw.n, "trajectories per batch (the paper: 5000)")->capture_default_str();
  add_campaign_draw_options(*cmd, a->draw, a->controls);
  cmd->add_option("--tols", a->tols, "tolerances")->capture_default_str();
  cmd->add_option("--orders", a->orders, "fixed Taylor orders of Table 2, lo-hi")->capture_default_str();
  cmd->add_option("--winds", a->winds, "none, random (one random wind profile per trajectory)")->capture_default_str();
  cmd->add_option("--backend", a->backend, "jit (the LLVM JIT, compiled at run time) or cpp (the generated C++)")
      ->capture_default_str();
  cmd->add_option("--jit-shape", a->jit_shape,
                  "JIT code shape of the Taylor cells: auto (one kernel per order, unrolled where its compile "
                  "fits the JIT's budget), unrolled or compact (one kernel for every order); same flights")
      ->capture_default_str();
  cmd->add_flag("--no-extras", a->no_extras, "skip TSI with automatic order, dopri5 and rkf78");
  cmd->add_option("--threads", a->threads, "threads (0: all cores); cpu_s is summed over them")->capture_default_str();
  cmd->add_option("--batch", a->batch,
                  "trajectories per kernel call in the Taylor cells: 1 (one at a time, as the paper), 2, 4, 8 "
                  "(the lanes of a batch kernel: jit) or auto (the host's widest)")
      ->capture_default_str();
  cmd->add_option("--chunk", a->chunk,
                  "trajectories per chunk: each is flown with every cell before the next (interleaving)")
      ->capture_default_str();
  cmd->add_option("--checkpoint", a->checkpoint, "keep every chunk flown in FILE (JSON lines)");
  cmd->add_flag("--resume", a->resume, "go on with --checkpoint FILE: fly only the chunks it lacks");
  cmd->add_flag("--no-flights", a->no_flights,
                "with --checkpoint FILE --resume: the tables of the chunks FILE holds, flying nothing");
  cmd->add_option("--json", a->json, "write the tables as JSON");
  cmd->add_option("--markdown", a->markdown, "write the tables in Markdown with the paper's numbers");
  cmd->add_option("--progress", a->progress, "auto, on or off")->capture_default_str();
  cmd->callback([a] {
    const TablesOptions o = tables_options(*a);
    const ProgressMode mode = parse_progress_mode(a->progress);
    std::optional<TablesCheckpoint> checkpoint;
    if (!a->checkpoint.empty())
      checkpoint.emplace(a->checkpoint, tables_identity(o),
                         a->no_flights ? TablesCheckpoint::Mode::read
                         : a->resume   ? TablesCheckpoint::Mode::resume
                                       : TablesCheckpoint::Mode::create);
    ProgressBar bar(mode, 0, "tables (chunks)");
    TablesResult r;
    {
      const InterruptGuard guard;
      TablesRun run;
      run.checkpoint = checkpoint ? &*checkpoint : nullptr;
      const std::atomic<bool> stop_at_once{true};
      run.stop = a->no_flights ? &stop_at_once : &InterruptGuard::flag();
      run.progress = [&](int done, int total) {
        bar.set_total(total);
        bar.update(done);
      };
      r = compute_tables(o, run);
    }
    bar.finish();
    if (!r.complete)
      std::cerr << "reentry tables: stopped; the tables are of the first " << r.n << " of " << o.draw.n
                << " trajectories" << (checkpoint ? " (--resume goes on)" : "") << '\n';
    const std::string md = tables_markdown(o, r);
    if (!a->json.empty()) write_text(a->json, tables_json(o, r).dump(2) + "\n");
    if (!a->markdown.empty()) write_text(a->markdown, md);
    if (a->json.empty() && a->markdown.empty()) std::cout << md;
    if (!r.complete && !a->no_flights) throw ExitStatus{130};
  });
}

}  // namespace taylorc::reentry
