// taylorc.reentry's native part: one `reentry simulate` run (apps/reentry/
// simulate_run.hpp, the command's own code) and its JSON report, and a
// `reentry montecarlo` campaign's rows (apps/reentry/campaign*.hpp).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <vector>

#include "apps/reentry/campaign.hpp"
#include "apps/reentry/campaign_runner.hpp"
#include "apps/reentry/simulate_run.hpp"
#include "python/src/model_binding.hpp"

namespace taylorc::python {

namespace {

// The report exactly as `reentry simulate --json` prints it (taylorc.reentry parses it).
std::string simulate_json(const reentry::SimulateRequest& request) {
  py::gil_scoped_release nogil;
  const reentry::SimulateRun run = reentry::run_simulate(request);
  return reentry::json_report(run.result, run.context).dump();
}

// taylorc.reentry.montecarlo: the rows `reentry montecarlo` writes, as
// columns (taylorc/reentry.py makes a NumPy structured array of them). The
// campaign's own code (campaign.hpp, campaign_runner.hpp) flies them, so a
// row is the CLI's row bit for bit; the GIL is released while a block of
// chunks flies, and Ctrl-C is checked between blocks.
py::dict montecarlo_columns(const reentry::CampaignOptions& options, int threads) {
  reentry::check_campaign_options(options);
  const std::int64_t n = options.n;
  std::vector<reentry::CampaignRow> rows(static_cast<std::size_t>(n));
  std::optional<reentry::Campaign> campaign;
  {
    py::gil_scoped_release nogil;
    campaign.emplace(options);
  }
  const int workers = reentry::resolve_threads(threads);
  const std::int64_t chunk = reentry::default_chunk_size(n, workers);
  const std::int64_t block = chunk * workers * 4;
  for (std::int64_t first = 0; first < n; first += block) {
    {
      py::gil_scoped_release nogil;
      reentry::ChunkQueue queue(first, std::min(n, first + block), chunk);
      reentry::fly_chunks(
          *campaign, queue, threads, [&rows](const reentry::Chunk& c, std::vector<reentry::CampaignRow>&& done) {
            for (std::int64_t i = 0; i < c.count; ++i)
              rows[static_cast<std::size_t>(c.first + i)] = std::move(done[static_cast<std::size_t>(i)]);
          });
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }

  py::dict columns;
  auto column = [&](const char* name, auto value_of) {
    using V = decltype(value_of(rows.front()));
    py::array_t<V> a(static_cast<py::ssize_t>(n));
    auto w = a.template mutable_unchecked<1>();
    for (std::int64_t i = 0; i < n; ++i) w(i) = value_of(rows[static_cast<std::size_t>(i)]);
    columns[name] = a;
  };
  column("index", [](const reentry::CampaignRow& r) { return r.index; });
  for (int j = 0; j < 6; ++j) {
    column(("alpha" + std::to_string(j + 1)).c_str(), [j](const reentry::CampaignRow& r) { return r.alpha_deg[j]; });
  }
  for (int j = 0; j < 6; ++j) {
    column(("sigma" + std::to_string(j + 1)).c_str(), [j](const reentry::CampaignRow& r) { return r.sigma_deg[j]; });
  }
  column("wind_seed", [](const reentry::CampaignRow& r) { return r.wind_seed; });
  py::list outcome, status;
  for (const auto& r : rows) {
    outcome.append(r.outcome);
    status.append(r.status);
  }
  columns["outcome"] = outcome;
  columns["status"] = status;
  column("t", [](const reentry::CampaignRow& r) { return r.t; });
  column("H", [](const reentry::CampaignRow& r) { return r.H; });
  column("mach", [](const reentry::CampaignRow& r) { return r.mach; });
  column("d_deg", [](const reentry::CampaignRow& r) { return r.d_deg; });
  const char* state_names[7] = {"r", "tau", "delta", "V", "gamma", "chi", "Q"};
  for (int j = 0; j < 7; ++j) column(state_names[j], [j](const reentry::CampaignRow& r) { return r.state[j]; });
  column("q_c_max", [](const reentry::CampaignRow& r) { return r.q_c_max; });
  column("n_g_max", [](const reentry::CampaignRow& r) { return r.n_g_max; });
  column("q_bar_max", [](const reentry::CampaignRow& r) { return r.q_bar_max; });
  column("violations", [](const reentry::CampaignRow& r) { return r.violations; });
  column("steps", [](const reentry::CampaignRow& r) { return r.steps; });
  column("gstops", [](const reentry::CampaignRow& r) { return r.gstops; });
  column("cpu_us", [](const reentry::CampaignRow& r) { return r.cpu_us; });
  return columns;
}

}  // namespace

void bind_reentry(py::module_& m) {
  m.def(
      "_reentry_simulate",
      [](const std::string& alpha, const std::string& sigma, std::optional<std::uint64_t> wind_seed,
         const std::string& wind_file, double tol, int order, const std::string& backend, const std::string& integrator,
         bool cartesian, const std::string& profile, const std::string& models_dir, double t_max) {
        reentry::SimulateRequest r;
        r.alpha = alpha;
        r.sigma = sigma;
        r.wind.seed = wind_seed;
        r.wind.file = wind_file;
        r.tol = tol;
        r.order = order;
        r.backend = backend;
        r.integrator = integrator;
        r.cartesian = cartesian;
        r.profile = profile;
        r.models_dir = models_dir;
        r.t_max = t_max;
        return simulate_json(r);
      },
      py::arg("alpha"), py::arg("sigma"), py::arg("wind_seed"), py::arg("wind_file"), py::arg("tol"), py::arg("order"),
      py::arg("backend"), py::arg("integrator"), py::arg("cartesian"), py::arg("profile"), py::arg("models_dir"),
      py::arg("t_max"));
  m.def(
      "_reentry_montecarlo",
      [](std::int64_t n, std::uint64_t seed, bool wind, const std::string& controls, double alpha_spread,
         double sigma_spread, double tol, int order, const std::string& integrator, const std::string& backend,
         bool cartesian, const std::string& jit_shape, const std::string& models_dir, double t_max, int threads) {
        reentry::CampaignOptions o;
        o.n = n;
        o.seed = seed;
        o.wind = wind;
        o.controls = reentry::parse_control_draw(controls);
        o.alpha_spread_deg = alpha_spread;
        o.sigma_spread_deg = sigma_spread;
        o.tol = tol;
        o.order = order;
        o.integrator = reentry::parse_integrator(integrator);
        o.backend = reentry::parse_backend(backend);
        o.cartesian = cartesian;
        o.jit_shape = jit_shape;
        o.models_dir = models_dir;
        o.t_max = t_max;
        return montecarlo_columns(o, threads);
      },
      py::arg("n"), py::arg("seed"), py::arg("wind"), py::arg("controls"), py::arg("alpha_spread"),
      py::arg("sigma_spread"), py::arg("tol"), py::arg("order"), py::arg("integrator"), py::arg("backend"),
      py::arg("cartesian"), py::arg("jit_shape"), py::arg("models_dir"), py::arg("t_max"), py::arg("threads"));
}

}  // namespace taylorc::python
