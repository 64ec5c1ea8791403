#include "apps/reentry/flight_gradient.hpp"

#include <algorithm>
#include <stdexcept>

#include "apps/reentry/flight_taylor.hpp"
#include "apps/reentry/kernels.hpp"
#include "apps/reentry/step_maxima.hpp"

namespace taylorc::reentry {

namespace {
const char* kOutputs[6] = {"q_c", "n_g", "q_bar", "H", "Mach", "d"};
}  // namespace

std::vector<std::string> node_wrt() {
  std::vector<std::string> w;
  for (const char* table : {"alpha_profile", "sigma_profile"})
    for (int node = 0; node < 6; ++node) w.push_back(std::string(table) + "[" + std::to_string(5 - node) + "]");
  return w;
}

std::vector<std::string> gradient_outputs() { return {std::begin(kOutputs), std::end(kOutputs)}; }

void request_gradients(KernelRequest& req) {
  req.wrt = node_wrt();
  req.wrt_outputs = gradient_outputs();
}

GradientSimulator::GradientSimulator(std::shared_ptr<const Kernel<double>> augmented) : sim_(std::move(augmented)) {
  const KernelInfo& info = sim_.info();
  if (info.sensitivity.wrt != node_wrt())
    throw std::invalid_argument("the gradient flight needs HORUS augmented with respect to the 12 control nodes");
  if (sim_.cartesian()) throw std::invalid_argument("the gradient flight needs the spherical HORUS model");
  for (int o = 0; o < 6; ++o) {
    o_value_[static_cast<std::size_t>(o)] = output_index_of(info, kOutputs[o]);
    o_grad_[static_cast<std::size_t>(o)] =
        output_index_of(info, std::string("d(") + kOutputs[o] + ")/d(" + info.sensitivity.wrt[0] + ")");
  }
}

FlightGradient GradientSimulator::fly(const FlightSpec& spec) const {
  if (spec.integrator != Integrator::tsi) throw std::invalid_argument("the gradient flight is a Taylor flight (tsi)");
  const KernelInfo& info = sim_.info();
  const SensitivityInfo& si = info.sensitivity;
  const FlightStart st = sim_.start(spec);
  FlightGradient g;
  g.flight.bank_sign0 = st.bank_sign0;
  g.flight.integrator = to_string(spec.integrator);
  TaylorIntegrator<double> ti(sim_.kernel(), detail::taylor_options(spec));
  detail::TaylorFlight flight(sim_, spec, st, g.flight, ti);

  // At the best step maximum of each constraint: the augmented state and
  // modes; and when it is at the step's end on a switch (a kink of q, e.g.
  // an atmosphere layer: no critical point), q's slope there and the
  // switch's dtau/dw. The same at every local peak (peaks).
  struct AtPoint {
    double value = -1, t = 0, qdot = 0;
    std::vector<double> x, modes, dtau;
    double t_eval = 0;  // where D_w q is evaluated (t, or a hair inside the step at a kink)
  };
  const auto n = static_cast<std::size_t>(info.n_states);
  std::array<AtPoint, 3> at;
  std::array<std::vector<AtPoint>, 3> peaks;
  std::array<double, 3> end_slope{};  // dq/dt at the end of the last step
  const auto switched_at = [&](double t) {
    const auto& log = ti.event_log();
    return !log.empty() && log.back().t == t && ti.events().last_jump().have_dtau;
  };
  double start_switch = -1;  // the current step starts on a switch at this time, with
  std::vector<double> start_dtau;
  const auto record = [&](AtPoint& a, double v, double t, const double* modes) {
    a.value = v;
    a.t = a.t_eval = t;
    a.x.resize(n);
    ti.dense().evaluate(t, a.x.data());
    a.modes.assign(modes, modes + info.default_modes.size());
    a.qdot = 0;
    a.dtau.clear();
  };
  // At a kink the state is on the switch within rounding, and the output
  // evaluator, which chooses the branches from the values, could take the
  // other side's: D_w q is evaluated 1e-7 h inside the step (u = 1e-7 at
  // its start, 1 - 1e-7 at its end), on the side of qdot (an error of order
  // 1e-7 h q'_w).
  const auto inside_kink = [&](AtPoint& a, double t0, double h, double u) {
    a.t_eval = t0 + u * h;
    ti.dense().evaluate(a.t_eval, a.x.data());
  };
  flight.on_maximum([&](int c, double v, double t0, double s, const double* modes) {
    const auto k = static_cast<std::size_t>(c);
    // The step's row polynomial: its slope at the end (s = h) or at the
    // start (s = 0), next to the switch there.
    const double h = ti.time() - t0;
    const int K = ti.order();
    const double* coef = ti.tape() + flight.row(c) * (K + 1);
    const detail::UnitPolynomial poly(coef, K, h);
    // Peaks: a kink at the step's start (q rose before, falls after) or
    // the flight's start, the interior maxima; the end after the flight.
    const bool first = t0 == 0.0;
    if (coef[1] < 0 && (first || end_slope[k] > 0)) {
      AtPoint& a = peaks[k].emplace_back();
      record(a, coef[0], t0, modes);
      if (t0 == start_switch) {
        a.qdot = coef[1];
        a.dtau = start_dtau;
        inside_kink(a, t0, h, 1e-7);
      }
    }
    poly.for_each_interior_maximum(
        [&](double pv, double u) { record(peaks[k].emplace_back(), pv, t0 + u * h, modes); });
    end_slope[k] = poly.slope(1.0) / h;
    AtPoint& a = at[k];
    if (!(v > a.value)) return;
    record(a, v, t0 + s, modes);
    if (s == h && switched_at(ti.time())) {
      a.qdot = end_slope[k];
      a.dtau = ti.events().last_jump().dtau;
      inside_kink(a, t0, h, 1.0 - 1e-7);
    } else if (s == 0.0 && t0 == start_switch) {
      a.qdot = coef[1];
      a.dtau = start_dtau;
      inside_kink(a, t0, h, 1e-7);
    }
  });
  while (flight.step()) {
    start_switch = switched_at(ti.time()) ? ti.time() : -1;
    if (start_switch >= 0) start_dtau = ti.events().last_jump().dtau;
  }
  flight.finish();
  const FlightResult& r = g.flight;

  OutputEvaluator ev(sim_.kernel());
  ev.set_tables(st.tables);
  const double* p = st.params.data();
  const auto gradient_of = [&](int o, NodeGradient& out) {
    for (int j = 0; j < kNodes; ++j)
      out[static_cast<std::size_t>(j)] = ev.output(o_grad_[static_cast<std::size_t>(o)] + j) * kDeg;
  };
  // At the end: the state's, the final time's and the outputs' derivatives.
  const Vector<double>& xT = ti.state();
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < kNodes; ++j)
      g.state[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = xT[si.state(i, j)] * kDeg;
  const auto& jump = ti.events().last_jump();
  for (int j = 0; j < kNodes; ++j)
    g.t[static_cast<std::size_t>(j)] =
        r.terminal && jump.have_dtau ? jump.dtau[static_cast<std::size_t>(j)] * kDeg : 0.0;
  ev.evaluate(r.t, xT.data(), p, ti.modes().data());
  gradient_of(3, g.H);
  gradient_of(4, g.mach);
  gradient_of(5, g.d);
  // The gradient of constraint c at a point a step recorded; at a kink:
  // d q(x(tau), tau)/dw = D_w q(x-) + qdot- dtau/dw.
  const auto gradient_at = [&](int c, const AtPoint& a, NodeGradient& out) {
    ev.evaluate(a.t_eval, a.x.data(), p, a.modes.data());
    gradient_of(c, out);
    for (std::size_t j = 0; j < a.dtau.size() && j < kNodes; ++j) out[j] += a.qdot * a.dtau[j] * kDeg;
  };
  // The maxima: where the recorder found them (a step's interior, the
  // start or the end).
  const Maximum* maxima[3] = {&r.q_c, &r.n_g, &r.q_bar};
  for (int c = 0; c < 3; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (maxima[c]->t == r.t) {
      ev.evaluate(r.t, xT.data(), p, ti.modes().data());
      gradient_of(c, g.maxima[k]);
    } else if (maxima[c]->t == 0.0) {
      ev.evaluate(0.0, st.x0.data(), p, st.modes.data());
      gradient_of(c, g.maxima[k]);
    } else {
      const AtPoint& a = at[k];
      if (a.x.empty() || a.t != maxima[c]->t)
        throw std::logic_error("gradient flight: the maximum of a constraint was not seen in a step");
      gradient_at(c, a, g.maxima[k]);
    }
    // The peaks, largest first; at the end (q still rising) from the end
    // state, where S is the total derivative.
    for (const AtPoint& a : peaks[k]) {
      Peak& pk = g.peaks[k].emplace_back();
      pk.value = a.value;
      pk.t = a.t;
      gradient_at(c, a, pk.grad);
    }
    if (end_slope[k] > 0) {
      Peak& pk = g.peaks[k].emplace_back();
      ev.evaluate(r.t, xT.data(), p, ti.modes().data());
      pk.value = ev.output(o_value_[k]);
      pk.t = r.t;
      gradient_of(c, pk.grad);
    }
    std::stable_sort(g.peaks[k].begin(), g.peaks[k].end(),
                     [](const Peak& x, const Peak& y) { return x.value > y.value; });
  }
  return g;
}

}  // namespace taylorc::reentry
