// The flight with the Taylor integrator (FlightSpec::integrator = tsi):
// G-stop on every discontinuity, maxima from the step polynomials, samples
// by dense output.
#include <algorithm>
#include <utility>

#include "apps/reentry/flight_recorder.hpp"
#include "runtime/integrator/taylor_integrator.hpp"

namespace taylorc::reentry::detail {

namespace {

// Maximum of p(s) = sum_k c_k s^k over s between 0 and h (h != 0): the ends
// and the interior critical points (sign changes of p' on `n` sub-intervals,
// then bisection). Returns {value, s}.
std::pair<double, double> polynomial_max(const double* c, int order, double h) {
  constexpr int n = 16;
  // q_k = c_k h^k: p in the unit variable u = s / h.
  double q[128];
  const int K = std::min(order, 127);
  double hk = 1.0;
  for (int k = 0; k <= K; ++k) {
    q[k] = c[k] * hk;
    hk *= h;
  }
  const auto value = [&](double u) {
    double s = q[K];
    for (int k = K - 1; k >= 0; --k) s = s * u + q[k];
    return s;
  };
  const auto slope = [&](double u) {
    double s = K * q[K];
    for (int k = K - 1; k >= 1; --k) s = s * u + k * q[k];
    return s;
  };
  double best_u = 0.0, best = value(0.0);
  const double end = value(1.0);
  if (end > best) {
    best = end;
    best_u = 1.0;
  }
  double u0 = 0.0, d0 = slope(0.0);
  for (int j = 1; j <= n; ++j) {
    const double u1 = static_cast<double>(j) / n, d1 = slope(u1);
    if (d0 > 0.0 && d1 <= 0.0) {  // a local maximum in [u0, u1]
      double a = u0, b = u1;
      for (int it = 0; it < 60 && b - a > 1e-16; ++it) {
        const double m = 0.5 * (a + b);
        (slope(m) > 0.0 ? a : b) = m;
      }
      const double um = 0.5 * (a + b), vm = value(um);
      if (vm > best) {
        best = vm;
        best_u = um;
      }
    }
    u0 = u1;
    d0 = d1;
  }
  return {best, best_u * h};
}

}  // namespace

void fly_taylor(const Simulator& sim, const FlightSpec& spec, const FlightStart& st, FlightResult& out) {
  const KernelInfo& info = sim.info();
  TaylorOptions<double> opts;
  opts.tol_abs = opts.tol_rel = spec.tol;
  opts.order = spec.order;
  opts.max_steps = 0;
  TaylorIntegrator<double> ti(sim.kernel(), opts);
  ti.set_params(st.params);
  ti.set_state(Eigen::Map<const Vector<double>>(st.x0.data(), 7));
  ti.set_modes(st.modes);
  for (std::size_t i = 0; i < st.tables.size(); ++i) ti.set_table(static_cast<int>(i), st.tables[i]);
  out.order = ti.order();

  FlightRecorder rec(sim, spec, st, out);
  rec.begin();
  // Rows of q_c, n_g, q_bar in the tape: step rows if an event reads them.
  std::array<int, 3> rows{};
  bool rows_ok = true;
  for (int c = 0; c < 3; ++c) {
    rows[static_cast<std::size_t>(c)] = info.output_var[static_cast<std::size_t>(sim.limit_output(c))];
    rows_ok = rows_ok && rows[static_cast<std::size_t>(c)] < info.n_step_vars;
  }
  out.max_method = rows_ok ? MaxMethod::step_polynomials : MaxMethod::dense_points;

  std::vector<double> x(7);
  if (!spec.track) {
    const PropagateResult<double> pr = ti.propagate_until(spec.t_max);
    rec.set_end(pr.status, pr.stop_event, pr.n_steps);
  }
  while (spec.track && rec.before_step(ti)) {
    const double t0 = ti.time();
    const StepResult<double> r = ti.step(spec.t_max - t0);
    if (FlightRecorder::moved(r)) {
      const double t1 = ti.time();
      // Maxima over the step's polynomials.
      const int K = ti.order(), stride = K + 1;
      if (rows_ok) {
        for (int c = 0; c < 3; ++c) {
          const auto [v, s] = polynomial_max(ti.tape() + rows[static_cast<std::size_t>(c)] * stride, K, r.h);
          rec.update_maximum(c, v, t0 + s);
        }
      } else {  // not step rows: the step end and 8 points inside
        const StepPolynomial<double> p = ti.dense();
        for (int j = 1; j <= 8; ++j) {
          const double tj = t0 + r.h * j / 8.0;
          p.evaluate(tj, x.data());
          rec.update_maxima(tj, x.data(), rec.modes_before());
        }
      }
      // Samples on the grid inside this step, with the modes of the step.
      if (rec.sampling()) {
        const StepPolynomial<double> p = ti.dense();
        while (rec.next_sample() <= t1) {
          const double ts = rec.next_sample();
          p.evaluate(ts, x.data());
          rec.sample(ts, x.data(), rec.modes_before());
        }
      }
    }
    if (!rec.after_step(ti, r)) break;
  }
  for (int i = 0; i < 7; ++i) x[static_cast<std::size_t>(i)] = ti.state()[i];
  rec.end(ti, x.data());
}

}  // namespace taylorc::reentry::detail
