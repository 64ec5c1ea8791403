#include "apps/reentry/reference.hpp"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "model_horus/horus.hpp"
#include "model_horus_cartesian/horus_cartesian.hpp"
#include "model_horus_wind/horus_wind.hpp"
#include "runtime/integrator/step_control.hpp"
#include "runtime/integrator/taylor_integrator.hpp"

namespace taylorc::reentry {

Precision parse_precision(const std::string& name) {
  if (name == "long-double") return Precision::long_double;
  if (name == "float128") return Precision::float128;
  throw std::invalid_argument("unknown precision '" + name + "' (long-double or float128)");
}

const char* to_string(Precision p) { return p == Precision::long_double ? "long-double" : "float128"; }

double default_reference_tol(Precision p) { return p == Precision::long_double ? 1e-18 : 1e-28; }

void check_reference_tol(Precision p, double tol) {
  if (tol == 0) return;
  const double eps =
      p == Precision::long_double ? static_cast<double>(math::epsilon<long double>()) : 1.925929944387236e-34;
  // Below ~the type's rounding unit a tolerance asks for what no step can
  // deliver (the steps would only shrink towards the rounding floor).
  if (!(tol >= 10 * eps)) {
    char m[200];
    std::snprintf(m, sizeof m, "the reference tolerance %g is below 10 x the rounding unit of %s (%.2g)", tol,
                  to_string(p), eps);
    throw std::invalid_argument(m);
  }
}

namespace {

template <class T>
std::unique_ptr<Kernel<T>> generated_kernel(const std::string& model) {
  if (model == "horus") return generated::horus::make_kernel<T>();
  if (model == "horus_wind") return generated::horus_wind::make_kernel<T>();
  if (model == "horus_cartesian") return generated::horus_cartesian::make_kernel<T>();
  throw std::invalid_argument("no generated kernel for the model '" + model + "' (horus, horus_wind, horus_cartesian)");
}

template <class T>
ReferenceResult fly_reference(const Simulator& sim, const FlightSpec& spec, double tol) {
  const std::unique_ptr<Kernel<T>> kernel = generated_kernel<T>(sim.info().model_name);
  const KernelInfo& info = kernel->info();
  if (info.n_params != sim.info().n_params || info.tables.size() != sim.info().tables.size() ||
      info.state_names != sim.info().state_names)
    throw std::invalid_argument("the generated kernel of '" + info.model_name +
                                "' differs from the model flown (rebuild, or the model files changed)");
  const FlightStart st = sim.start(spec);
  const auto to_T = [](const std::vector<double>& v) {
    Vector<T> out(static_cast<Eigen::Index>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = T(v[i]);
    return out;
  };
  const Vector<T> params = to_T(st.params), modes = to_T(st.modes);

  TaylorOptions<T> opts;
  opts.tol_abs = opts.tol_rel = T(tol);
  opts.order = automatic_order(T(tol));
  opts.max_steps = 0;
  TaylorIntegrator<T> ti(*kernel, opts);
  ti.set_params(params);
  ti.set_modes(modes);
  // The double run's initial state exactly: both solve the same problem.
  ti.set_state(to_T(st.x0));
  for (std::size_t i = 0; i < st.tables.size(); ++i) ti.set_table(static_cast<int>(i), st.tables[i]);

  const auto start = std::chrono::steady_clock::now();
  const PropagateResult<T> r = ti.propagate_until(T(spec.t_max));
  ReferenceResult out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.terminal = r.status == IntegratorStatus::Stopped;
  out.outcome = r.status == IntegratorStatus::Success ? "t_max" : ti.outcome(r.status, r.stop_event);
  out.steps = r.n_steps;
  out.order = ti.order();
  out.tol = tol;
  out.t = static_cast<long double>(ti.time());

  OutputEvaluatorT<T> ev(*kernel);
  ev.set_tables(st.tables);
  const Vector<T> x = ti.state();
  ev.evaluate(ti.time(), x.data(), params.data(), ti.modes().data());
  const std::array<T, 7> s = sim.spherical_state(x.data(), ev);
  for (int i = 0; i < 7; ++i)
    out.state[static_cast<std::size_t>(i)] = static_cast<long double>(s[static_cast<std::size_t>(i)]);
  out.H = static_cast<long double>(ev.output(ev.output_index("H")));
  out.mach = static_cast<long double>(ev.output(ev.output_index("Mach")));
  return out;
}

}  // namespace

ReferenceResult reference_flight(const Simulator& sim, const FlightSpec& spec, Precision precision, double tol) {
  check_reference_tol(precision, tol);
  if (tol == 0) tol = default_reference_tol(precision);
  if (precision == Precision::long_double) return fly_reference<long double>(sim, spec, tol);
#ifdef TAYLORC_HAS_FLOAT128
  return fly_reference<__float128>(sim, spec, tol);
#else
  throw std::runtime_error("this build has no __float128 (the compiler lacks it)");
#endif
}

}  // namespace taylorc::reentry
