// models/horus_wind.ode: zero wind reproduces models/horus.ode; with wind,
// the airspeed, the attitude angles and the aerodynamic accelerations in the
// groundspeed trajectory frame against a direct rotation-matrix evaluation of
// Eq. 41-48 (horus-model.md §9) written here with Eigen.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "tests/horus/horus_eval.hpp"

namespace taylorc::horus_test {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// horus-model.md §9.
Matrix3d Cx(double t) {
  const double c = std::cos(t), s = std::sin(t);
  Matrix3d m;
  m << 1, 0, 0, 0, c, s, 0, -s, c;
  return m;
}
Matrix3d Cy(double t) {
  const double c = std::cos(t), s = std::sin(t);
  Matrix3d m;
  m << c, 0, -s, 0, 1, 0, s, 0, c;
  return m;
}
Matrix3d Cz(double t) {
  const double c = std::cos(t), s = std::sin(t);
  Matrix3d m;
  m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

// The aerodynamic fits of horus-model.md §4 (as in test_aerodynamics.cpp).
double cd_fit(double M, double a) {
  M = std::min(M, 20.0);
  return 0.2263691983420931 - 1.1200448829770278 * a + 3.82060277866014 * a * a - 1.2818049845128834 * a * a * a +
         7.835938554874577e-05 * M - 7.210016903735905e-05 * M * M - 0.00930132668921916 * a * M -
         1.1495949088297566 * a / M + 0.9685938609863197 * a * a / M + 2.1357501958152123 * a / (M * M);
}
double cl_fit(double M, double a) {
  M = std::min(M, 20.0);
  const double phi = 2.8576536373473083 * a - 1.5252966962411383 * a / (M + 0.17782537687331945);
  return 2.899019114475888 - 0.039803057576927266 * M - 99.82010914429168 / (M + 39.58751668518861) +
         (0.11366213444156316 + 1.0181491486244743 / (M - 0.5506497871443263)) * std::sin(phi) +
         (-0.5765542590764162 + 0.0025550302955731547 * M + 0.38295780959931924 / (M + 4.589614274383411)) *
             std::cos(phi);
}

struct Direct {
  double V_A, gamma_A, chi_A, alpha_A, beta_A, sigma_A, Mach;
  Vector3d f_TG;  // (f_D,TG, f_S,TG, f_L,TG)
  double f_D, f_L;
};

// Eq. 41-48 at groundspeed state (V, gamma, chi), wind w (NED), commanded
// alpha_G, sigma_G, with density rho and speed of sound a.
Direct direct(double V, double gamma, double chi, const Vector3d& w, double alpha_G, double sigma_G, double rho,
              double a) {
  Direct out{};
  const Vector3d VG(V * std::cos(chi) * std::cos(gamma), V * std::sin(chi) * std::cos(gamma), -V * std::sin(gamma));
  const Vector3d VA = VG - w;
  out.V_A = VA.norm();
  out.gamma_A = std::asin(-VA(2) / out.V_A);
  out.chi_A = std::atan2(VA(1), VA(0));
  const Matrix3d T = Cy(gamma) * Cz(chi - out.chi_A) * Cy(-out.gamma_A);
  const Matrix3d C = Cy(alpha_G) * Cx(-sigma_G) * T;  // C_B,TA, Eq. 43
  const double sin_beta = C(1, 0), cos_beta = std::hypot(C(1, 1), C(1, 2));
  out.beta_A = std::asin(sin_beta);
  out.alpha_A = std::asin(C(2, 0) / cos_beta);
  const double s_sA = -C(1, 2) / cos_beta, c_sA = C(1, 1) / cos_beta;
  out.sigma_A = std::atan2(s_sA, c_sA);
  out.Mach = out.V_A / a;
  const double k = rho * out.V_A * out.V_A * 110.0 / (2 * 26029.0);
  out.f_D = -cd_fit(out.Mach, out.alpha_A) * k;
  out.f_L = -cl_fit(out.Mach, out.alpha_A) * k;
  out.f_TG = T * Cx(out.sigma_A) * Vector3d(out.f_D, 0, out.f_L);  // Eq. 48
  return out;
}

class Wind : public ::testing::Test {
 protected:
  Wind() : plain("horus.ode"), wind("horus_wind.ode") {
    for (Evaluator* e : {&plain, &wind}) {
      e->set_table("alpha_profile", tables::pchip_table(vec({5.219e5, 1.2e7, 2.2e7, 2.884e7}),
                                                        vec({16 * kDeg, 38 * kDeg, 36 * kDeg, 40 * kDeg})));
      e->set_table("sigma_profile", tables::pchip_table(vec({5.219e5, 1.2e7, 2.2e7, 2.884e7}),
                                                        vec({50 * kDeg, 70 * kDeg, 65 * kDeg, 5 * kDeg})));
    }
  }
  static Eigen::VectorXd vec(std::initializer_list<double> v) {
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    Eigen::Index i = 0;
    for (double a : v) out[i++] = a;
    return out;
  }
  void constant_wind(const Vector3d& w) {
    wind.set_table("wind_north", constant_table(w(0)));
    wind.set_table("wind_east", constant_table(w(1)));
    wind.set_table("wind_down", constant_table(w(2)));
  }
  // Compares the model with the direct evaluation at state x.
  void expect_direct(const State& x, const Vector3d& w, double tol) {
    wind.evaluate(x);
    const Direct d = direct(x.V, x.gamma, x.chi, w, wind.output("alpha"), wind.output("sigma"), wind.output("rho"),
                            wind.output("a_sound"));
    EXPECT_NEAR(wind.output("V_A"), d.V_A, tol * d.V_A);
    EXPECT_NEAR(wind.output("Mach"), d.Mach, tol * d.Mach);
    EXPECT_NEAR(wind.output("gamma_A"), d.gamma_A, tol);
    EXPECT_NEAR(wind.output("chi_A"), d.chi_A, tol);
    EXPECT_NEAR(wind.output("alpha_A"), d.alpha_A, tol);
    EXPECT_NEAR(wind.output("beta_A"), d.beta_A, tol);
    EXPECT_NEAR(wind.output("sigma_A"), d.sigma_A, tol);
    EXPECT_NEAR(wind.output("f_D"), d.f_D, tol * std::abs(d.f_D));
    EXPECT_NEAR(wind.output("f_L"), d.f_L, tol * std::abs(d.f_L));
    const double scale = d.f_TG.norm();
    EXPECT_NEAR(wind.output("f_D_TG"), d.f_TG(0), tol * scale);
    EXPECT_NEAR(wind.output("f_S_TG"), d.f_TG(1), tol * scale);
    EXPECT_NEAR(wind.output("f_L_TG"), d.f_TG(2), tol * scale);
    // Constraints use the airspeed.
    EXPECT_NEAR(wind.output("q_bar"), 0.5 * wind.output("rho") * d.V_A * d.V_A, tol * wind.output("q_bar"));
    EXPECT_NEAR(wind.output("n_g"), std::hypot(d.f_D, d.f_L) / kG0, tol * wind.output("n_g"));
  }
  Evaluator plain, wind;
};

const State kStates[] = {
    State::at_altitude(122000, -106.7 * kDeg, -22.3 * kDeg, 7435.5, -1.43 * kDeg, 70.75 * kDeg),
    State::at_altitude(95000, -95 * kDeg, -15 * kDeg, 7300, -0.8 * kDeg, 65 * kDeg),
    State::at_altitude(70000, -80 * kDeg, -8 * kDeg, 5200, -0.3 * kDeg, 55 * kDeg),
    State::at_altitude(48000, -62 * kDeg, 1 * kDeg, 2600, -2 * kDeg, 35 * kDeg),
    State::at_altitude(30000, -55 * kDeg, 4 * kDeg, 900, -5 * kDeg, -20 * kDeg),
};

TEST_F(Wind, ZeroWindReproducesTheModelWithoutWind) {
  constexpr int K = 8;
  const char* states[] = {"r", "tau", "delta", "V", "gamma", "chi", "Q"};
  for (double s0 : {1.0, -1.0})
    for (const State& x : kStates) {
      plain.set_param("bank_sign0", s0);
      wind.set_param("bank_sign0", s0);
      plain.evaluate(x, K);
      wind.evaluate(x, K);
      for (const char* s : states) {
        // Derivatives to 1e-13 relative.
        const double a = plain.derivative(s), b = wind.derivative(s);
        EXPECT_NEAR(b, a, 1e-13 * std::abs(a)) << s;
        // All Taylor coefficients to order K.
        double m = 0;
        for (int k = 1; k <= K; ++k) m = std::max(m, std::abs(plain.state_coefficient(s, k)));
        for (int k = 1; k <= K; ++k)
          EXPECT_NEAR(wind.state_coefficient(s, k), plain.state_coefficient(s, k), 1e-12 * m) << s << " k=" << k;
      }
      for (const char* o : {"Mach", "q_c", "n_g", "q_bar", "f_D_TG", "f_S_TG", "f_L_TG", "E", "d", "d_dot"})
        EXPECT_NEAR(wind.output(o), plain.output(o), 1e-13 * std::abs(plain.output(o))) << o;
      EXPECT_NEAR(wind.output("alpha_A"), plain.output("alpha"), 1e-14);
      EXPECT_NEAR(wind.output("sigma_A"), plain.output("sigma"), 1e-14);
      EXPECT_NEAR(wind.output("beta_A"), 0.0, 1e-15);
      for (const auto& e : plain.info().events)
        EXPECT_NEAR(wind.event(e.name), plain.event(e.name), 1e-12 * (1 + std::abs(plain.event(e.name)))) << e.name;
    }
}

TEST_F(Wind, PureCrosswindPushesDownwind) {
  // Level flight, zero bank: the wind blows to the right of the ground track
  // at w. The airspeed turns left by dchi = atan(w / V), the drag (along
  // -V_A) gets a side component to the right, f_S,TG = -sin(dchi) f_D > 0,
  // and the sideslip is -dchi; alpha_A = alpha_G, sigma_A = 0.
  wind.set_table("sigma_profile", constant_table(0.0));
  const State x = State::at_altitude(60000, -75 * kDeg, -5 * kDeg, 4000, 0.0, 60 * kDeg);
  for (double w : {10.0, 50.0, -80.0}) {
    const Vector3d right(-std::sin(x.chi), std::cos(x.chi), 0);
    constant_wind(w * right);
    wind.evaluate(x);
    const double dchi = std::atan2(w, x.V), fD = wind.output("f_D");
    EXPECT_NEAR(x.chi - wind.output("chi_A"), dchi, 1e-14);
    EXPECT_NEAR(wind.output("V_A"), std::hypot(x.V, w), 1e-10);
    EXPECT_NEAR(wind.output("f_S_TG"), -std::sin(dchi) * fD, 1e-13 * std::abs(fD));
    EXPECT_GT(wind.output("f_S_TG") * w, 0);  // downwind
    EXPECT_NEAR(wind.output("f_D_TG"), std::cos(dchi) * fD, 1e-13 * std::abs(fD));
    EXPECT_NEAR(wind.output("f_L_TG"), wind.output("f_L"), 1e-13 * std::abs(fD));
    EXPECT_NEAR(wind.output("beta_A"), -dchi, 1e-14);
    EXPECT_NEAR(wind.output("alpha_A"), wind.output("alpha"), 1e-14);
    EXPECT_NEAR(wind.output("sigma_A"), 0.0, 1e-14);
    expect_direct(x, w * right, 1e-13);
  }
}

TEST_F(Wind, CrosswindInClimbingBankedFlightEqualsTheRotationMatrices) {
  for (const State& x : kStates) {
    const Vector3d right(-std::sin(x.chi), std::cos(x.chi), 0);
    for (double w : {30.0, -120.0}) {
      constant_wind(w * right);
      for (double s0 : {1.0, -1.0}) {
        wind.set_param("bank_sign0", s0);
        expect_direct(x, w * right, 1e-12);
        // Size: a side component of order f_D w / V on top of f_L sin(sigma_A).
        const double fS_bank = wind.output("f_L") * std::sin(wind.output("sigma_A"));
        EXPECT_LT(std::abs(wind.output("f_S_TG") - fS_bank),
                  3 * std::abs(w) / x.V * std::hypot(wind.output("f_D"), wind.output("f_L")));
      }
    }
  }
}

TEST_F(Wind, GeneralWindEqualsTheRotationMatrices) {
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const State& x : kStates)
    for (int i = 0; i < 4; ++i) {
      const Vector3d w(150 * u(gen), 150 * u(gen), 20 * u(gen));
      constant_wind(w);
      expect_direct(x, w, 1e-12);
    }
}

TEST_F(Wind, HeadwindRaisesAirspeedAlongTheTrack) {
  const State x = State::at_altitude(50000, -65 * kDeg, 0, 3000, 0.0, 40 * kDeg);
  const Vector3d head(-std::cos(x.chi), -std::sin(x.chi), 0);
  constant_wind(100 * head);
  wind.evaluate(x);
  EXPECT_NEAR(wind.output("V_A"), 3100, 1e-10);
  EXPECT_NEAR(wind.output("Mach"), 3100 / wind.output("a_sound"), 1e-12);
  EXPECT_NEAR(wind.output("chi_A"), x.chi, 1e-14);
  EXPECT_NEAR(wind.output("f_S_TG"), wind.output("f_L") * std::sin(wind.output("sigma")), 1e-12);
  EXPECT_NEAR(wind.output("q_bar"), 0.5 * wind.output("rho") * 3100 * 3100, 1e-9);
  expect_direct(x, 100 * head, 1e-13);
}

TEST_F(Wind, WindTablesAreSplinesOfAltitude) {
  // Knots every 2 km, natural cubic splines; the model reads each at H.
  std::mt19937 gen(7);
  std::normal_distribution<double> n(0, 20);
  Eigen::VectorXd z(76), wn(76), we(76), wd(76);
  for (int i = 0; i < 76; ++i) {
    z[i] = 2000.0 * i;
    wn[i] = n(gen);
    we[i] = n(gen);
    wd[i] = 0.1 * n(gen);
  }
  const auto tn = tables::natural_spline_table(z, wn), te = tables::natural_spline_table(z, we),
             td = tables::natural_spline_table(z, wd);
  wind.set_table("wind_north", tn);
  wind.set_table("wind_east", te);
  wind.set_table("wind_down", td);
  for (const auto& t : wind.info().tables)
    if (t.name.rfind("wind_", 0) == 0) {
      EXPECT_EQ(t.arg_var, wind.output_var("H"));
    }
  for (double H : {1234.0, 33333.0, 77777.7, 121000.0, 149999.0, 151000.0}) {
    const State x = State::at_altitude(H, -70 * kDeg, -4 * kDeg, 5000, -1 * kDeg, 50 * kDeg);
    wind.evaluate(x);
    const double h = wind.output("H");
    const Vector3d w(tn.evaluate(h), te.evaluate(h), td.evaluate(h));
    expect_direct(x, w, 1e-12);
  }
}

}  // namespace
}  // namespace taylorc::horus_test
