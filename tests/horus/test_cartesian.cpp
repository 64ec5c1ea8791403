// models/horus_cartesian.ode (Earth-fixed Cartesian states x, y, z, vx, vy,
// vz, Q) against models/horus.ode (spherical states r, tau, delta, V, gamma,
// chi, Q): the same physics. The maps between the two coordinate systems and
// the chain rule are written here, independently of the models:
// - at chosen states, the Cartesian derivatives are the time derivative of
//   the Cartesian state obtained from the spherical model's derivatives, and
//   the shared outputs (d, d_dot, chi_e, forces, ...) agree;
// - the Cartesian initial state is Table 1;
// - flights of both with the Taylor integrator and G-stop (the Cartesian one
//   through its generated C++ kernel, target model_horus_cartesian) end in
//   the same event after the same events and G-stops, in the same state.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <set>

#include "model_horus_cartesian/horus_cartesian.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/horus/horus_eval.hpp"

namespace taylorc::horus_test {
namespace {

using Vec3 = Eigen::Vector3d;
using CartesianState = std::array<double, 7>;  // x, y, z, vx, vy, vz, Q

// Earth-fixed frame: z along the rotation axis, x through longitude 0. Local
// unit vectors at longitude tau, geocentric latitude delta.
struct Frame {
  Vec3 up, north, east;
};
Frame local_frame(double tau, double delta) {
  const double ct = std::cos(tau), st = std::sin(tau), cd = std::cos(delta), sd = std::sin(delta);
  return {Vec3(cd * ct, cd * st, sd), Vec3(-sd * ct, -sd * st, cd), Vec3(-st, ct, 0)};
}

// Groundspeed direction for flight-path angle gamma and heading chi (from
// north, clockwise seen from above).
Vec3 direction(const Frame& f, double gamma, double chi) {
  return std::cos(gamma) * (std::cos(chi) * f.north + std::sin(chi) * f.east) + std::sin(gamma) * f.up;
}

CartesianState to_cartesian(const State& s) {
  const Frame f = local_frame(s.tau, s.delta);
  const Vec3 p = s.r * f.up, v = s.V * direction(f, s.gamma, s.chi);
  return {p.x(), p.y(), p.z(), v.x(), v.y(), v.z(), s.Q};
}

State to_spherical(const CartesianState& c) {
  const Vec3 p(c[0], c[1], c[2]), v(c[3], c[4], c[5]);
  State s;
  s.r = p.norm();
  s.tau = std::atan2(p.y(), p.x());
  s.delta = std::asin(p.z() / s.r);
  const Frame f = local_frame(s.tau, s.delta);
  s.V = v.norm();
  s.gamma = std::asin(v.dot(f.up) / s.V);
  s.chi = std::atan2(v.dot(f.east), v.dot(f.north));
  s.Q = c[6];
  return s;
}

// d/dt to_cartesian(s) for the spherical rates ds (chain rule):
//   d up = cos(delta) east dtau + north ddelta,
//   d north = -sin(delta) east dtau - up ddelta,
//   d east = -(cos tau, sin tau, 0) dtau.
CartesianState cartesian_rate(const State& s, const State& ds) {
  const Frame f = local_frame(s.tau, s.delta);
  const Vec3 away(std::cos(s.tau), std::sin(s.tau), 0);
  const Vec3 d_up = std::cos(s.delta) * ds.tau * f.east + ds.delta * f.north;
  const Vec3 d_north = -std::sin(s.delta) * ds.tau * f.east - ds.delta * f.up;
  const Vec3 d_east = -ds.tau * away;
  const double cg = std::cos(s.gamma), sg = std::sin(s.gamma), cc = std::cos(s.chi), sc = std::sin(s.chi);
  const Vec3 w = direction(f, s.gamma, s.chi);
  const Vec3 d_w = (-sg * cc * ds.gamma - cg * sc * ds.chi) * f.north +
                   (-sg * sc * ds.gamma + cg * cc * ds.chi) * f.east + cg * ds.gamma * f.up + cg * cc * d_north +
                   cg * sc * d_east + sg * d_up;
  const Vec3 dp = ds.r * f.up + s.r * d_up, dv = ds.V * w + s.V * d_w;
  return {dp.x(), dp.y(), dp.z(), dv.x(), dv.y(), dv.z(), ds.Q};
}

State plus(const State& s, double h, const State& ds) {
  return {s.r + h * ds.r,         s.tau + h * ds.tau, s.delta + h * ds.delta, s.V + h * ds.V,
          s.gamma + h * ds.gamma, s.chi + h * ds.chi, s.Q + h * ds.Q};
}

struct Point {
  State s;
  double bank_sign0, bank_flip;
};
// Entry (Table 1: Mach 18, above E_1); hypersonic above Mach 20 in the US76
// top layer; climbing; near the target (d < 10 deg, dead band 23 deg), low;
// northern hemisphere, eastern longitude, steep, heading south-west; both
// bank signs and flips.
std::vector<Point> points() {
  return {{State::at_altitude(122000, -106.7 * kDeg, -22.3 * kDeg, 7435.5, -1.43 * kDeg, 70.75 * kDeg), 1, 1},
          {State::at_altitude(75000, -90 * kDeg, -15 * kDeg, 7000, -0.5 * kDeg, 80 * kDeg), 1, -1},
          {State::at_altitude(45000, -70 * kDeg, -5 * kDeg, 4000, 1.2 * kDeg, 100 * kDeg), -1, 1},
          {State::at_altitude(30000, -55 * kDeg, 3 * kDeg, 1000, -3 * kDeg, 30 * kDeg), -1, -1},
          {State::at_altitude(95000, 10 * kDeg, 20 * kDeg, 6500, -10 * kDeg, -120 * kDeg), 1, 1},
          {State::at_altitude(8000, -60 * kDeg, 1 * kDeg, 900, -20 * kDeg, 170 * kDeg), 1, -1}};
}

void prepare(Evaluator& ev, const Point& p) {
  set_default_profile(ev);
  ev.set_param("bank_sign0", p.bank_sign0);
  ev.set_mode("bank_flip", p.bank_flip);
}

TEST(Cartesian, ChainRuleOfTheTestMatchesFiniteDifferences) {
  // The test's own map: cartesian_rate against central differences.
  const State s = points()[2].s;
  const State ds{12.0, 3e-4, -2e-4, -9.0, 4e-4, -5e-4, 100.0};
  const double h = 1e-2;
  const CartesianState a = to_cartesian(plus(s, h, ds)), b = to_cartesian(plus(s, -h, ds)),
                       rate = cartesian_rate(s, ds);
  for (std::size_t i = 0; i < 7; ++i)
    EXPECT_NEAR((a[i] - b[i]) / (2 * h), rate[i], 1e-6 * (1 + std::abs(rate[i]))) << i;
  // And the inverse map.
  const State back = to_spherical(to_cartesian(s));
  EXPECT_NEAR(back.r, s.r, 1e-15 * s.r);
  for (double State::*m : {&State::tau, &State::delta, &State::gamma, &State::chi}) EXPECT_NEAR(back.*m, s.*m, 1e-14);
  EXPECT_NEAR(back.V, s.V, 1e-15 * s.V);
}

TEST(Cartesian, DerivativesAreTheChainRuleOfTheSphericalModel) {
  Evaluator sph("horus.ode"), cart("horus_cartesian.ode");
  const char* cart_names[7] = {"x", "y", "z", "vx", "vy", "vz", "Q"};
  double worst_p = 0, worst_v = 0;
  for (const Point& p : points()) {
    prepare(sph, p);
    prepare(cart, p);
    sph.evaluate(p.s);
    const State ds{sph.derivative("r"),     sph.derivative("tau"), sph.derivative("delta"), sph.derivative("V"),
                   sph.derivative("gamma"), sph.derivative("chi"), sph.derivative("Q")};
    const CartesianState want = cartesian_rate(p.s, ds);
    cart.evaluate_state(to_cartesian(p.s));
    CartesianState got{};
    for (std::size_t i = 0; i < 7; ++i) got[i] = cart.derivative(cart_names[i]);
    const Vec3 dp_want(want[0], want[1], want[2]), dv_want(want[3], want[4], want[5]);
    const double ep = (Vec3(got[0], got[1], got[2]) - dp_want).norm() / dp_want.norm();
    const double ev = (Vec3(got[3], got[4], got[5]) - dv_want).norm() / dv_want.norm();
    worst_p = std::max(worst_p, ep);
    worst_v = std::max(worst_v, ev);
    EXPECT_LT(ep, 1e-12) << p.s.r - surface_radius(p.s.delta);
    EXPECT_LT(ev, 1e-12) << p.s.r - surface_radius(p.s.delta);
    EXPECT_NEAR(got[6], want[6], 1e-13 * want[6]);

    // The same branches, so the same regime.
    for (int i = 0; i < sph.info().n_piecewise; ++i) EXPECT_EQ(cart.branch(i), sph.branch(i)) << i;
    // The outputs both models have, the event functions, the event actions.
    for (const char* o :
         {"H",     "Mach",   "alpha",     "sigma",  "q_c",    "n_g",    "q_bar",   "E",      "d",   "chi_T",
          "chi_e", "chi_db", "bank_sign", "rho",    "T_atm",  "P_atm",  "a_sound", "M_mol",  "V_A", "C_D",
          "C_L",   "f_D",    "f_L",       "f_D_TG", "f_S_TG", "f_L_TG", "g_down",  "g_north"})
      EXPECT_NEAR(cart.output(o), sph.output(o), 1e-12 * std::abs(sph.output(o)) + 1e-14) << o;
    // d_dot is a difference of terms of V/r ~ 1e-3 rad/s.
    EXPECT_NEAR(cart.output("d_dot"), sph.output("d_dot"), 1e-12 * p.s.V / p.s.r) << p.s.V;
    for (const auto& e : sph.info().events)
      EXPECT_NEAR(cart.event(e.name), sph.event(e.name), 1e-12 * std::abs(sph.event(e.name)) + 1e-12) << e.name;
    EXPECT_EQ(cart.action_values(), sph.action_values());
    // The spherical state as outputs.
    EXPECT_NEAR(cart.output("r"), p.s.r, 1e-15 * p.s.r);
    EXPECT_NEAR(cart.output("V"), p.s.V, 1e-15 * p.s.V);
    EXPECT_NEAR(cart.output("tau"), p.s.tau, 1e-14);
    EXPECT_NEAR(cart.output("delta"), p.s.delta, 1e-14);
    EXPECT_NEAR(cart.output("gamma"), p.s.gamma, 1e-14);
    EXPECT_NEAR(cart.output("chi"), p.s.chi, 1e-14);
  }
  // Observed: position rates 1.6e-16; accelerations 1.2e-13 at 8 km, 6.4e-14
  // at 75 km, else <= 2e-15. The largest come from the density: H differs by
  // one ulp of r (9.3e-10 m, the rounding of the Cartesian state), which
  // changes rho by ~1e-13 relative (scale height ~7 km).
  std::printf("worst relative difference: position rates %.1e, accelerations %.1e\n", worst_p, worst_v);
}

TEST(Cartesian, InitialStateIsTable1) {
  Evaluator cart("horus_cartesian.ode");
  set_default_profile(cart);
  CartesianState x0{};
  cart.kernel().initial_state(cart.info().default_params.data(), x0.data());
  const State table1 = State::at_altitude(122000, -106.7 * kDeg, -22.3 * kDeg, 7435.5, -1.43 * kDeg, 70.75 * kDeg);
  const CartesianState want = to_cartesian(table1);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(x0[i], want[i], 1e-15 * table1.r) << i;
  for (std::size_t i = 3; i < 6; ++i) EXPECT_NEAR(x0[i], want[i], 1e-15 * table1.V) << i;
  EXPECT_EQ(x0[6], 0.0);
  // The outputs r, tau, delta, V, gamma, chi and H at the initial state.
  cart.evaluate_state(x0);
  EXPECT_NEAR(cart.output("H"), 122000, 1e-8);
  EXPECT_NEAR(cart.output("r"), table1.r, 1e-15 * table1.r);
  EXPECT_NEAR(cart.output("tau"), -106.7 * kDeg, 1e-15);
  EXPECT_NEAR(cart.output("delta"), -22.3 * kDeg, 1e-15);
  EXPECT_NEAR(cart.output("V"), 7435.5, 1e-15 * 7435.5);
  EXPECT_NEAR(cart.output("gamma"), -1.43 * kDeg, 1e-15);
  EXPECT_NEAR(cart.output("chi"), 70.75 * kDeg, 1e-15);
  // The heading error that sets bank_sign0 = +1 (docs/horus.md): +1.62 deg.
  EXPECT_NEAR(cart.output("chi_e") / kDeg, 1.62, 0.005);
}

TEST(Cartesian, InterfaceIsTheSphericalModels) {
  const Evaluator sph("horus.ode"), cart("horus_cartesian.ode");
  const KernelInfo &a = sph.info(), &b = cart.info();
  EXPECT_EQ(b.state_names, (std::vector<std::string>{"x", "y", "z", "vx", "vy", "vz", "Q"}));
  ASSERT_EQ(b.params.size(), a.params.size());
  for (std::size_t i = 0; i < a.params.size(); ++i) {
    EXPECT_EQ(b.params[i].name, a.params[i].name);
    EXPECT_EQ(b.params[i].size, a.params[i].size) << a.params[i].name;
    EXPECT_EQ(b.params[i].offset, a.params[i].offset) << a.params[i].name;
  }
  EXPECT_EQ(b.default_params, a.default_params);
  EXPECT_EQ(b.table_names, a.table_names);
  EXPECT_EQ(b.mode_names, a.mode_names);
  EXPECT_EQ(b.default_modes, a.default_modes);
  ASSERT_EQ(b.events.size(), a.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(b.events[i].name, a.events[i].name);
    EXPECT_EQ(b.events[i].direction, a.events[i].direction) << a.events[i].name;
    ASSERT_EQ(b.events[i].actions.size(), a.events[i].actions.size()) << a.events[i].name;
    for (std::size_t j = 0; j < a.events[i].actions.size(); ++j)
      EXPECT_EQ(b.events[i].actions[j].kind, a.events[i].actions[j].kind) << a.events[i].name;
    EXPECT_EQ(b.events[i].has_finder, a.events[i].has_finder) << a.events[i].name;
  }
  ASSERT_EQ(b.n_piecewise, a.n_piecewise);
  for (int i = 0; i < a.n_piecewise; ++i)
    EXPECT_EQ(b.piecewise[static_cast<std::size_t>(i)].breakpoints,
              a.piecewise[static_cast<std::size_t>(i)].breakpoints);
  EXPECT_EQ(cart.piecewise_on("H"), sph.piecewise_on("H"));
  EXPECT_EQ(cart.piecewise_on("Mach"), sph.piecewise_on("Mach"));
  EXPECT_EQ(cart.piecewise_on("d"), sph.piecewise_on("d"));
  // Every output of horus.ode, and the spherical state.
  const std::set<std::string> outputs(b.output_names.begin(), b.output_names.end());
  for (const auto& o : a.output_names) EXPECT_TRUE(outputs.count(o)) << o;
  for (const char* o : {"r", "tau", "delta", "V", "gamma", "chi"}) EXPECT_TRUE(outputs.count(o)) << o;
}

// ---- Flights ------------------------------------------------------------------

struct Flight {
  std::string outcome;
  double t = 0;
  CartesianState x{};
  std::int64_t gstops_piecewise = 0, gstops_table = 0;
  // The log: user events by name; G-stops by the crossed breakpoint or knot.
  struct Entry {
    std::string what;
    double t;
  };
  std::vector<Entry> log;
};

Flight fly(const Kernel<double>& kernel, double tol) {
  const KernelInfo& info = kernel.info();
  const auto nodes = [&](const char* name) { return default_nodes_increasing(info, name); };
  TaylorOptions<double> opts;
  opts.tol_abs = opts.tol_rel = tol;
  TaylorIntegrator<double> ti(kernel, opts);
  ti.set_table("alpha_profile", tables::pchip_table(nodes("E_nodes"), nodes("alpha_nodes")));
  ti.set_table("sigma_profile", tables::pchip_table(nodes("E_nodes"), nodes("sigma_nodes")));
  // bank_sign0 = +1: the heading error at entry is positive (InitialStateIsTable1).
  const auto r = ti.propagate_until(3000.0);
  Flight out;
  out.outcome = ti.outcome(r);
  out.t = ti.time();
  std::copy(ti.state().data(), ti.state().data() + 7, out.x.begin());
  out.gstops_piecewise = ti.gstop_count(EventKind::piecewise);
  out.gstops_table = ti.gstop_count(EventKind::table);
  for (const auto& e : ti.event_log()) {
    std::string what = ti.event_name(e);
    if (e.kind == EventKind::piecewise) {
      const auto& bp = info.piecewise[static_cast<std::size_t>(e.index)].breakpoints;
      what = "piecewise " + std::to_string(bp[static_cast<std::size_t>(std::min(e.from, e.to))]);
    } else if (e.kind == EventKind::table) {
      what += " knot " + std::to_string(std::min(e.from, e.to));
    }
    out.log.push_back({what + (e.crossing > 0 ? " up" : e.crossing < 0 ? " down" : ""), e.t});
  }
  return out;
}

TEST(Cartesian, FliesTheSphericalModelsFlight) {
  const auto sph_kernel = make_interpreter<double>(load_model_file(model_path("horus.ode")));
  const auto cart_kernel = generated::horus_cartesian::make_kernel<double>();
  const Flight s = fly(*sph_kernel, 1e-13), c = fly(*cart_kernel, 1e-13);
  EXPECT_EQ(s.outcome, "taem");
  EXPECT_EQ(c.outcome, "taem");
  EXPECT_EQ(c.gstops_piecewise, s.gstops_piecewise);
  EXPECT_EQ(c.gstops_table, s.gstops_table);
  // The same events (4 reversals, taem) and G-stops in the same order.
  ASSERT_EQ(c.log.size(), s.log.size());
  int reversals = 0;
  double worst_dt = 0;
  for (std::size_t i = 0; i < s.log.size(); ++i) {
    EXPECT_EQ(c.log[i].what, s.log[i].what) << i;
    worst_dt = std::max(worst_dt, std::abs(c.log[i].t - s.log[i].t));
    reversals += s.log[i].what.rfind("reversal_", 0) == 0;
  }
  EXPECT_EQ(reversals, 4);

  // The final state, converted here.
  const State a = to_spherical(c.x);
  const State b{s.x[0], s.x[1], s.x[2], s.x[3], s.x[4], s.x[5], s.x[6]};
  const double diff[7] = {rel(a.r, b.r),         rel(a.tau, b.tau), rel(a.delta, b.delta), rel(a.V, b.V),
                          rel(a.gamma, b.gamma), rel(a.chi, b.chi), rel(a.Q, b.Q)};
  Evaluator sph("horus.ode"), cart("horus_cartesian.ode");
  sph.evaluate(b);
  cart.evaluate_state(c.x);
  const double rel_H = rel(cart.output("H"), sph.output("H"));
  std::printf(
      "Cartesian vs spherical: taem at t = %.9f s (%+.1e s); relative differences: H %.1e, r %.1e, tau %.1e, "
      "delta %.1e, V %.1e, gamma %.1e, chi %.1e, Q %.1e; event and G-stop times within %.1e s\n",
      s.t, c.t - s.t, rel_H, diff[0], diff[1], diff[2], diff[3], diff[4], diff[5], diff[6], worst_dt);
  // Observed (tol 1e-13, both integrated to ~1e-13 per step): t 4.2e-11 s
  // apart; relative H 1.7e-13, r 7.3e-16, tau 3.4e-15, delta 9.3e-15,
  // V 3.5e-13, gamma 6.4e-13, chi 6.9e-13, Q 1.7e-15; event and G-stop times
  // within 8.9e-11 s. Bounds a few times larger.
  EXPECT_NEAR(c.t, s.t, 1e-9);
  EXPECT_LT(worst_dt, 1e-9);
  EXPECT_LT(rel_H, 5e-12);
  for (int i = 0; i < 7; ++i) EXPECT_LT(diff[i], 5e-12) << i;
  // The model's own spherical outputs at the end: the test's conversion.
  EXPECT_NEAR(cart.output("r"), a.r, 1e-15 * a.r);
  EXPECT_NEAR(cart.output("tau"), a.tau, 1e-15);
  EXPECT_NEAR(cart.output("delta"), a.delta, 1e-15);
  EXPECT_NEAR(cart.output("V"), a.V, 1e-15 * a.V);
  EXPECT_NEAR(cart.output("gamma"), a.gamma, 1e-15);
  EXPECT_NEAR(cart.output("chi"), a.chi, 1e-15);
  EXPECT_NEAR(cart.output("d"), 0.75 * kDeg, 1e-12);

  // The interpreter flies the Cartesian model as its generated kernel does.
  const auto cart_interp = make_interpreter<double>(load_model_file(model_path("horus_cartesian.ode")));
  const Flight ci = fly(*cart_interp, 1e-13);
  EXPECT_EQ(ci.outcome, "taem");
  ASSERT_EQ(ci.log.size(), c.log.size());
  // Observed: bit for bit (the same recurrences).
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(ci.x[i], c.x[i], 1e-12 * std::abs(c.x[i])) << i;
}

}  // namespace
}  // namespace taylorc::horus_test
