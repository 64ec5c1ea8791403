// The paper's batch experiments (experiments.md E1-E3): one set of random
// trajectories per wind case (campaign.hpp's draws, the same for every
// cell), flown with every fixed Taylor order per tolerance (Table 2: the
// optimal order and its batch time), with RKF5(6) without G-stop (Table 5:
// Cartesian and spherical states without wind, the faster of the two;
// spherical with wind) and with G-stop (Table 6), and beside them TSI with
// its automatic order and boost::odeint's dopri5 and rkf78.
// A cell's cpu_s is the CPU time of the whole batch summed over the threads
// that flew it (each flight on its thread's CPU clock), so it compares with
// the paper's single-core column whatever the thread count.
//
// The cells are interleaved: the batch is flown in chunks of trajectories,
// and each trajectory of a chunk is flown with every cell's method before
// the next one (with --batch W > 1, each Taylor cell flies the whole chunk
// in W lanes, tables_lanes.hpp), so a drift of the machine's speed (up to 1.7x between
// minutes here) falls on every cell alike, and the chunks done so far are
// always a complete, smaller set of tables (a stopped run reports them; a
// checkpoint file lets the next run go on from there).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/reentry/campaign.hpp"

namespace taylorc::reentry {

struct TablesOptions {
  CampaignOptions draw;  // n, seed, controls, spreads, models_dir, t_max
  std::vector<double> tols{1e-5, 1e-6, 1e-7, 1e-8, 1e-10, 1e-12, 1e-14};
  int order_min = 5, order_max = 25;
  std::vector<bool> winds{false, true};
  Backend backend = Backend::jit;
  // The JIT's shape for the Taylor cells (auto | unrolled | compact). An
  // unrolled kernel is compiled for one order, so auto and unrolled compile
  // one kernel per order of the sweep (auto: unrolled where its cold compile
  // fits the JIT's budget or the disk cache has it, else compact); compact
  // is one kernel for every order. The Runge-Kutta cells fly compact code.
  std::string jit_shape = "auto";
  bool extras = true;  // TSI automatic order, dopri5, rkf78
  int threads = 0;
  std::int64_t chunk = 50;  // trajectories per chunk (the unit of interleaving and of the checkpoint)
  // Trajectories per kernel call in the Taylor cells (docs/batch.md): 1 one
  // at a time, as the paper; 2, 4, 8 in the lanes of a batch kernel (jit
  // or interp); 0 the host's widest. The flights end the same either way.
  int batch = 1;
};

// One batch: N flights of one method at one tolerance.
struct BatchCell {
  double eps = 0;
  bool wind = false;
  std::string method;  // tsi, rkf56, rkf56-gstop, dopri5, rkf78
  std::string model;   // horus, horus_wind, horus_cartesian
  int order = 0;       // tsi: the fixed order, 0 automatic
  double cpu_s = 0;
  std::int64_t terminal = 0, taem = 0;  // flights that ended on a model event / at the TAEM interface
};

struct RatioRow {
  double eps = 0;
  bool wind = false;
  double rkf_cpu_s = 0, tsi_cpu_s = 0, ratio = 0;
  std::string rkf_model;                            // the faster model
  double spherical_cpu_s = 0, cartesian_cpu_s = 0;  // cartesian: 0 with wind
};

struct TablesResult {
  std::int64_t n = 0;             // trajectories per batch in these tables
  bool complete = true;           // false: stopped before options.draw.n
  int batch_width = 1;            // lanes per kernel call of the Taylor cells
  std::vector<BatchCell> sweep;   // every TSI fixed-order cell
  std::vector<BatchCell> table2;  // the fastest order per (eps, wind)
  std::vector<RatioRow> table5, table6;
  std::vector<BatchCell> extras;  // tsi automatic order, dopri5, rkf78, and the RKF cells
};

// Where compute_tables keeps the chunks it has flown (tables_checkpoint.hpp).
class TablesCheckpoint;

struct TablesRun {
  TablesCheckpoint* checkpoint = nullptr;   // null: nothing kept
  const std::atomic<bool>* stop = nullptr;  // set: finish the chunk in flight and return the chunks done
  std::function<void(int, int)> progress;   // (chunks done, chunks in all) after every chunk
};

TablesResult compute_tables(const TablesOptions& o, const TablesRun& run = {});

// {"n", "complete", "seed", "backend", "table2":[{"eps","wind","order","cpu_s"}], "table2_sweep":[...],
//  "table5":[{"eps","wind","rkf_cpu_s","tsi_cpu_s","ratio",...}], "table6":[...], "extras":[...]}
nlohmann::ordered_json tables_json(const TablesOptions& o, const TablesResult& r);
// The options a checkpoint must have been written with to be resumed.
nlohmann::ordered_json tables_identity(const TablesOptions& o);
// The tables in Markdown with the paper's numbers beside ours.
std::string tables_markdown(const TablesOptions& o, const TablesResult& r);

}  // namespace taylorc::reentry
