// The flight with the Taylor integrator (FlightSpec::integrator = tsi):
// G-stop on every discontinuity, maxima from the step polynomials, samples
// by dense output.
#include <algorithm>
#include <utility>

#include "apps/reentry/flight_taylor.hpp"
#include "apps/reentry/step_maxima.hpp"
#include "runtime/integrator/taylor_integrator.hpp"

namespace taylorc::reentry::detail {

TaylorOptions<double> taylor_options(const FlightSpec& spec) {
  TaylorOptions<double> opts;
  opts.tol_abs = opts.tol_rel = spec.tol;
  opts.order = spec.order;
  opts.max_steps = 0;
  return opts;
}

void apply_start(TaylorIntegrator<double>& ti, const FlightStart& st) {
  ti.set_params(st.params);
  ti.set_state(Eigen::Map<const Vector<double>>(st.x0.data(), static_cast<Eigen::Index>(st.x0.size())));
  ti.set_modes(st.modes);
  for (std::size_t i = 0; i < st.tables.size(); ++i) ti.set_table(static_cast<int>(i), st.tables[i]);
}

TaylorFlight::TaylorFlight(const Simulator& sim, const FlightSpec& spec, const FlightStart& st, FlightResult& out,
                           TaylorIntegrator<double>& ti)
    : spec_(&spec), ti_(&ti), rec_(sim, spec, st, out), x_(static_cast<std::size_t>(sim.info().n_states)) {
  apply_start(ti, st);
  out.order = ti.order();
  const KernelInfo& info = sim.info();
  rec_.begin();
  // Rows of q_c, n_g, q_bar in the tape: step rows if an event reads them.
  for (int c = 0; c < 3; ++c) {
    rows_[static_cast<std::size_t>(c)] = info.output_var[static_cast<std::size_t>(sim.limit_output(c))];
    rows_ok_ = rows_ok_ && rows_[static_cast<std::size_t>(c)] < info.n_step_vars;
  }
  out.max_method = rows_ok_ ? MaxMethod::step_polynomials : MaxMethod::dense_points;
}

bool TaylorFlight::step() {
  TaylorIntegrator<double>& ti = *ti_;
  if (!spec_->track) {  // the integrator alone: one propagate_until
    const PropagateResult<double> pr = ti.propagate_until(spec_->t_max);
    rec_.set_end(pr.status, pr.stop_event, pr.n_steps);
    return false;
  }
  if (!rec_.before_step(ti)) return false;
  const double t0 = ti.time();
  const StepResult<double> r = ti.step(spec_->t_max - t0);
  if (FlightRecorder::moved(r)) {
    const double t1 = ti.time();
    // Maxima over the step's polynomials.
    const int K = ti.order(), stride = K + 1;
    if (rows_ok_) {
      for (int c = 0; c < 3; ++c) {
        const UnitPolynomial p(ti.tape() + rows_[static_cast<std::size_t>(c)] * stride, K, r.h);
        // A step that certainly stays below the maximum so far changes
        // nothing (unless the hook wants every step's maximum).
        if (!on_maximum_ && p.upper_bound() < rec_.maximum(c)) continue;
        const auto [v, s] = polynomial_max(p);
        rec_.update_maximum(c, v, t0 + s);
        if (on_maximum_) on_maximum_(c, v, t0, s, rec_.modes_before());
      }
    } else {  // not step rows: the step end and 8 points inside
      const StepPolynomial<double> p = ti.dense();
      for (int j = 1; j <= 8; ++j) {
        const double tj = t0 + r.h * j / 8.0;
        p.evaluate(tj, x_.data());
        rec_.update_maxima(tj, x_.data(), rec_.modes_before());
      }
    }
    // Samples on the grid inside this step, with the modes of the step.
    if (rec_.sampling()) {
      const StepPolynomial<double> p = ti.dense();
      while (rec_.next_sample() <= t1) {
        const double ts = rec_.next_sample();
        p.evaluate(ts, x_.data());
        rec_.sample(ts, x_.data(), rec_.modes_before());
      }
    }
  }
  return rec_.after_step(ti, r);
}

void TaylorFlight::finish() {
  for (Eigen::Index i = 0; i < ti_->state().size(); ++i) x_[static_cast<std::size_t>(i)] = ti_->state()[i];
  rec_.end(*ti_, x_.data());
}

void fly_taylor(const Simulator& sim, const FlightSpec& spec, const FlightStart& st, FlightResult& out) {
  TaylorIntegrator<double> ti(sim.kernel(), taylor_options(spec));
  TaylorFlight flight(sim, spec, st, out, ti);
  while (flight.step()) {}
  flight.finish();
}

}  // namespace taylorc::reentry::detail
