// Earth shape and gravity, the equations of motion, target geometry,
// dead band, bank reversal and terminal events of models/horus.ode against
// direct formulas and spherical-trigonometry identities.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/horus/horus_eval.hpp"

namespace taylorc::horus_test {
namespace {

const double kDeltaT = 5.0 * kDeg + 12000.0 / kRE, kTauT = -53.0 * kDeg;

// Haversine distance and initial great-circle bearing from (lat1, lon1) to (lat2, lon2).
double haversine(double lat1, double lon1, double lat2, double lon2) {
  const double s1 = std::sin((lat2 - lat1) / 2), s2 = std::sin((lon2 - lon1) / 2);
  return 2 * std::asin(std::sqrt(s1 * s1 + std::cos(lat1) * std::cos(lat2) * s2 * s2));
}
double bearing(double lat1, double lon1, double lat2, double lon2) {
  const double dl = lon2 - lon1;
  return std::atan2(std::sin(dl) * std::cos(lat2),
                    std::cos(lat1) * std::sin(lat2) - std::sin(lat1) * std::cos(lat2) * std::cos(dl));
}

class Guidance : public ::testing::Test {
 protected:
  Guidance() : ev("horus.ode") {
    ev.set_table("alpha_profile", constant_table(35 * kDeg));
    ev.set_table("sigma_profile", constant_table(60 * kDeg));
  }
  Evaluator ev;
};

const State kStates[] = {
    State::at_altitude(122000, -106.7 * kDeg, -22.3 * kDeg, 7435.5, -1.43 * kDeg, 70.75 * kDeg),
    State::at_altitude(70000, -80 * kDeg, -8 * kDeg, 5200, -0.3 * kDeg, 55 * kDeg),
    State::at_altitude(35000, -58 * kDeg, 3 * kDeg, 1400, -4 * kDeg, 20 * kDeg),
    State::at_altitude(45000, -50 * kDeg, 12 * kDeg, 2500, 1 * kDeg, -150 * kDeg),
    State::at_altitude(90000, 30 * kDeg, 60 * kDeg, 6000, -2 * kDeg, 170 * kDeg),
};

TEST_F(Guidance, ShapeAndGravity) {
  for (const State& x : kStates) {
    ev.evaluate(x);
    const double H = x.r - kRE * std::sqrt((1 - kEcc * kEcc) / (1 - kEcc * kEcc * std::pow(std::cos(x.delta), 2)));
    EXPECT_NEAR(ev.output("H"), H, 1e-8);
    const double sd = std::sin(x.delta), cd = std::cos(x.delta), q = std::pow(kRE / x.r, 2);
    EXPECT_LT(rel(ev.output("g_down"), kMu / (x.r * x.r) * (1 - 1.5 * kJ2 * q * (3 * sd * sd - 1))), 1e-15);
    EXPECT_LT(rel(ev.output("g_north"), -3 * kJ2 * kMu / (x.r * x.r) * q * sd * cd), 1e-14);
    EXPECT_LT(rel(ev.output("E"), kG0 * H + x.V * x.V / 2), 1e-15);
  }
  // Polar radius at the pole, equatorial at the equator.
  ev.evaluate(State{kRE + 1000, 0, 0, 7000, 0, 0, 0});
  EXPECT_NEAR(ev.output("H"), 1000, 1e-8);
  ev.evaluate(State{kRE * std::sqrt(1 - kEcc * kEcc) + 1000, 0, kPi / 2, 7000, 0, 0, 0});
  EXPECT_NEAR(ev.output("H"), 1000, 1e-6);
}

TEST_F(Guidance, EquationsOfMotion) {
  for (const State& x : kStates) {
    ev.evaluate(x);
    const double fd = ev.output("f_D_TG"), fs = ev.output("f_S_TG"), fl = ev.output("f_L_TG");
    const double gd = ev.output("g_down"), gn = ev.output("g_north");
    const double w = kOmega, r = x.r, V = x.V, sg = std::sin(x.gamma), cg = std::cos(x.gamma);
    const double sc = std::sin(x.chi), cc = std::cos(x.chi), sd = std::sin(x.delta), cd = std::cos(x.delta);
    EXPECT_LT(rel(ev.derivative("r"), V * sg), 1e-15);
    EXPECT_LT(rel(ev.derivative("tau"), V * sc * cg / (r * cd)), 1e-15);
    EXPECT_LT(rel(ev.derivative("delta"), V * cc * cg / r), 1e-15);
    const double Vdot = fd - gd * sg + gn * cg * cc + w * w * r * cd * (sg * cd - cg * sd * cc);
    const double gdot = (-fl - gd * cg - gn * sg * cc + 2 * w * V * cd * sc + V * V / r * cg +
                         w * w * r * cd * (cd * cg + sg * sd * cc)) /
                        V;
    const double cdot = (fs - gn * sc + 2 * w * V * (sd * cg - cd * sg * cc) +
                         V * V / r * cg * cg * std::tan(x.delta) * sc + w * w * r * cd * sd * sc) /
                        (V * cg);
    EXPECT_NEAR(ev.derivative("V"), Vdot, 1e-13 * std::abs(gd));
    EXPECT_NEAR(ev.derivative("gamma"), gdot, 1e-13 * std::abs(gd) / V);
    EXPECT_NEAR(ev.derivative("chi"), cdot, 1e-13 * std::abs(gd) / V);
  }
}

TEST_F(Guidance, DistanceAndHeadingToTarget) {
  for (const State& x : kStates) {
    ev.evaluate(x);
    EXPECT_NEAR(ev.output("d"), haversine(x.delta, x.tau, kDeltaT, kTauT), 1e-12);
    EXPECT_NEAR(ev.output("chi_T"), bearing(x.delta, x.tau, kDeltaT, kTauT), 1e-12);
    // Heading error wrapped into (-pi, pi].
    double e = std::fmod(x.chi - bearing(x.delta, x.tau, kDeltaT, kTauT), 2 * kPi);
    if (e > kPi) e -= 2 * kPi;
    if (e <= -kPi) e += 2 * kPi;
    EXPECT_NEAR(ev.output("chi_e"), e, 1e-12);
    EXPECT_LE(std::abs(ev.output("chi_e")), kPi);
    EXPECT_NEAR(ev.event("taem"), ev.output("d") - 0.75 * kDeg, 1e-15);
  }
  // The target itself and a point due north of it.
  ev.evaluate(State::at_altitude(30000, kTauT, kDeltaT - 1 * kDeg, 2000, 0, 0));
  EXPECT_NEAR(ev.output("d"), 1 * kDeg, 1e-12);
  EXPECT_NEAR(ev.output("chi_T"), 0, 1e-12);
}

TEST_F(Guidance, DistanceRateIsTheTimeDerivativeOfDistance) {
  for (const State& x : kStates) {
    ev.evaluate(x, 2);
    const double dd = ev.output("d_dot");
    // The jet differentiates d = acos(...) itself: (d)_1 = d'.
    EXPECT_NEAR(ev.output("d", 1), dd, 1e-12 * std::abs(dd));
    // And a central difference of the haversine distance along the kinematics.
    const double h = 0.01, tdot = ev.derivative("tau"), ddot = ev.derivative("delta");
    const double fd = (haversine(x.delta + h * ddot, x.tau + h * tdot, kDeltaT, kTauT) -
                       haversine(x.delta - h * ddot, x.tau - h * tdot, kDeltaT, kTauT)) /
                      (2 * h);
    EXPECT_NEAR(dd, fd, 1e-7 * std::abs(dd));
    EXPECT_EQ(ev.event("miss"), dd);
  }
}

TEST_F(Guidance, DeadBand) {
  // 23 deg up to 10 deg, linear to 15 deg at 30 deg, 15 deg beyond.
  const double d_deg[] = {2, 9.99, 10, 15, 20, 29.99, 30, 45, 80};
  const double want[] = {23, 23, 23, 21, 19, 15.004, 15, 15, 15};
  for (int i = 0; i < 9; ++i) {
    ev.evaluate(State::at_altitude(40000, kTauT - d_deg[i] * kDeg / std::cos(kDeltaT), kDeltaT, 2000, 0, 1.0));
    const double d = ev.output("d") / kDeg;
    const double w = d < 10 ? 23 : d < 30 ? 23 - 8 * (d - 10) / 20 : 15;
    EXPECT_NEAR(ev.output("chi_db") / kDeg, w, 1e-12) << d_deg[i];
    EXPECT_NEAR(w, want[i], 0.05);
  }
}

TEST_F(Guidance, BankSignAndReversal) {
  const State x = State::at_altitude(60000, -75 * kDeg, -5 * kDeg, 4500, -0.5 * kDeg, 20 * kDeg);
  const auto& minus = ev.event_info("reversal_minus");
  const auto& plus = ev.event_info("reversal_plus");
  ASSERT_EQ(minus.actions.size(), 1u);
  ASSERT_EQ(plus.actions.size(), 1u);
  EXPECT_EQ(minus.actions[0].kind, ActionInfo::Kind::AssignMode);
  EXPECT_EQ(plus.actions[0].kind, ActionInfo::Kind::AssignMode);
  for (double s0 : {1.0, -1.0})
    for (double flip : {1.0, -1.0}) {
      ev.set_param("bank_sign0", s0);
      ev.set_mode("bank_flip", flip);
      ev.evaluate(x);
      const double s = s0 * flip, chi_e = ev.output("chi_e"), db = ev.output("chi_db");
      EXPECT_EQ(ev.output("bank_sign"), s);
      EXPECT_NEAR(ev.output("sigma"), s * 60 * kDeg, 1e-15);
      // Eq. 39, -chi_e s > chi_db, split by the sign s the reversal leads to.
      EXPECT_NEAR(ev.event("reversal_minus"), -chi_e - db, 1e-15);
      EXPECT_NEAR(ev.event("reversal_plus"), chi_e - db, 1e-15);
      EXPECT_NEAR(s > 0 ? ev.event("reversal_minus") : ev.event("reversal_plus"), -chi_e * s - db, 1e-15);
      // With s = +1 the heading decreases (the bank turns the vehicle left).
      EXPECT_LT(s * ev.output("f_S_TG"), 0);
      // The actions set the mode so that s becomes -1, resp. +1.
      const auto v = ev.action_values();
      EXPECT_EQ(s0 * v.at(static_cast<std::size_t>(minus.actions[0].value)), -1.0);
      EXPECT_EQ(s0 * v.at(static_cast<std::size_t>(plus.actions[0].value)), 1.0);
    }
  // chi = 20 deg lies left of the target bearing here: chi_e < 0, and with
  // s = -1 (turning right, towards the target) no reversal is due.
  ev.set_param("bank_sign0", -1);
  ev.set_mode("bank_flip", 1);
  ev.evaluate(x);
  EXPECT_LT(ev.output("chi_e"), 0);
  EXPECT_LT(ev.event("reversal_plus"), 0);
}

TEST_F(Guidance, TerminalEventFunctions) {
  const State x = State::at_altitude(30000, -55 * kDeg, 4 * kDeg, 900, -3 * kDeg, 30 * kDeg);
  ev.evaluate(x);
  EXPECT_NEAR(ev.event("ground"), ev.output("H"), 1e-9);
  EXPECT_NEAR(ev.event("skip_out"), ev.output("H") - 150000, 1e-9);
  EXPECT_NEAR(ev.event("low_mach"), ev.output("Mach") - 2.5, 1e-14);
  EXPECT_NEAR(ev.event("taem"), ev.output("d") - 0.75 * kDeg, 1e-15);
  EXPECT_EQ(ev.event("miss"), ev.output("d_dot"));
}

TEST_F(Guidance, InitialStateIsTable1) {
  std::vector<double> x(7);
  ev.kernel().initial_state(ev.info().default_params.data(), x.data());
  const State want = State::at_altitude(122000, -106.7 * kDeg, -22.3 * kDeg, 7435.5, -1.43 * kDeg, 70.75 * kDeg);
  EXPECT_NEAR(x[0], want.r, 1e-8);
  EXPECT_EQ(x[1], want.tau);
  EXPECT_EQ(x[2], want.delta);
  EXPECT_EQ(x[3], want.V);
  EXPECT_EQ(x[4], want.gamma);
  EXPECT_EQ(x[5], want.chi);
  EXPECT_EQ(x[6], 0.0);
  ev.evaluate(want);
  EXPECT_NEAR(ev.output("H"), 122000, 1e-8);
  // Heading to the target at entry: approaching (d' < 0); heading error
  // positive, so the application starts with s = +1.
  EXPECT_LT(ev.output("d_dot"), 0);
  EXPECT_GT(ev.output("chi_e"), 0);
  std::printf("entry: d = %.4f deg, chi_T = %.4f deg, chi_e = %.4f deg, E = %.6e J/kg\n", ev.output("d") / kDeg,
              ev.output("chi_T") / kDeg, ev.output("chi_e") / kDeg, ev.output("E"));
}

}  // namespace
}  // namespace taylorc::horus_test
