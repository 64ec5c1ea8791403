// End to end: the default control profile flown with a plain fixed-step RK4
// (dt = 0.1 s; every stage picks its branches and table segments from its own
// state, events are sign changes between steps: no G-stop, so results hold
// to a few digits only) against the figures of the independent implementation
// quoted in horus-model.md §5 for this profile: `taem` at 27.0 km, Mach 2.61,
// peak heat flux 529.8 kW/m^2, load 2.41 g, q_bar 9,999.998 Pa; and the 22
// discontinuities per flight of experiments.md (heyoka, same profile).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/horus/horus_eval.hpp"

namespace taylorc::horus_test {
namespace {

struct Flight {
  std::string outcome;
  double t = 0, H = 0, Mach = 0, d = 0, qc_max = 0, ng_max = 0, qbar_max = 0;
  int reversals = 0;
  std::vector<int> branch_switches, segment_switches;
  std::vector<int> atmosphere;  // the piecewise definitions on H
};

Flight fly(const std::string& file) {
  Evaluator ev(file);
  set_default_profile(ev);
  auto E = ev.param_array("E_nodes");  // the control tables' knots, increasing
  std::reverse(E.begin(), E.end());
  std::vector<double> x(7);
  ev.kernel().initial_state(ev.info().default_params.data(), x.data());
  const auto state = [](const std::vector<double>& v) { return State{v[0], v[1], v[2], v[3], v[4], v[5], v[6]}; };
  const char* names[7] = {"r", "tau", "delta", "V", "gamma", "chi", "Q"};
  const auto rhs = [&](const std::vector<double>& v) {
    ev.evaluate(state(v));
    std::vector<double> d(7);
    for (int i = 0; i < 7; ++i) d[static_cast<std::size_t>(i)] = ev.derivative(names[i]);
    return d;
  };
  // The initial bank sign turns the vehicle towards the target.
  ev.evaluate(state(x));
  ev.set_param("bank_sign0", ev.output("chi_e") > 0 ? 1.0 : -1.0);
  double flip = 1;

  Flight out;
  const KernelInfo& info = ev.info();
  out.atmosphere = ev.piecewise_on("H");
  out.branch_switches.assign(static_cast<std::size_t>(info.n_piecewise), 0);
  out.segment_switches.assign(info.tables.size(), 0);
  const auto segments = [&] {
    std::vector<int> seg;
    for (const auto& t : info.tables)
      seg.push_back(static_cast<int>(std::lower_bound(E.begin(), E.end(), ev.row(t.arg_var, 0)) - E.begin()));
    return seg;
  };
  ev.evaluate(state(x));
  std::vector<double> g;
  for (const auto& e : info.events) g.push_back(ev.event(e.name));
  std::vector<int> br(static_cast<std::size_t>(info.n_piecewise)), seg = segments();
  for (int i = 0; i < info.n_piecewise; ++i) br[static_cast<std::size_t>(i)] = ev.branch(i);

  const double dt = 0.1;
  for (int step = 0; step < 30000; ++step) {
    const auto k1 = rhs(x);
    std::vector<double> y(7);
    for (std::size_t i = 0; i < 7; ++i) y[i] = x[i] + 0.5 * dt * k1[i];
    const auto k2 = rhs(y);
    for (std::size_t i = 0; i < 7; ++i) y[i] = x[i] + 0.5 * dt * k2[i];
    const auto k3 = rhs(y);
    for (std::size_t i = 0; i < 7; ++i) y[i] = x[i] + dt * k3[i];
    const auto k4 = rhs(y);
    for (std::size_t i = 0; i < 7; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    out.t += dt;
    ev.evaluate(state(x));
    out.qc_max = std::max(out.qc_max, ev.output("q_c"));
    out.ng_max = std::max(out.ng_max, ev.output("n_g"));
    out.qbar_max = std::max(out.qbar_max, ev.output("q_bar"));
    for (int i = 0; i < info.n_piecewise; ++i)
      if (ev.branch(i) != br[static_cast<std::size_t>(i)]) {
        br[static_cast<std::size_t>(i)] = ev.branch(i);
        ++out.branch_switches[static_cast<std::size_t>(i)];
      }
    const auto sg = segments();
    for (std::size_t i = 0; i < sg.size(); ++i)
      if (sg[i] != seg[i]) {
        seg[i] = sg[i];
        ++out.segment_switches[i];
      }
    for (std::size_t i = 0; i < info.events.size(); ++i) {
      const EventInfo& e = info.events[i];
      const double now = ev.event(e.name), before = g[i];
      g[i] = now;
      const bool up = before < 0 && now >= 0, down = before > 0 && now <= 0;
      const bool fired = e.direction == events::Direction::up     ? up
                         : e.direction == events::Direction::down ? down
                                                                  : up || down;
      if (!fired) continue;
      if (e.actions[0].kind == ActionInfo::Kind::AssignMode) {
        const double v = ev.action_values().at(static_cast<std::size_t>(e.actions[0].value));
        if (v != flip) ++out.reversals;
        flip = v;
        ev.set_mode("bank_flip", flip);
        ev.evaluate(state(x));
        for (std::size_t j = 0; j < info.events.size(); ++j) g[j] = ev.event(info.events[j].name);
        break;
      }
      if (e.actions[0].kind == ActionInfo::Kind::Stop) {
        out.outcome = e.name;
        out.H = ev.output("H");
        out.Mach = ev.output("Mach");
        out.d = ev.output("d");
        return out;
      }
    }
  }
  out.outcome = "max_steps";
  return out;
}

void expect_reference_flight(const Flight& f) {
  std::printf(
      "%s at t = %.1f s: H = %.0f m, Mach %.3f, d = %.3f deg; max q_c %.1f kW/m^2, n_g %.3f, q_bar %.1f Pa; "
      "%d reversals\n",
      f.outcome.c_str(), f.t, f.H, f.Mach, f.d / kDeg, f.qc_max / 1e3, f.ng_max, f.qbar_max, f.reversals);
  EXPECT_EQ(f.outcome, "taem");
  EXPECT_NEAR(f.H, 27000, 100);
  EXPECT_NEAR(f.Mach, 2.61, 0.01);
  EXPECT_NEAR(f.qc_max, 529.8e3, 1.0e3);
  EXPECT_NEAR(f.ng_max, 2.41, 0.01);
  EXPECT_NEAR(f.qbar_max, 1e4, 10);
  // The discontinuities crossed: 9 atmosphere boundaries (120 ... 32.2 km,
  // each switching the 3 definitions on H), Mach 20 up and down, the dead
  // band's 30 and 10 deg, 5 control nodes (E_1 .. E_5), 4 reversals: 22.
  int atmosphere = 0, other = 0;
  ASSERT_EQ(f.atmosphere.size(), 3u);
  for (std::size_t i = 0; i < f.branch_switches.size(); ++i) {
    const bool on_H = std::count(f.atmosphere.begin(), f.atmosphere.end(), static_cast<int>(i)) > 0;
    (on_H ? atmosphere : other) += f.branch_switches[i];
  }
  EXPECT_EQ(atmosphere, 3 * 9);
  EXPECT_EQ(other, 2 + 2);
  EXPECT_EQ(f.segment_switches[0], 5);
  EXPECT_EQ(f.segment_switches[1], 5);
  EXPECT_EQ(f.reversals, 4);
  EXPECT_EQ(atmosphere / 3 + other + f.segment_switches[0] + f.reversals, 22);
}

// The same flight with the product's Taylor integrator and its G-stop event
// engine (runtime/): the outcome and final state agree with the RK4 flight
// to its accuracy, and the tolerances 1e-10 and 1e-13 agree to ~1e-9.
struct TaylorFlight {
  std::string outcome;
  double t = 0;
  std::vector<double> x;
};
TaylorFlight fly_taylor(const std::string& file, double tol) {
  const model::Model m = load_model_file(model_path(file));
  const auto kernel = make_interpreter<double>(m);
  const KernelInfo& info = kernel->info();
  const auto nodes = [&](const char* name) { return default_nodes_increasing(info, name); };
  TaylorOptions<double> opts;
  opts.tol_abs = opts.tol_rel = tol;
  TaylorIntegrator<double> ti(*kernel, opts);
  ti.set_table("alpha_profile", tables::pchip_table(nodes("E_nodes"), nodes("alpha_nodes")));
  ti.set_table("sigma_profile", tables::pchip_table(nodes("E_nodes"), nodes("sigma_nodes")));
  for (const auto& t : info.table_names)
    if (t.rfind("wind_", 0) == 0) ti.set_table(t, constant_table(0.0));
  // bank_sign0 = +1: the heading error at entry is positive (Guidance.InitialStateIsTable1).
  const auto r = ti.propagate_until(3000.0);
  TaylorFlight out;
  out.outcome = ti.outcome(r);
  out.t = ti.time();
  out.x.assign(ti.state().data(), ti.state().data() + 7);
  return out;
}

TEST(Trajectory, TaylorIntegratorWithGStopFliesTheSame) {
  const TaylorFlight a = fly_taylor("horus.ode", 1e-10), b = fly_taylor("horus.ode", 1e-13);
  EXPECT_EQ(a.outcome, "taem");
  EXPECT_EQ(b.outcome, "taem");
  EXPECT_NEAR(b.t, 1249.3, 0.3);  // the RK4 flight ends at the first step past the event
  EXPECT_NEAR(a.t, b.t, 1e-8 * b.t);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(a.x[i], b.x[i], 1e-9 * std::abs(b.x[i]) + 1e-12) << i;
  Evaluator ev("horus.ode");
  ev.evaluate(State{b.x[0], b.x[1], b.x[2], b.x[3], b.x[4], b.x[5], b.x[6]});
  std::printf(
      "Taylor (tol 1e-13): taem at t = %.6f s: H = %.3f m, Mach %.5f, d = %.6f deg, V = %.6f m/s, Q = %.8e J/m^2\n",
      b.t, ev.output("H"), ev.output("Mach"), ev.output("d") / kDeg, b.x[3], b.x[6]);
  EXPECT_NEAR(ev.output("d"), 0.75 * kDeg, 1e-12);
  EXPECT_NEAR(ev.output("H"), 27000, 100);
  EXPECT_NEAR(ev.output("Mach"), 2.61, 0.01);
  // Zero wind: the wind model's flight, to the integrator's accuracy.
  const TaylorFlight w = fly_taylor("horus_wind.ode", 1e-13);
  EXPECT_EQ(w.outcome, "taem");
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(w.x[i], b.x[i], 1e-11 * std::abs(b.x[i]) + 1e-12) << i;
}

TEST(Trajectory, DefaultProfileReachesTaemOnTheConstraintBoundaries) { expect_reference_flight(fly("horus.ode")); }
TEST(Trajectory, ZeroWindFliesTheSame) { expect_reference_flight(fly("horus_wind.ode")); }

}  // namespace
}  // namespace taylorc::horus_test
