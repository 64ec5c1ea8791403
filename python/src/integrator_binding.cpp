#include "python/src/integrator_binding.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <numeric>

#include "python/src/conversions.hpp"
#include "runtime/integrator/step_control.hpp"

namespace taylorc::python {

namespace {

// Steps per chunk between signal checks; divides max_steps, so that the
// limit falls where one uninterrupted call would put it.
std::int64_t chunk_steps(std::int64_t max_steps) {
  return max_steps > 0 ? std::gcd(max_steps, std::int64_t{1000}) : 1000;
}

}  // namespace

PyIntegrator::PyIntegrator(const PyModel& model, const IntegratorArgs& a) : max_steps_(a.max_steps) {
  if (!(a.tol > 0.0)) throw std::invalid_argument("tol: expected a positive tolerance");
  if (a.order != 0 && a.order < 2) throw std::invalid_argument("order: expected 0 (automatic) or >= 2");
  if (a.max_steps < 0) throw std::invalid_argument("max_steps: expected >= 0 (0: unlimited)");
  if (a.controller != "jorba-zou" && a.controller != "paper")
    throw std::invalid_argument("controller: '" + a.controller + "' (jorba-zou or paper)");
  const KernelInfo& info = model.info();
  const std::vector<double> params = params_from(info, a.params);
  const std::vector<double> modes = modes_from(info, a.modes);
  std::vector<tables::Table> tabs;
  if (!info.tables.empty() || !a.tables.is_none()) {
    const py::dict given = a.tables.is_none() ? py::dict() : py::cast<py::dict>(a.tables);
    for (const auto& [key, value] : given) {
      const std::string name = py::cast<std::string>(key);
      bool known = false;
      for (const auto& t : info.tables) known = known || t.name == name;
      if (!known) throw std::invalid_argument("the model has no table '" + name + "'");
    }
    for (const auto& t : info.tables) {
      if (!given.contains(t.name))
        throw std::invalid_argument("table '" + t.name + "' has no data: give tables={'" + t.name +
                                    "': ('spline', x, y)} (or pchip, linear, coeffs)");
      tabs.push_back(table_from(t.name, given[py::str(t.name)]));
    }
  }
  {
    const int order = a.order > 0 ? a.order : automatic_order(a.tol);
    py::gil_scoped_release nogil;  // a JIT compile may take a while
    kernel_ = model.kernel(a.backend, order);
  }
  TaylorOptions<double> opts;
  opts.order = a.order;
  opts.tol_abs = opts.tol_rel = a.tol;
  opts.controller = a.controller == "paper" ? StepControl::Paper : StepControl::JorbaZou;
  opts.max_steps = chunk_steps(a.max_steps);
  opts.events.gstop = a.gstop;
  ti_ = std::make_unique<TaylorIntegrator<double>>(*kernel_, opts);
  ti_->set_params(params);
  ti_->set_modes(modes);
  for (std::size_t i = 0; i < tabs.size(); ++i) ti_->set_table(static_cast<int>(i), std::move(tabs[i]));
  Vector<double> x0(info.n_states);
  kernel_->initial_state(params.data(), x0.data());
  ti_->set_time(a.t0);
  ti_->set_state(state_from(info, a.state, x0));
}

namespace {

// What propagate_until / propagate_grid / step report.
struct PyResult {
  std::string status;
  double t = 0.0;
  std::string outcome;
  std::int64_t steps = 0;
  std::int64_t n_events = 0;
  bool ok() const { return status == "success" || status == "stopped"; }
};

PyResult make_result(const PyIntegrator& self, IntegratorStatus status, double t, std::int64_t steps,
                     std::int64_t n_events, int stop_event) {
  return {to_string(status), t, self.ti().outcome(status, stop_event), steps, n_events};
}

// Runs `call` (one chunk: a propagate call limited to chunk_steps) without
// the GIL until it ends for another reason than the chunk's step limit;
// between chunks, Python's pending signals run (Ctrl-C: KeyboardInterrupt).
// `merge(r)` accumulates each chunk's result and returns its step count.
template <class Call, class Merge>
IntegratorStatus run_chunks(const PyIntegrator& self, Call&& call, Merge&& merge) {
  std::int64_t steps = 0;
  for (;;) {
    IntegratorStatus status;
    {
      py::gil_scoped_release nogil;
      status = call();
    }
    steps += merge();
    if (status != IntegratorStatus::MaxSteps || (self.max_steps() > 0 && steps >= self.max_steps())) return status;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
}

PyResult propagate_until(PyIntegrator& self, double t_end) {
  PropagateResult<double> r, total;
  const IntegratorStatus status = run_chunks(
      self,
      [&] {
        r = self.ti().propagate_until(t_end);
        return r.status;
      },
      [&] {
        total.n_steps += r.n_steps;
        total.n_events += r.n_events;
        total.stop_event = r.stop_event;
        return r.n_steps;
      });
  return make_result(self, status, self.ti().time(), total.n_steps, total.n_events, total.stop_event);
}

py::tuple propagate_grid(PyIntegrator& self, const py::handle& times) {
  const Eigen::VectorXd ts = to_vector(times, "propagate_grid times");
  const int n = self.ti().info().n_states;
  std::vector<double> remaining(ts.data(), ts.data() + ts.size());
  StateMatrix<double> states(ts.size(), n);
  Eigen::Index filled = 0;
  GridResult<double> r;
  std::int64_t steps = 0, n_events = 0;
  const IntegratorStatus status = run_chunks(
      self,
      [&] {
        r = self.ti().propagate_grid(remaining);
        return r.status;
      },
      [&] {
        states.middleRows(filled, r.states.rows()) = r.states;
        filled += r.states.rows();
        remaining.erase(remaining.begin(), remaining.begin() + r.states.rows());
        steps += r.n_steps;
        n_events += r.n_events;
        return r.n_steps;
      });
  states.conservativeResize(filled, n);
  py::array_t<double> reached(filled);
  for (Eigen::Index i = 0; i < filled; ++i) reached.mutable_at(i) = ts[i];
  const PyResult res = make_result(self, status, self.ti().time(), steps, n_events, r.stop_event);
  return py::make_tuple(reached, to_array(states), res);
}

PyResult step(PyIntegrator& self, double max_h) {
  StepResult<double> r;
  {
    py::gil_scoped_release nogil;
    r = self.ti().step(max_h);
  }
  return make_result(self, r.status, r.t, r.h != 0.0 ? 1 : 0, r.n_events, r.stop_event);
}

py::list event_list(const PyIntegrator& self) {
  py::list out;
  for (const auto& e : self.ti().event_log())
    out.append(py::make_tuple(self.ti().event_name(e), e.t, to_string(e.kind)));
  return out;
}

py::dict outputs(const PyIntegrator& self) {
  const KernelInfo& info = self.ti().info();
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars), 0.0);
  for (int i = 0; i < info.n_states; ++i) tape[static_cast<std::size_t>(i)] = self.ti().state()[i];
  self.kernel().jet(tape.data(), 0, self.ti().step_inputs());
  py::dict d;
  for (std::size_t i = 0; i < info.output_names.size(); ++i)
    d[py::str(info.output_names[i])] = tape[static_cast<std::size_t>(info.output_var[i])];
  return d;
}

}  // namespace

std::unique_ptr<PyIntegrator> make_integrator(const PyModel& model, const IntegratorArgs& args) {
  return std::make_unique<PyIntegrator>(model, args);
}

void bind_integrator(py::module_& m) {
  py::class_<PyResult>(m, "Result", "the end of a propagate_until / propagate_grid / step call")
      .def_readonly("status", &PyResult::status, "success, stopped (a terminal event), max-steps, non-finite, ...")
      .def_readonly("t", &PyResult::t)
      .def_readonly("outcome", &PyResult::outcome, "t_end, the terminal event's name, or the status")
      .def_readonly("steps", &PyResult::steps)
      .def_readonly("n_events", &PyResult::n_events, "events and G-stops fired")
      .def_property_readonly("ok", &PyResult::ok, "success or stopped")
      .def("__repr__", [](const PyResult& r) {
        return "<taylorc.Result " + r.status + " t=" + py::repr(py::float_(r.t)).cast<std::string>() +
               " outcome=" + r.outcome + " steps=" + std::to_string(r.steps) + ">";
      });

  py::class_<PyIntegrator>(m, "Integrator", "adaptive Taylor integrator with G-stop (Model.integrator)")
      .def("propagate_until", &propagate_until, py::arg("t"), "integrate to time t (ends exactly on it)")
      .def(
          "propagate_grid",
          [](PyIntegrator& self, const py::handle& times) {
            py::tuple r = propagate_grid(self, times);
            return py::make_tuple(r[0], r[1]);
          },
          py::arg("times"),
          "(ts, X): the states at the grid times reached, X.shape == (len(ts), n_states); ts is shorter "
          "than times when a terminal event or a failure ended the integration (propagate_grid_result says why)")
      .def("propagate_grid_result", &propagate_grid, py::arg("times"), "(ts, X, Result)")
      .def("step", &step, py::arg("max_h") = std::numeric_limits<double>::infinity(), "one step, |h| <= |max_h|")
      .def_property(
          "state", [](const PyIntegrator& s) { return to_array(s.ti().state()); },
          [](PyIntegrator& s, const py::object& x) { s.ti().set_state(state_from(s.ti().info(), x, s.ti().state())); },
          "the current state (a copy); assign an array or a dict of states by name")
      .def_property(
          "t", [](const PyIntegrator& s) { return s.ti().time(); },
          [](PyIntegrator& s, double t) { s.ti().set_time(t); }, "the current time")
      .def_property_readonly("order", [](const PyIntegrator& s) { return s.ti().order(); })
      .def_property_readonly("params", [](const PyIntegrator& s) { return to_array(s.ti().params()); })
      .def_property_readonly("modes",
                             [](const PyIntegrator& s) {
                               py::dict d;
                               const auto& names = s.ti().info().mode_names;
                               for (std::size_t i = 0; i < names.size(); ++i)
                                 d[py::str(names[i])] = s.ti().modes()[static_cast<Eigen::Index>(i)];
                               return d;
                             })
      .def_property_readonly("outputs", &outputs, "the outputs at the current time and state, by name")
      .def_property_readonly("events", &event_list,
                             "[(name, t, kind)]: every event and G-stop so far in time order; kind is "
                             "event, piecewise or table")
      .def("clear_events", [](PyIntegrator& s) { s.ti().clear_event_log(); })
      .def_property_readonly("gstops", [](const PyIntegrator& s) {
        py::dict d;
        d["piecewise"] = s.ti().gstop_count(EventKind::piecewise);
        d["table"] = s.ti().gstop_count(EventKind::table);
        return d;
      });
}

}  // namespace taylorc::python
