#include "apps/reentry/flight_gradient.hpp"

#include <stdexcept>

#include "apps/reentry/flight_taylor.hpp"
#include "apps/reentry/kernels.hpp"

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
  // switch's dtau/dw.
  struct AtMaximum {
    double value = -1, t = 0, qdot = 0;
    std::vector<double> x, modes, dtau;
    double t_eval = 0;  // where D_w q is evaluated (a.t, or a hair inside the step at a kink)
  };
  const auto n = static_cast<std::size_t>(info.n_states);
  std::array<AtMaximum, 3> at;
  const auto switched_at = [&](double t) {
    const auto& log = ti.event_log();
    return !log.empty() && log.back().t == t && ti.events().last_jump().have_dtau;
  };
  double start_switch = -1;  // the current step starts on a switch at this time, with
  std::vector<double> start_dtau;
  flight.on_maximum([&](int c, double v, double t0, double s, const double* modes) {
    AtMaximum& a = at[static_cast<std::size_t>(c)];
    if (!(v > a.value)) return;
    a.value = v;
    a.t = t0 + s;
    a.x.resize(n);
    ti.dense().evaluate(a.t, a.x.data());
    a.modes.assign(modes, modes + info.default_modes.size());
    a.dtau.clear();
    // The step's row polynomial: its slope at the end (s = h) or at the
    // start (s = 0), next to the switch there.
    const double h = ti.time() - t0;
    const int K = ti.order();
    const double* coef = ti.tape() + flight.row(c) * (K + 1);
    a.t_eval = a.t;
    if (s == h && switched_at(ti.time())) {
      double d = K * coef[K];
      for (int k = K - 1; k >= 1; --k) d = d * h + k * coef[k];
      a.qdot = d;
      a.dtau = ti.events().last_jump().dtau;
    } else if (s == 0.0 && t0 == start_switch) {
      a.qdot = coef[1];
      a.dtau = start_dtau;
    }
    if (!a.dtau.empty()) {
      // At the kink the state is on the switch within rounding, and the
      // evaluator, which chooses the branches from the values, could take
      // the other side's: evaluate D_w q 1e-7 h inside this step, on the
      // side of qdot (an error of order 1e-7 h q'_w).
      a.t_eval = t0 + (s == 0.0 ? 1e-7 : 1.0 - 1e-7) * h;
      ti.dense().evaluate(a.t_eval, a.x.data());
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
  // The maxima: where the recorder found them (a step's interior, the
  // start or the end).
  const Maximum* maxima[3] = {&r.q_c, &r.n_g, &r.q_bar};
  for (int c = 0; c < 3; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (maxima[c]->t == r.t) {
      ev.evaluate(r.t, xT.data(), p, ti.modes().data());
    } else if (maxima[c]->t == 0.0) {
      ev.evaluate(0.0, st.x0.data(), p, st.modes.data());
    } else {
      const AtMaximum& a = at[k];
      if (a.x.empty() || a.t != maxima[c]->t)
        throw std::logic_error("gradient flight: the maximum of a constraint was not seen in a step");
      ev.evaluate(a.t_eval, a.x.data(), p, a.modes.data());
      gradient_of(c, g.maxima[k]);
      // At a kink: d q(x(tau), tau)/dw = D_w q(x-) + qdot- dtau/dw.
      for (std::size_t j = 0; j < a.dtau.size() && j < kNodes; ++j) g.maxima[k][j] += a.qdot * a.dtau[j] * kDeg;
      continue;
    }
    gradient_of(c, g.maxima[k]);
  }
  return g;
}

}  // namespace taylorc::reentry
