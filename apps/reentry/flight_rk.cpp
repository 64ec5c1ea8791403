// The flight with a Runge-Kutta integrator: RKF5(6) without or with G-stop
// (runtime/rk/rkf_integrator.hpp) or boost::odeint's dopri5 / rkf78
// (runtime/rk/odeint_adapter.hpp, no G-stop). One step loop for all: maxima
// at the step ends, samples by stepping onto the grid times.
#include <algorithm>
#include <cmath>

#include "apps/reentry/flight_recorder.hpp"
#include "runtime/rk/odeint_adapter.hpp"
#include "runtime/rk/rkf_integrator.hpp"

namespace taylorc::reentry::detail {

namespace {

template <class Integrator>
void set_up(Integrator& integ, const FlightStart& st) {
  integ.set_params(Eigen::Map<const Vector<double>>(st.params.data(), static_cast<Eigen::Index>(st.params.size())));
  integ.set_modes(Eigen::Map<const Vector<double>>(st.modes.data(), static_cast<Eigen::Index>(st.modes.size())));
  for (std::size_t i = 0; i < st.tables.size(); ++i) integ.set_table(static_cast<int>(i), st.tables[i]);
  integ.set_state(Eigen::Map<const Vector<double>>(st.x0.data(), 7));
}

template <class Integrator>
void step_loop(Integrator& integ, const Simulator& sim, const FlightSpec& spec, const FlightStart& st,
               FlightResult& out) {
  FlightRecorder rec(sim, spec, st, out);
  rec.begin();
  out.max_method = MaxMethod::step_ends;
  std::vector<double> x(st.x0);
  while (rec.before_step(integ)) {
    // Land on the next grid time (samples at the integrator's own points).
    const double t0 = integ.time();
    double max_h = spec.t_max - t0;
    if (rec.sampling()) max_h = std::min(max_h, rec.next_sample() - t0);
    const StepResult<double> r = integ.step(max_h);
    const auto& xs = integ.state();
    for (int i = 0; i < 7; ++i) x[static_cast<std::size_t>(i)] = xs[i];
    if (FlightRecorder::moved(r)) {
      const double t1 = integ.time();
      if (spec.track) rec.update_maxima(t1, x.data(), rec.modes_before());
      if (rec.sampling() && t1 >= rec.next_sample()) rec.sample(t1, x.data(), rec.modes_before());
    }
    if (!rec.after_step(integ, r)) break;
  }
  rec.end(integ, x.data());
}

}  // namespace

void fly_runge_kutta(const Simulator& sim, const FlightSpec& spec, const FlightStart& st, FlightResult& out) {
  if (spec.integrator == Integrator::rkf56 || spec.integrator == Integrator::rkf56_gstop) {
    rk::RkOptions<double> o;
    o.tol_abs = o.tol_rel = spec.tol;
    o.gstop = spec.integrator == Integrator::rkf56_gstop;
    o.max_steps = 0;
    rk::RkfIntegrator<double> rkf(sim.kernel(), o);
    set_up(rkf, st);
    out.order = 5;
    step_loop(rkf, sim, spec, st, out);
    out.rejected_steps = rkf.rejected_steps();
    out.rhs_calls = rkf.rhs_evaluations();
    return;
  }
  rk::OdeintOptions<double> o;
  o.tol_abs = o.tol_rel = spec.tol;
  o.max_steps = 0;
  const rk::OdeintMethod method =
      spec.integrator == Integrator::dopri5 ? rk::OdeintMethod::dopri5 : rk::OdeintMethod::fehlberg78;
  rk::OdeintIntegrator<double> integ(sim.kernel(), method, o);
  set_up(integ, st);
  out.order = method == rk::OdeintMethod::dopri5 ? 5 : 7;
  step_loop(integ, sim, spec, st, out);
  out.rejected_steps = integ.rejected_steps();
  out.rhs_calls = integ.rhs_evaluations();
}

}  // namespace taylorc::reentry::detail
