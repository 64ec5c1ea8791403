// US76 as the models compute it (models/horus/atmosphere.ode) against the
// standard's tables (models/data/us76_*.csv) and an independent evaluation of
// the standard's formulas in their original (power-law) form.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/horus/horus_eval.hpp"

namespace taylorc::horus_test {
namespace {

constexpr double kRstar = 8314.32, kM0 = 28.9644, kG0p = 9.80665, kR0 = 6356766.0, kGammaAir = 1.4;

struct Layer {
  double h, L, T, P;  // base geopotential [m], lapse [K/m], T_b [K], P_b [Pa]
};
const std::vector<Layer> kLayers = {{0, -0.0065, 288.15, 101325},     {11000, 0, 216.65, 22632.06},
                                    {20000, 0.001, 216.65, 5474.889}, {32000, 0.0028, 228.65, 868.0187},
                                    {47000, 0, 270.65, 110.9063},     {51000, -0.0028, 270.65, 66.93887},
                                    {71000, -0.002, 214.65, 3.956420}};

double geometric_base(int b) { return kR0 * kLayers[b].h / (kR0 - kLayers[b].h); }

// The standard below 86 km, in layer b, at geometric altitude z.
struct Us76 {
  double T, P, rho, a;
};
Us76 us76_layer(int b, double z) {
  const Layer& l = kLayers[static_cast<std::size_t>(b)];
  const double h = kR0 * z / (kR0 + z);
  const double T = l.T + l.L * (h - l.h);
  const double P = l.L != 0 ? l.P * std::pow(l.T / T, kG0p * kM0 / (kRstar * l.L))
                            : l.P * std::exp(-kG0p * kM0 * (h - l.h) / (kRstar * l.T));
  return {T, P, P * kM0 / (kRstar * T), std::sqrt(kGammaAir * kRstar * T / kM0)};
}
int layer_of(double z) {
  const double h = kR0 * z / (kR0 + z);
  int b = 0;
  while (b + 1 < 7 && h >= kLayers[static_cast<std::size_t>(b + 1)].h) ++b;
  return b;
}

// Above 86 km (horus-model.md §3): sub-layers, ln(rho) fits and their
// stated maximum relative errors.
struct Fit {
  double lo, hi, max_err;
  std::vector<double> c;
};
const std::vector<Fit> kFits = {
    {86, 91, 2.5e-5, {-11.875659786437637, -0.8893586697470903, 0.00027763102700426517}},
    {91, 100, 5.0e-5, {-12.764816678909126, -1.5993375178183988, -0.049975339825286645, 0.019488746253058783}},
    {100,
     110,
     1.6e-4,
     {-14.39464526314018, -1.765580869140541, -0.05680592284946275, 0.3590585804822807, -0.767334516265569,
      0.820912540944883, -0.343320565751299}},
    {110,
     120,
     1.3e-5,
     {-16.14780224560014, -1.8431777842778025, 0.48087709047293514, -0.13673863556992913, 0.024626838287009796}},
    {120,
     150,
     1.4e-4,
     {-17.622370197768042, -3.573528646178982, 2.122655418893294, -1.5242002824075376, 0.8083560962880825,
      -0.20402748949018534}}};

double fit_rho(int j, double z_km) {
  const Fit& f = kFits[static_cast<std::size_t>(j)];
  const double u = (z_km - f.lo) / (f.hi - f.lo);
  double s = 0, p = 1;
  for (double c : f.c) {
    s += c * p;
    p *= u;
  }
  return std::exp(s);
}
double upper_T(double z) {  // km
  if (z < 91) return 186.8673;
  if (z < 110) return 263.1905 - 76.3232 * std::sqrt(1 - std::pow((z - 91) / -19.9429, 2));
  if (z < 120) return 240 + 12 * (z - 110);
  const double xi = (z - 120) * (6356.766 + 120) / (6356.766 + z);
  return 1000 - 640 * std::exp(-0.01875 * xi);
}
double upper_M(double z) {  // km, Eq. 33
  const double b0 = -0.043039489527515594, b1 = 0.15581725032415067;
  return 26.58966266791734 + 0.8222310756266112 * std::sin(b0 * z) - 2.2694202955363885 * std::cos(b0 * z) +
         0.10316197243795062 * std::sin(b1 * z) - 0.12860217057548412 * std::cos(b1 * z);
}

class Atmosphere : public ::testing::Test {
 protected:
  Atmosphere() : ev("horus.ode") { atm = ev.piecewise_on("H"); }
  // Evaluates at geometric altitude z [m] (latitude 10 deg), the atmosphere
  // branch forced to `branch` if >= 0.
  void at(double z, int branch = -1) {
    for (int i : atm) ev.force_branch(i, branch);
    ev.evaluate(State::at_altitude(z, -1.0, 10 * kDeg, 7000, -0.02, 1.2));
  }
  double T() const { return ev.output("T_atm"); }
  double P() const { return ev.output("P_atm"); }
  double rho() const { return ev.output("rho"); }
  double a() const { return ev.output("a_sound"); }
  double M() const { return ev.output("M_mol"); }
  Evaluator ev;
  std::vector<int> atm;
};

TEST_F(Atmosphere, ThreePiecewiseDefinitionsOnHWithTheLayerBreakpoints) {
  ASSERT_EQ(atm.size(), 3u);  // T_atm, ln_rho, M_mol
  std::vector<double> want;
  for (int b = 1; b < 7; ++b) want.push_back(geometric_base(b));
  for (double z : {86000., 91000., 100000., 110000., 120000.}) want.push_back(z);
  for (int i : atm) {
    const auto& bp = ev.info().piecewise[static_cast<std::size_t>(i)].breakpoints;
    ASSERT_EQ(bp.size(), want.size());
    for (std::size_t j = 0; j < bp.size(); ++j) EXPECT_NEAR(bp[j], want[j], 1e-9 * want[j]) << j;
  }
  // 84.852 km geopotential is 85.99995 km geometric: the top layer runs to 86 km.
  EXPECT_NEAR(kR0 * 84852.0 / (kR0 - 84852.0), 85999.95, 0.01);
}

TEST_F(Atmosphere, LowerTableToItsPrintedDigits) {
  const Csv t = read_csv(model_path("data/us76_lower_0_86km.csv"));
  ASSERT_EQ(t.rows.size(), 173u);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const double z = 1000 * t.value(i, "z_km");
    const int b = layer_of(z);
    SCOPED_TRACE("z = " + std::to_string(z) + " m, layer " + std::to_string(b));
    at(z);
    if (z < 86000) {
      EXPECT_EQ(ev.branch(atm[0]), b);  // the state selects the layer containing z
    } else {
      EXPECT_EQ(ev.branch(atm[0]), 7);  // 86 km itself belongs to the fits
      at(z, 6);                         // the top layer's value at its end
    }
    EXPECT_NEAR(T(), t.value(i, "T_M_K"), 6e-5);
    EXPECT_LT(rel(P(), t.value(i, "P_Pa")), 1e-6);
    EXPECT_LT(rel(rho(), t.value(i, "rho_kg_m3")), 1e-6);
    EXPECT_LT(rel(a(), std::sqrt(kGammaAir * kRstar * t.value(i, "T_M_K") / kM0)), 2e-7);
    EXPECT_EQ(M(), kM0);
  }
}

TEST_F(Atmosphere, ExactLayersEqualTheStandardsPowerLawForm) {
  for (double z : {0., 1234.5, 10999., 15000., 25000.7, 40000., 47800., 49000., 60000., 75000., 85999.})
    for (double dz : {0., 0.37}) {
      const double zz = z + dz;
      const int b = layer_of(zz);
      at(zz);
      const Us76 w = us76_layer(b, zz);
      EXPECT_LT(rel(T(), w.T), 1e-14) << zz;
      EXPECT_LT(rel(P(), w.P), 1e-12) << zz;
      EXPECT_LT(rel(rho(), w.rho), 1e-12) << zz;
      EXPECT_LT(rel(a(), w.a), 1e-14) << zz;
    }
}

TEST_F(Atmosphere, BothSidesOfEveryLayerBoundary) {
  for (int b = 1; b < 7; ++b) {
    const double zb = geometric_base(b);
    SCOPED_TRACE("layer base " + std::to_string(b));
    const Layer& l = kLayers[static_cast<std::size_t>(b)];
    // Above: the layer's own base values, exactly.
    at(zb, b);
    EXPECT_NEAR(T(), l.T, 1e-10);
    EXPECT_LT(rel(P(), l.P), 1e-12);
    const double rho_above = rho(), a_above = a();
    // Below: the layer underneath, continued to its top, meets them to the
    // standard's printed digits (its P_b are rounded to 7 digits).
    at(zb, b - 1);
    EXPECT_NEAR(T(), l.T, 1e-10);
    EXPECT_LT(rel(P(), l.P), 1e-6);
    EXPECT_LT(rel(rho(), rho_above), 1e-6);
    EXPECT_LT(rel(a(), a_above), 1e-12);
    // And the state picks the upper layer just above the base, the lower
    // just below (r -> H rounds to ~1e-9 m, so not exactly at it).
    at(zb + 1e-6);
    EXPECT_EQ(ev.branch(atm[0]), b);
    at(zb - 1e-6);
    EXPECT_EQ(ev.branch(atm[0]), b - 1);
    // 1 m either side against the standard's formulas.
    for (double dz : {-1.0, 1.0}) {
      at(zb + dz);
      const Us76 w = us76_layer(dz < 0 ? b - 1 : b, zb + dz);
      EXPECT_LT(rel(P(), w.P), 1e-12);
      EXPECT_LT(rel(T(), w.T), 5e-14);
    }
  }
}

TEST_F(Atmosphere, SwitchToTheFitsAt86km) {
  // horus-model.md §3: at 86 km rho jumps by -1.6e-5 and a by +2.2e-4 (relative).
  at(86000, 6);
  const double rho_lo = rho(), a_lo = a();
  EXPECT_LT(rel(rho_lo, 6.957824e-06), 1e-6);
  at(86000, 7);
  const double rho_hi = rho(), a_hi = a();
  EXPECT_NEAR(rho_hi / rho_lo - 1, -1.6e-5, 0.1e-5);
  EXPECT_NEAR(a_hi / a_lo - 1, 2.2e-4, 0.1e-4);
  EXPECT_EQ(T(), 186.8673);
}

TEST_F(Atmosphere, UpperTableWithinTheFitsStatedErrors) {
  const Csv t = read_csv(model_path("data/us76_upper_86_150km.csv"));
  ASSERT_EQ(t.rows.size(), 129u);
  int checked = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const double z_km = t.value(i, "z_km");
    for (int j = 0; j < 5; ++j) {
      const Fit& f = kFits[static_cast<std::size_t>(j)];
      if (z_km < f.lo || z_km > f.hi) continue;  // boundary rows: both neighbouring fits
      SCOPED_TRACE("z = " + std::to_string(z_km) + " km, fit " + std::to_string(j));
      at(1000 * z_km, 7 + j);
      ++checked;
      const double rho_t = t.value(i, "rho_kg_m3"), M_t = t.value(i, "M_kg_kmol"), T_t = t.value(i, "T_K");
      // The stated errors have 2 digits; the table prints 7 (5e-7 relative).
      EXPECT_LT(rel(rho(), rho_t), 1.05 * f.max_err + 1e-6);
      EXPECT_NEAR(M(), M_t, 0.033 + 5e-5);
      // Kinetic temperature: the standard's formulas, to the printed 4 decimals.
      // (The 91-110 km formula is used on its own sub-layers 91-100 and 100-110.)
      const double T_want = j == 3 && z_km == 110 ? 240.0 : T_t;
      EXPECT_NEAR(T(), T_want, 6e-5);
      const double m_rel = (0.033 + 5e-5) / M_t;
      EXPECT_LT(rel(a(), std::sqrt(kGammaAir * kRstar * T_t / M_t)), 0.5 * m_rel + 1e-6);
      EXPECT_LT(rel(P(), t.value(i, "P_Pa")), 1.05 * f.max_err + m_rel + 1e-6);
    }
  }
  EXPECT_EQ(checked, 129 + 4);
}

TEST_F(Atmosphere, FitsEqualTheirDefinitionOffTheGrid) {
  for (double z_km : {86.3, 90.99, 91.0, 95.7, 100.0, 104.2, 109.99, 110.0, 113.3, 119.9, 120.0, 122.0, 135.5, 149.9}) {
    int j = 0;
    while (j + 1 < 5 && z_km >= kFits[static_cast<std::size_t>(j + 1)].lo) ++j;
    at(1000 * z_km);
    EXPECT_EQ(ev.branch(atm[0]), 7 + j) << z_km;
    EXPECT_LT(rel(rho(), fit_rho(j, z_km)), 1e-13) << z_km;
    EXPECT_LT(rel(T(), upper_T(z_km)), 1e-14) << z_km;
    EXPECT_LT(rel(M(), upper_M(z_km)), 1e-14) << z_km;
    EXPECT_LT(rel(a(), std::sqrt(kGammaAir * kRstar * upper_T(z_km) / upper_M(z_km))), 1e-14) << z_km;
  }
}

TEST_F(Atmosphere, EntryAltitudeIsFinite) {
  // At entry (122 km) the 91-110 km branch's square root has no real value;
  // it is not selected, and nothing the state needs is NaN.
  at(122000);
  for (const char* name : {"T_atm", "rho", "P_atm", "a_sound", "M_mol", "Mach", "q_c", "n_g", "q_bar"})
    EXPECT_TRUE(std::isfinite(ev.output(name))) << name;
  for (const char* s : {"r", "tau", "delta", "V", "gamma", "chi", "Q"})
    EXPECT_TRUE(std::isfinite(ev.derivative(s))) << s;
}

}  // namespace
}  // namespace taylorc::horus_test
