// reentry tables: the batches (tables.hpp). The Markdown is tables_markdown.cpp.
#include "apps/reentry/tables.hpp"

#include <algorithm>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "apps/reentry/campaign_runner.hpp"

namespace taylorc::reentry {

namespace {

// One wind case's trajectories on one model, ready to fly.
struct Batch {
  std::unique_ptr<Campaign> campaign;
  std::vector<FlightSpec> specs;
};

Batch make_batch(const TablesOptions& o, bool wind, bool cartesian) {
  CampaignOptions c = o.draw;
  c.wind = wind;
  c.cartesian = cartesian;
  c.backend = o.backend;
  c.jit_shape = "compact";
  c.integrator = Integrator::tsi;
  c.order = 0;
  Batch b;
  b.campaign = std::make_unique<Campaign>(c);
  b.specs.reserve(static_cast<std::size_t>(c.n));
  for (std::int64_t i = 0; i < c.n; ++i) {
    FlightSpec s = b.campaign->spec(i);
    s.track = false;  // the integrator alone, as the paper times it
    b.specs.push_back(std::move(s));
  }
  return b;
}

BatchCell time_batch(Batch& b, Integrator integ, double eps, int order, int threads) {
  for (FlightSpec& s : b.specs) {
    s.integrator = integ;
    s.tol = eps;
    s.order = integ == Integrator::tsi ? order : 0;
  }
  const std::size_t n = b.specs.size();
  std::vector<double> cpu(n, 0.0);
  std::vector<char> terminal(n, 0), taem(n, 0);
  const Simulator& sim = b.campaign->simulator();
  tbb::task_arena arena(resolve_threads(threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        const double c0 = thread_cpu_seconds();
        FlightResult res;
        try {
          res = sim.fly(b.specs[i]);
        } catch (const std::exception&) {
          res.outcome = "error";
        }
        cpu[i] = thread_cpu_seconds() - c0;
        terminal[i] = res.terminal;
        taem[i] = res.outcome == "taem";
      }
    });
  });
  BatchCell cell;
  cell.eps = eps;
  cell.wind = b.campaign->options().wind;
  cell.method = to_string(integ);
  cell.model = b.campaign->model();
  cell.order = integ == Integrator::tsi ? order : 0;
  for (std::size_t i = 0; i < n; ++i) {
    cell.cpu_s += cpu[i];
    cell.terminal += terminal[i];
    cell.taem += taem[i];
  }
  return cell;
}

}  // namespace

TablesResult compute_tables(const TablesOptions& o, const std::function<void(int, int)>& progress) {
  check_campaign_options(o.draw);
  if (o.order_min < 1 || o.order_max < o.order_min || o.order_max > 60)
    throw std::invalid_argument("--orders: a range lo-hi with 1 <= lo <= hi <= 60");
  if (o.tols.empty() || o.winds.empty()) throw std::invalid_argument("--tols and --winds need at least one value");
  const int n_orders = o.order_max - o.order_min + 1;
  const int per_tol_wind = n_orders + 2 + (o.extras ? 3 : 0);  // + rkf56, rkf56-gstop (+ auto, dopri5, rkf78)
  int cartesian_cells = 0;
  for (bool w : o.winds) cartesian_cells += w ? 0 : 2;
  const int total =
      static_cast<int>(o.tols.size()) * (static_cast<int>(o.winds.size()) * per_tol_wind + cartesian_cells);
  int done = 0;
  const auto tick = [&] {
    ++done;
    if (progress) progress(done, total);
  };

  TablesResult out;
  out.n = o.draw.n;
  for (bool wind : o.winds) {
    Batch spherical = make_batch(o, wind, false);
    std::unique_ptr<Batch> cartesian;
    if (!wind) cartesian = std::make_unique<Batch>(make_batch(o, false, true));
    for (double eps : o.tols) {
      BatchCell best;
      best.cpu_s = std::numeric_limits<double>::infinity();
      for (int k = o.order_min; k <= o.order_max; ++k) {
        const BatchCell c = time_batch(spherical, Integrator::tsi, eps, k, o.threads);
        out.sweep.push_back(c);
        if (c.cpu_s < best.cpu_s) best = c;
        tick();
      }
      out.table2.push_back(best);
      for (const Integrator rk : {Integrator::rkf56, Integrator::rkf56_gstop}) {
        RatioRow row;
        row.eps = eps;
        row.wind = wind;
        const BatchCell s = time_batch(spherical, rk, eps, 0, o.threads);
        out.extras.push_back(s);
        tick();
        row.spherical_cpu_s = s.cpu_s;
        row.rkf_cpu_s = s.cpu_s;
        row.rkf_model = s.model;
        if (cartesian) {
          const BatchCell c = time_batch(*cartesian, rk, eps, 0, o.threads);
          out.extras.push_back(c);
          tick();
          row.cartesian_cpu_s = c.cpu_s;
          if (c.cpu_s < row.rkf_cpu_s) {
            row.rkf_cpu_s = c.cpu_s;
            row.rkf_model = c.model;
          }
        }
        row.tsi_cpu_s = best.cpu_s;
        row.ratio = row.rkf_cpu_s / best.cpu_s;
        (rk == Integrator::rkf56 ? out.table5 : out.table6).push_back(row);
      }
      if (o.extras) {
        out.extras.push_back(time_batch(spherical, Integrator::tsi, eps, 0, o.threads));
        tick();
        for (const Integrator rk : {Integrator::dopri5, Integrator::rkf78}) {
          out.extras.push_back(time_batch(spherical, rk, eps, 0, o.threads));
          tick();
        }
      }
    }
  }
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
  j["seed"] = o.draw.seed;
  j["controls"] = to_string(o.draw.controls);
  j["backend"] = to_string(o.backend);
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
