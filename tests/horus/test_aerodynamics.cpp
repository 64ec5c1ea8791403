// The aerodynamic fits as the models compute them (models/horus/
// aerodynamics.ode) against the listed regression forms evaluated here and
// against the HORUS-2B clean table (models/data/horus_aero_clean.csv).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/horus/horus_eval.hpp"

namespace taylorc::horus_test {
namespace {

const double aD[10] = {0.2263691983420931,    -1.1200448829770278,    3.82060277866014,     -1.2818049845128834,
                       7.835938554874577e-05, -7.210016903735905e-05, -0.00930132668921916, -1.1495949088297566,
                       0.9685938609863197,    2.1357501958152123};
const double aL[14] = {2.899019114475888,   -0.039803057576927266, -99.82010914429168,  39.58751668518861,
                       0.11366213444156316, 1.0181491486244743,    -0.5506497871443263, 2.8576536373473083,
                       -1.5252966962411383, 0.17782537687331945,   -0.5765542590764162, 0.0025550302955731547,
                       0.38295780959931924, 4.589614274383411};

// horus-model.md §4, term by term as printed.
double cd_direct(double M, double a) {
  return aD[0] + aD[1] * a + aD[2] * a * a + aD[3] * a * a * a + aD[4] * M + aD[5] * M * M + aD[6] * a * M +
         aD[7] * a / M + aD[8] * a * a / M + aD[9] * a / (M * M);
}
double cl_direct(double M, double a) {
  const double phi = aL[7] * a + aL[8] * a / (M + aL[9]);
  return aL[0] + aL[1] * M + aL[2] / (M + aL[3]) + (aL[4] + aL[5] / (M + aL[6])) * std::sin(phi) +
         (aL[10] + aL[11] * M + aL[12] / (M + aL[13])) * std::cos(phi);
}

class Aero : public ::testing::Test {
 protected:
  Aero() : ev("horus.ode") {}
  // Mach M (exactly: V = M a) at altitude H, alpha [rad] from a constant control table.
  void at(double M, double alpha, double H = 60000, double sigma = 0.5) {
    ev.set_table("alpha_profile", constant_table(alpha));
    ev.set_table("sigma_profile", constant_table(sigma));
    ev.evaluate(State::at_altitude(H, -1.0, 0.1, 5000, -0.01, 1.0));
    const double a = ev.output("a_sound");
    ev.evaluate(State::at_altitude(H, -1.0, 0.1, M * a, -0.01, 1.0));
  }
  Evaluator ev;
};

TEST_F(Aero, CoefficientsEqualTheListedForms) {
  for (double M : {2.0, 2.5, 3.7, 5.0, 8.2, 12.0, 19.5})
    for (double a_deg : {15.0, 22.5, 30.0, 37.0, 40.0}) {
      const double a = a_deg * kDeg;
      at(M, a);
      EXPECT_NEAR(ev.output("Mach"), M, 1e-13 * M);
      EXPECT_NEAR(ev.output("C_D"), cd_direct(ev.output("Mach"), a), 1e-14) << M << " " << a_deg;
      EXPECT_NEAR(ev.output("C_L"), cl_direct(ev.output("Mach"), a), 1e-14) << M << " " << a_deg;
    }
}

TEST_F(Aero, AboveMach20TheCoefficientsAreThoseAtMach20) {
  const auto mach_pw = ev.piecewise_on("Mach");
  ASSERT_EQ(mach_pw.size(), 1u);
  EXPECT_EQ(ev.info().piecewise[static_cast<std::size_t>(mach_pw[0])].breakpoints, std::vector<double>{20.0});
  for (double M : {20.0, 20.5, 24.0, 27.0}) {
    at(M, 40 * kDeg, 80000);
    EXPECT_EQ(ev.branch(mach_pw[0]), 1);
    EXPECT_NEAR(ev.output("C_D"), cd_direct(20, 40 * kDeg), 1e-14);
    EXPECT_NEAR(ev.output("C_L"), cl_direct(20, 40 * kDeg), 1e-14);
    // No time dependence through Mach above 20: only alpha and rho V^2 move.
  }
  at(19.99, 40 * kDeg, 80000);
  EXPECT_EQ(ev.branch(mach_pw[0]), 0);
  EXPECT_NEAR(ev.output("C_D"), cd_direct(ev.output("Mach"), 40 * kDeg), 1e-14);
}

TEST_F(Aero, FitsMatchTheCleanTableWithinTheirStatedRmsAndMax) {
  const Csv t = read_csv(model_path("data/horus_aero_clean.csv"));
  double sum_d = 0, sum_l = 0, max_d = 0, max_l = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const double M = t.value(i, "mach"), a_deg = t.value(i, "alpha_deg");
    if (M < 2 || a_deg < 15 || a_deg > 40) continue;  // the fits' range: Mach 2-20, alpha 15-40 deg
    at(M, a_deg * kDeg);
    const double ed = ev.output("C_D") - t.value(i, "CD"), el = ev.output("C_L") - t.value(i, "CL");
    sum_d += ed * ed;
    sum_l += el * el;
    max_d = std::max(max_d, std::abs(ed));
    max_l = std::max(max_l, std::abs(el));
    ++n;
  }
  ASSERT_EQ(n, 30);  // Mach 2, 3, 5, 10, 20 x alpha 15, 20, ..., 40
  EXPECT_LE(std::sqrt(sum_d / n), 0.0054 + 5e-5);
  EXPECT_LE(max_d, 0.010 + 5e-4);
  EXPECT_LE(std::sqrt(sum_l / n), 0.0034 + 5e-5);
  EXPECT_LE(max_l, 0.008 + 5e-4);
  std::printf("C_D rms %.5f max %.5f, C_L rms %.5f max %.5f over %d cells\n", std::sqrt(sum_d / n), max_d,
              std::sqrt(sum_l / n), max_l, n);
}

TEST_F(Aero, AccelerationsAndDynamicPressure) {
  at(12.0, 33 * kDeg, 55000, 0.7);
  const double rho = ev.output("rho"), V = ev.state_coefficient("V", 0);
  const double qbar = 0.5 * rho * V * V, k = qbar * 110.0 / 26029.0;
  EXPECT_LT(rel(ev.output("q_bar"), qbar), 1e-15);
  EXPECT_LT(rel(ev.output("f_D"), -cd_direct(12.0, 33 * kDeg) * k), 1e-13);
  EXPECT_LT(rel(ev.output("f_L"), -cl_direct(12.0, 33 * kDeg) * k), 1e-13);
  // Eq. 49 without wind.
  EXPECT_LT(rel(ev.output("f_D_TG"), ev.output("f_D")), 1e-15);
  EXPECT_LT(rel(ev.output("f_S_TG"), ev.output("f_L") * std::sin(0.7)), 1e-15);
  EXPECT_LT(rel(ev.output("f_L_TG"), ev.output("f_L") * std::cos(0.7)), 1e-15);
  // Runtime vehicle data: double the mass, half the accelerations.
  ev.set_param("mass", 2 * 26029.0);
  at(12.0, 33 * kDeg, 55000, 0.7);
  EXPECT_LT(rel(ev.output("f_D"), -0.5 * cd_direct(12.0, 33 * kDeg) * k), 1e-13);
}

TEST_F(Aero, ConstraintOutputs) {
  at(15.0, 38 * kDeg, 70000, 0.3);
  const double rho = ev.output("rho"), V = ev.state_coefficient("V", 0);
  EXPECT_LT(rel(ev.output("q_c"), 5.28137e-5 / std::sqrt(0.8) * std::sqrt(rho) * std::pow(V, 3.15)), 1e-13);
  const double fd = ev.output("f_D"), fl = ev.output("f_L");
  EXPECT_LT(rel(ev.output("n_g"), std::hypot(fd, fl) / kG0), 1e-14);
  EXPECT_LT(rel(ev.event("heat_flux_limit"), ev.output("q_c") - 5.3e5), 1e-14);
  EXPECT_NEAR(ev.event("load_limit"), ev.output("n_g") - 2.5, 1e-14);
  EXPECT_LT(rel(ev.event("dynamic_pressure_limit"), ev.output("q_bar") - 1e4), 1e-14);
  // Q' = q_c.
  EXPECT_EQ(ev.derivative("Q"), ev.output("q_c"));
}

}  // namespace
}  // namespace taylorc::horus_test
