// taylorc.reentry's native part: one `reentry simulate` run (apps/reentry/
// simulate_run.hpp, the command's own code) and its JSON report.
#include <pybind11/stl.h>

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
}

}  // namespace taylorc::python
