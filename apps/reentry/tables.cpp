// reentry tables: the batches (tables.hpp). The Markdown is tables_markdown.cpp.
#include "apps/reentry/tables.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "apps/reentry/campaign_runner.hpp"
#include "apps/reentry/tables_checkpoint.hpp"
#include "apps/reentry/tables_lanes.hpp"
#include "runtime/integrator/step_control.hpp"

namespace taylorc::reentry {

namespace {

// One cell of a wind case's plan: a method at a tolerance.
struct CellPlan {
  double eps = 0;
  Integrator integrator = Integrator::tsi;
  bool cartesian = false;
  int order = 0;  // tsi: fixed order, 0 automatic
};

// Every cell of one wind case, in the order the tables are assembled from.
std::vector<CellPlan> plan_cells(const TablesOptions& o, bool wind) {
  std::vector<CellPlan> plan;
  for (double eps : o.tols) {
    for (int k = o.order_min; k <= o.order_max; ++k) plan.push_back({eps, Integrator::tsi, false, k});
    for (const Integrator rk : {Integrator::rkf56, Integrator::rkf56_gstop}) {
      plan.push_back({eps, rk, false, 0});
      if (!wind) plan.push_back({eps, rk, true, 0});
    }
    if (o.extras)
      for (const Integrator m : {Integrator::tsi, Integrator::dopri5, Integrator::rkf78})
        plan.push_back({eps, m, false, 0});
  }
  return plan;
}

// One wind case: its trajectories' draws on the spherical model (and, without
// wind, the same draws on the Cartesian one) and its cell plan.
struct WindCase {
  bool wind = false;
  std::unique_ptr<Campaign> spherical, cartesian;
  // The Taylor cells' kernels by order when the JIT's shape is not compact;
  // empty: the spherical campaign's kernel flies every order.
  std::map<int, std::unique_ptr<Simulator>> by_order;
  std::vector<CellPlan> plan;

  const Simulator& simulator(const CellPlan& c) const {
    if (c.cartesian) return cartesian->simulator();
    if (c.integrator == Integrator::tsi && !by_order.empty())
      return *by_order.at(c.order > 0 ? c.order : automatic_order(c.eps));
    return spherical->simulator();
  }
};

// The Taylor orders the plan flies (the automatic order of a cell with order 0).
std::vector<int> taylor_orders(const std::vector<CellPlan>& plan) {
  std::vector<int> orders;
  for (const CellPlan& c : plan)
    if (c.integrator == Integrator::tsi) orders.push_back(c.order > 0 ? c.order : automatic_order(c.eps));
  std::sort(orders.begin(), orders.end());
  orders.erase(std::unique(orders.begin(), orders.end()), orders.end());
  return orders;
}

// One JIT kernel per Taylor order of the plan (compiled in parallel; the
// disk cache keeps them for the next run). Not with batch lanes: the Taylor
// cells fly the batch kernel then (a cell whose batch failed, the campaign's).
void load_order_kernels(const TablesOptions& o, WindCase& wc, tbb::task_arena& arena) {
  if (o.backend != Backend::jit || o.jit_shape == "compact" || wc.spherical->batch_width() > 1) return;
  const std::vector<int> orders = taylor_orders(wc.plan);
  std::vector<std::unique_ptr<Simulator>> sims(orders.size());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, orders.size(), [&](std::size_t i) {
      KernelRequest req;
      req.backend = Backend::jit;
      req.wind = wc.wind;
      req.order = orders[i];
      req.models_dir = o.draw.models_dir;
      req.jit_shape = o.jit_shape;
      sims[i] = std::make_unique<Simulator>(load_horus_kernel(req).kernel);
    });
  });
  for (std::size_t i = 0; i < orders.size(); ++i) wc.by_order[orders[i]] = std::move(sims[i]);
}

std::unique_ptr<Campaign> make_campaign(const TablesOptions& o, bool wind, bool cartesian) {
  CampaignOptions c = o.draw;
  c.wind = wind;
  c.cartesian = cartesian;
  c.backend = o.backend;
  c.jit_shape = "compact";
  c.integrator = Integrator::tsi;
  c.order = 0;
  c.batch = cartesian ? 1 : o.batch;  // the Cartesian model flies Runge-Kutta cells only
  return std::make_unique<Campaign>(c);
}

// Flies trajectories [first, first + count) of `wc` with every cell of its
// plan, trajectory by trajectory (the interleaving of tables.hpp).
// Whether cell c of `wc` flies in the lanes of the batch kernel.
bool in_lanes(const WindCase& wc, const CellPlan& c) {
  return c.integrator == Integrator::tsi && !c.cartesian && wc.spherical->batch_width() > 1;
}

// The Taylor cells of a chunk in lanes, one cell per task: cpu, terminal
// and taem of (trajectory i, cell j) at i * cells + j, as fly_chunk's.
// Returns per cell whether it is flown (a cell whose batch threw is not:
// fly_chunk flies it one trajectory at a time).
std::vector<char> fly_lane_cells(const WindCase& wc, const std::vector<FlightSpec>& specs, std::vector<double>& cpu,
                                 std::vector<char>& terminal, std::vector<char>& taem) {
  const std::size_t cells = wc.plan.size();
  std::vector<char> flown(cells, 0);
  tbb::parallel_for(std::size_t{0}, cells, [&](std::size_t j) {
    const CellPlan& c = wc.plan[j];
    if (!in_lanes(wc, c)) return;
    LaneCellFlights f;
    try {
      f = fly_cell_in_lanes(*wc.spherical, specs, c.eps, c.order);
    } catch (const std::exception&) {
      return;
    }
    flown[j] = 1;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const std::size_t at = i * cells + j;
      cpu[at] = f.cpu_s / static_cast<double>(specs.size());  // a batch's time is shared evenly
      terminal[at] = f.terminal[i];
      taem[at] = f.taem[i];
    }
  });
  return flown;
}

ChunkSums fly_chunk(const WindCase& wc, std::int64_t first, std::int64_t count, tbb::task_arena& arena) {
  const std::size_t cells = wc.plan.size();
  std::vector<double> cpu(static_cast<std::size_t>(count) * cells, 0.0);
  std::vector<char> terminal(cpu.size(), 0), taem(cpu.size(), 0);
  arena.execute([&] {
    // The chunk's trajectories (their winds drawn once, for every cell).
    std::vector<FlightSpec> specs(static_cast<std::size_t>(count));
    tbb::parallel_for(std::int64_t{0}, count, [&](std::int64_t i) {
      FlightSpec& s = specs[static_cast<std::size_t>(i)];
      s = wc.spherical->spec(first + i);
      s.track = false;  // the integrator alone, as the paper times it
    });
    std::vector<char> in_lanes_flown(cells, 0);
    if (wc.spherical->batch_width() > 1) in_lanes_flown = fly_lane_cells(wc, specs, cpu, terminal, taem);
    tbb::parallel_for(std::int64_t{0}, count, [&](std::int64_t i) {
      FlightSpec spherical = specs[static_cast<std::size_t>(i)];
      std::optional<FlightSpec> cartesian;
      if (wc.cartesian) {
        cartesian = wc.cartesian->spec(first + i);
        cartesian->track = false;
      }
      for (std::size_t j = 0; j < cells; ++j) {
        const CellPlan& c = wc.plan[j];
        if (in_lanes_flown[j]) continue;
        FlightSpec& s = c.cartesian ? *cartesian : spherical;
        s.integrator = c.integrator;
        s.tol = c.eps;
        s.order = c.order;
        const Simulator& sim = wc.simulator(c);
        const double c0 = thread_cpu_seconds();
        FlightResult res;
        try {
          res = sim.fly(s);
        } catch (const std::exception&) {
          res.outcome = "error";
        }
        const std::size_t at = static_cast<std::size_t>(i) * cells + j;
        cpu[at] = thread_cpu_seconds() - c0;
        terminal[at] = res.terminal;
        taem[at] = res.outcome == "taem";
      }
    });
  });
  ChunkSums out;
  out.wind = wc.wind;
  out.first = first;
  out.count = count;
  out.cells.assign(cells, CellSums{});
  for (std::int64_t i = 0; i < count; ++i)  // in index order: the same sums whatever the threads
    for (std::size_t j = 0; j < cells; ++j) {
      const std::size_t at = static_cast<std::size_t>(i) * cells + j;
      out.cells[j].cpu_s += cpu[at];
      out.cells[j].terminal += terminal[at];
      out.cells[j].taem += taem[at];
    }
  return out;
}

// The trajectories 0 .. n-1 that `chunks` cover for one wind case without a gap.
std::int64_t covered(const std::vector<ChunkSums>& chunks, bool wind) {
  std::map<std::int64_t, std::int64_t> by_first;
  for (const ChunkSums& c : chunks)
    if (c.wind == wind) by_first[c.first] = c.count;
  std::int64_t n = 0;
  for (auto it = by_first.find(0); it != by_first.end(); it = by_first.find(n)) n += it->second;
  return n;
}

// The tables of one wind case from its chunks over trajectories 0 .. n-1.
void assemble(const TablesOptions& o, const WindCase& wc, const std::vector<ChunkSums>& chunks, std::int64_t n,
              TablesResult& out) {
  std::vector<BatchCell> cells(wc.plan.size());
  for (std::size_t j = 0; j < wc.plan.size(); ++j) {
    const CellPlan& p = wc.plan[j];
    cells[j].eps = p.eps;
    cells[j].wind = wc.wind;
    cells[j].method = to_string(p.integrator);
    cells[j].model = (p.cartesian ? wc.cartesian : wc.spherical)->model();
    cells[j].order = p.order;
  }
  std::vector<const ChunkSums*> used;
  for (const ChunkSums& c : chunks)
    if (c.wind == wc.wind && c.first + c.count <= n) used.push_back(&c);
  std::sort(used.begin(), used.end(), [](const ChunkSums* a, const ChunkSums* b) { return a->first < b->first; });
  for (const ChunkSums* c : used) {
    if (c->cells.size() != cells.size())
      throw std::invalid_argument("a checkpoint chunk has " + std::to_string(c->cells.size()) + " cells, expected " +
                                  std::to_string(cells.size()));
    for (std::size_t j = 0; j < cells.size(); ++j) {
      cells[j].cpu_s += c->cells[j].cpu_s;
      cells[j].terminal += c->cells[j].terminal;
      cells[j].taem += c->cells[j].taem;
    }
  }
  std::size_t j = 0;
  for (double eps : o.tols) {
    BatchCell best;
    best.cpu_s = std::numeric_limits<double>::infinity();
    for (int k = o.order_min; k <= o.order_max; ++k, ++j) {
      out.sweep.push_back(cells[j]);
      if (cells[j].cpu_s < best.cpu_s) best = cells[j];
    }
    out.table2.push_back(best);
    for (int gstop = 0; gstop < 2; ++gstop) {
      RatioRow row;
      row.eps = eps;
      row.wind = wc.wind;
      const BatchCell& s = cells[j++];
      out.extras.push_back(s);
      row.spherical_cpu_s = row.rkf_cpu_s = s.cpu_s;
      row.rkf_model = s.model;
      if (!wc.wind) {
        const BatchCell& c = cells[j++];
        out.extras.push_back(c);
        row.cartesian_cpu_s = c.cpu_s;
        if (c.cpu_s < row.rkf_cpu_s) {
          row.rkf_cpu_s = c.cpu_s;
          row.rkf_model = c.model;
        }
      }
      row.tsi_cpu_s = best.cpu_s;
      row.ratio = row.rkf_cpu_s / best.cpu_s;
      (gstop ? out.table6 : out.table5).push_back(row);
    }
    if (o.extras)
      for (int e = 0; e < 3; ++e) out.extras.push_back(cells[j++]);
  }
}

}  // namespace

nlohmann::ordered_json tables_identity(const TablesOptions& o) {
  nlohmann::ordered_json winds = nlohmann::ordered_json::array();
  for (bool w : o.winds) winds.push_back(w ? "random" : "none");
  nlohmann::ordered_json id = {{"n", o.draw.n},
                               {"seed", o.draw.seed},
                               {"controls", to_string(o.draw.controls)},
                               {"alpha_spread_deg", o.draw.alpha_spread_deg},
                               {"sigma_spread_deg", o.draw.sigma_spread_deg},
                               {"t_max", o.draw.t_max},
                               {"tols", o.tols},
                               {"orders", {o.order_min, o.order_max}},
                               {"winds", winds},
                               {"backend", to_string(o.backend)},
                               {"extras", o.extras},
                               {"chunk", o.chunk}};
  // Written only when not 1 / compact, so that checkpoints from before
  // --batch and --jit-shape resume (with --jit-shape compact).
  if (o.batch != 1) id["batch"] = o.batch;
  if (o.backend == Backend::jit && o.jit_shape != "compact") id["jit_shape"] = o.jit_shape;
  return id;
}

TablesResult compute_tables(const TablesOptions& o, const TablesRun& run) {
  check_campaign_options(o.draw);
  if (o.order_min < 1 || o.order_max < o.order_min || o.order_max > 60)
    throw std::invalid_argument("--orders: a range lo-hi with 1 <= lo <= hi <= 60");
  if (o.tols.empty() || o.winds.empty()) throw std::invalid_argument("--tols and --winds need at least one value");
  if (o.chunk < 1) throw std::invalid_argument("--chunk must be >= 1");
  if (o.jit_shape != "auto" && o.jit_shape != "unrolled" && o.jit_shape != "compact")
    throw std::invalid_argument("--jit-shape: '" + o.jit_shape + "' (auto, unrolled or compact)");
  tbb::task_arena arena(resolve_threads(o.threads));

  std::vector<WindCase> cases;
  for (bool wind : o.winds) {
    WindCase wc;
    wc.wind = wind;
    wc.spherical = make_campaign(o, wind, false);
    if (!wind) wc.cartesian = make_campaign(o, false, true);
    wc.plan = plan_cells(o, wind);
    load_order_kernels(o, wc, arena);
    cases.push_back(std::move(wc));
  }

  std::vector<ChunkSums> local;
  const auto chunks = [&]() -> const std::vector<ChunkSums>& {
    return run.checkpoint ? run.checkpoint->chunks() : local;
  };
  const auto have = [&](bool wind, std::int64_t first) {
    for (const ChunkSums& c : chunks())
      if (c.wind == wind && c.first == first) return true;
    return false;
  };
  const std::int64_t n = o.draw.n;
  const int per_case = static_cast<int>((n + o.chunk - 1) / o.chunk);
  const int total = per_case * static_cast<int>(cases.size());
  int done = 0;
  // Chunk-major, so that a stopped run has every wind case to about the same N.
  for (std::int64_t first = 0; first < n; first += o.chunk) {
    for (const WindCase& wc : cases) {
      if (!have(wc.wind, first)) {
        if (run.stop && run.stop->load()) break;
        const ChunkSums c = fly_chunk(wc, first, std::min(o.chunk, n - first), arena);
        if (run.checkpoint) run.checkpoint->append(c);
        else local.push_back(c);
      }
      ++done;
      if (run.progress) run.progress(done, total);
    }
    if (run.stop && run.stop->load()) break;
  }

  TablesResult out;
  out.n = n;
  for (const WindCase& wc : cases) out.n = std::min(out.n, covered(chunks(), wc.wind));
  out.complete = out.n == n;
  out.batch_width = cases.front().spherical->batch_width();
  for (const WindCase& wc : cases) assemble(o, wc, chunks(), out.n, out);
  return out;
}

namespace {

nlohmann::ordered_json cell_json(const BatchCell& c) {
  return {{"eps", c.eps},           {"wind", c.wind ? "random" : "none"},
          {"order", c.order},       {"cpu_s", c.cpu_s},
          {"method", c.method},     {"model", c.model},
          {"terminal", c.terminal}, {"taem", c.taem}};
}

nlohmann::ordered_json ratio_json(const RatioRow& r) {
  nlohmann::ordered_json j = {{"eps", r.eps},
                              {"wind", r.wind ? "random" : "none"},
                              {"rkf_cpu_s", r.rkf_cpu_s},
                              {"tsi_cpu_s", r.tsi_cpu_s},
                              {"ratio", r.ratio},
                              {"rkf_model", r.rkf_model},
                              {"spherical_cpu_s", r.spherical_cpu_s}};
  if (!r.wind) j["cartesian_cpu_s"] = r.cartesian_cpu_s;
  return j;
}

}  // namespace

nlohmann::ordered_json tables_json(const TablesOptions& o, const TablesResult& r) {
  nlohmann::ordered_json j;
  j["n"] = r.n;
  j["complete"] = r.complete;
  j["n_requested"] = o.draw.n;
  j["seed"] = o.draw.seed;
  j["controls"] = to_string(o.draw.controls);
  j["backend"] = to_string(o.backend);
  if (o.backend == Backend::jit) j["jit_shape"] = o.jit_shape;
  j["batch"] = r.batch_width;
  j["cpu_s"] = "CPU time of the whole batch, summed over threads (one core's time)";
  for (const auto& [key, cells] : {std::pair{"table2", &r.table2}, std::pair{"table2_sweep", &r.sweep}}) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const BatchCell& c : *cells) a.push_back(cell_json(c));
    j[key] = a;
  }
  for (const auto& [key, rows] : {std::pair{"table5", &r.table5}, std::pair{"table6", &r.table6}}) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const RatioRow& x : *rows) a.push_back(ratio_json(x));
    j[key] = a;
  }
  nlohmann::ordered_json e = nlohmann::ordered_json::array();
  for (const BatchCell& c : r.extras) e.push_back(cell_json(c));
  j["extras"] = e;
  return j;
}

}  // namespace taylorc::reentry
