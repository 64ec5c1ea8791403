#include "python/src/model_binding.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/check/load.hpp"
#include "python/src/conversions.hpp"
#include "python/src/integrator_binding.hpp"

namespace taylorc::python {

PyModel::PyModel(model::Model m, std::string source)
    : model_(std::make_shared<const model::Model>(std::move(m))),
      source_(std::move(source)),
      interpreter_(make_interpreter<double>(*model_)) {}

std::shared_ptr<const Kernel<double>> PyModel::kernel(const std::string& backend, int order) const {
  if (backend == "interp") return interpreter_;
  if (backend != "jit") throw std::invalid_argument("unknown backend '" + backend + "' (jit or interp)");
  std::lock_guard<std::mutex> lock(mutex_);
  auto& k = jit_[order];
  if (!k) {
    JitOptions opts;
    opts.order = order;  // the shape choice (auto: unrolled when small)
    k = jit_compile(*model_, opts);
  }
  return k;
}

namespace {

std::vector<std::string> param_names(const KernelInfo& info) {
  std::vector<std::string> out;
  for (const auto& p : info.params) out.push_back(p.name);
  return out;
}

std::vector<std::string> event_names(const KernelInfo& info) {
  std::vector<std::string> out;
  for (const auto& e : info.events) out.push_back(e.name);
  return out;
}

std::unique_ptr<PyModel> load(const std::string& path) {
  model::Model m = [&] {
    py::gil_scoped_release nogil;
    return load_model_file(path);
  }();
  return std::make_unique<PyModel>(std::move(m), path);
}

std::unique_ptr<PyModel> compile(const std::string& text, const std::string& name) {
  model::Model m = [&] {
    py::gil_scoped_release nogil;
    return load_model_string(text, name);
  }();
  return std::make_unique<PyModel>(std::move(m), name);
}

// Normalised Taylor coefficients x^(k)/k! of the states, shape (n_states, order + 1).
py::array_t<double> jet(const PyModel& self, int order, const py::object& state, const py::object& params, double t,
                        const py::object& modes, const std::string& backend) {
  const KernelInfo& info = self.info();
  if (order < 0 || order > 1000) throw std::invalid_argument("order: expected 0 .. 1000");
  if (!info.piecewise.empty() || !info.tables.empty())
    throw std::invalid_argument(
        "jet(): models with piecewise definitions or tables need a branch/segment per "
        "point; integrate them with integrator() instead");
  const auto kernel = self.kernel(backend, order);
  const std::vector<double> p = params_from(info, params);
  Vector<double> x0(info.n_states);
  kernel->initial_state(p.data(), x0.data());
  const Vector<double> x = state_from(info, state, x0);
  const std::vector<double> m = modes_from(info, modes);
  const int stride = order + 1;
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars * stride), 0.0);
  for (int i = 0; i < info.n_states; ++i) tape[static_cast<std::size_t>(i * stride)] = x[i];
  StepInputs<double> in;
  in.t = t;
  in.params = p.data();
  in.modes = m.data();
  {
    py::gil_scoped_release nogil;
    kernel->jet(tape.data(), order, in);
  }
  py::array_t<double> out({info.n_states, stride});
  std::copy(tape.begin(), tape.begin() + info.n_states * stride, out.mutable_data());
  return out;
}

}  // namespace

void bind_model(py::module_& m) {
  py::class_<PyModel>(m, "Model", "A checked model (taylorc.load / taylorc.compile)")
      .def_property_readonly("name", [](const PyModel& s) { return s.info().model_name; })
      .def_property_readonly("source", &PyModel::source, "the file, or the name given to compile()")
      .def_property_readonly("states", [](const PyModel& s) { return s.info().state_names; })
      .def_property_readonly("params", [](const PyModel& s) { return param_names(s.info()); })
      .def_property_readonly("param_defaults",
                             [](const PyModel& s) {
                               py::dict d;
                               for (const auto& p : s.info().params) {
                                 const auto* v = s.info().default_params.data() + p.offset;
                                 if (p.is_array) d[py::str(p.name)] = std::vector<double>(v, v + p.size);
                                 else d[py::str(p.name)] = *v;
                               }
                               return d;
                             })
      .def_property_readonly("outputs", [](const PyModel& s) { return s.info().output_names; })
      .def_property_readonly("events", [](const PyModel& s) { return event_names(s.info()); })
      .def_property_readonly("modes", [](const PyModel& s) { return s.info().mode_names; })
      .def_property_readonly("tables", [](const PyModel& s) { return s.info().table_names; })
      .def(
          "integrator",
          [](const PyModel& s, double tol, int order, const py::object& params, const py::object& state,
             const std::string& backend, const py::object& tables, const py::object& modes, double t0,
             const std::string& controller, std::int64_t max_steps, bool gstop) {
            IntegratorArgs a;
            a.tol = tol;
            a.order = order;
            a.params = params;
            a.state = state;
            a.backend = backend;
            a.tables = tables;
            a.modes = modes;
            a.t0 = t0;
            a.controller = controller;
            a.max_steps = max_steps;
            a.gstop = gstop;
            return make_integrator(s, a);
          },
          py::arg("tol") = 1e-15, py::arg("order") = 0, py::arg("params") = py::none(), py::arg("state") = py::none(),
          py::arg("backend") = "jit", py::arg("tables") = py::none(), py::arg("modes") = py::none(),
          py::arg("t0") = 0.0, py::arg("controller") = "jorba-zou", py::arg("max_steps") = 10'000'000,
          py::arg("gstop") = true,
          "an integrator at t0 with the state declarations' values for these parameters (or `state`); "
          "tables={'name': ('spline' | 'pchip' | 'linear', x, y) or ('coeffs', knots, c)}")
      .def(
          "initial_state",
          [](const PyModel& s, const py::object& params) {
            const std::vector<double> p = params_from(s.info(), params);
            Vector<double> x(s.info().n_states);
            s.kernel("interp", 0)->initial_state(p.data(), x.data());
            return to_array(x);
          },
          py::arg("params") = py::none(), "the state declarations' values for these parameters")
      .def("jet", &jet, py::arg("order"), py::arg("state") = py::none(), py::arg("params") = py::none(),
           py::arg("t") = 0.0, py::arg("modes") = py::none(), py::arg("backend") = "jit",
           "normalised Taylor coefficients x^(k)/k! of the states at (t, state): shape (n_states, order + 1)")
      .def("__repr__", [](const PyModel& s) {
        return "<taylorc.Model " + s.info().model_name + " (" + std::to_string(s.info().n_states) + " states) from " +
               s.source() + ">";
      });
  m.def("load", &load, py::arg("path"), "load, parse and check a model file (imports relative to it)");
  m.def("compile", &compile, py::arg("source"), py::arg("name") = "<string>",
        "parse and check model source text; `name` names it in error messages");
}

}  // namespace taylorc::python
