// Whole flights: the reference trajectory, convergence in the tolerance,
// determinism, the wind file round trip, maxima and violations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "apps/reentry/commands.hpp"
#include "apps/reentry/flight.hpp"
#include "apps/reentry/kernels.hpp"
#include "apps/reentry/optimize.hpp"
#include "apps/reentry/report.hpp"
#include "apps/reentry/step_maxima.hpp"
#include "tests/reentry/reentry_support.hpp"

namespace taylorc::reentry {
namespace {

using testing::kModels;
using testing::wind_of_seed;

const Simulator& simulator(Backend b, bool wind) {
  return testing::cached_simulator(b, wind ? testing::Model::wind : testing::Model::plain);
}

FlightResult fly(Backend b, double tol, std::optional<WindSamples> wind = std::nullopt,
                 Profile profile = reference_profile(), double csv_dt = 0) {
  FlightSpec spec;
  spec.profile = profile;
  spec.tol = tol;
  spec.wind = std::move(wind);
  spec.csv_dt = csv_dt;
  return simulator(b, spec.wind.has_value()).fly(spec);
}

RunContext context(const FlightResult&, const Simulator& sim, const Profile& p) {
  RunContext c;
  c.model = sim.has_wind() ? "horus_wind" : "horus";
  c.backend = "cpp";
  c.tol = 1e-10;
  c.profile = p;
  c.energy_nodes = sim.energy_nodes();
  return c;
}

TEST(Reference, EndsAtTaemWithinTheConstraints) {
  const FlightResult r = fly(Backend::cpp, 1e-10);
  std::printf(
      "reference: %s at t = %.4f s, H = %.3f m, Mach %.5f, Q = %.6e; q_c %.1f, n_g %.4f, q_bar %.1f; %zu reversals\n",
      r.outcome.c_str(), r.t, r.H, r.mach, r.state[6], r.q_c.value, r.n_g.value, r.q_bar.value, r.reversals.size());
  EXPECT_EQ(r.outcome, "taem");
  EXPECT_TRUE(r.terminal);
  EXPECT_TRUE(r.violations.empty());
  EXPECT_NEAR(r.H, 25000, 3000);
  EXPECT_NEAR(r.mach, 2.65, 0.01);  // the optimisation's Mach margin
  EXPECT_NEAR(r.d, 0.75 * kDeg, 1e-12);
  EXPECT_GE(r.reversals.size(), 2u);
  EXPECT_TRUE(std::is_sorted(r.reversals.begin(), r.reversals.end()));
  EXPECT_EQ(r.bank_sign0, 1);  // chi_e = +1.62 deg at entry
  // The margin of the optimisation (2 %), not just the limits.
  EXPECT_LE(r.q_c.value, kHeatFluxLimit * 0.98 * (1 + 1e-5));  // rounded nodes: on the margin
  EXPECT_LE(r.n_g.value, kLoadLimit * 0.98 * (1 + 1e-5));
  EXPECT_LE(r.q_bar.value, kDynPressureLimit * 0.98);
  EXPECT_EQ(r.max_method, MaxMethod::step_polynomials);
  EXPECT_GT(r.q_c.t, 0);
  EXPECT_LT(r.q_c.t, r.t);
  // The G-stops of a flight: 9 atmosphere boundaries x 3 definitions, Mach 20 twice,
  // the dead band twice; 5 nodes of each control table.
  EXPECT_EQ(r.gstops_piecewise, 31);
  EXPECT_EQ(r.gstops_table, 10);
  // Their log (reentry compare's marks): the breakpoint as printed by
  // "%g" (z_3 = r0 h3 / (r0 - h3) = 32161.90 m), the knot from 1.
  std::map<std::string, int> what;
  for (const LoggedGStop& g : r.gstops) ++what[g.what];
  EXPECT_EQ(r.gstops.size(), 41u);
  EXPECT_EQ(what["H = 86000 (piecewise 0)"], 1);
  EXPECT_EQ(what["H = 32161.9 (piecewise 2)"], 1);
  EXPECT_EQ(what["alpha_profile knot 5"], 1);
  const auto c = constraint_values(r, 0.02);
  for (double v : c) EXPECT_LE(v, 1e-5);
}

TEST(Reference, ModelDefaultProfileAlsoReachesTaem) {
  const Simulator& sim = simulator(Backend::cpp, false);
  const FlightResult r = fly(Backend::cpp, 1e-10, std::nullopt, sim.default_profile());
  EXPECT_EQ(r.outcome, "taem");
  EXPECT_NEAR(r.H, 27019, 5);  // tests/horus: the heyoka profile, taem at 27.0 km, Mach 2.61
  EXPECT_NEAR(r.mach, 2.6116, 1e-3);
  EXPECT_EQ(r.reversals.size(), 4u);
  EXPECT_NEAR(r.q_c.value, 529.8e3, 0.1e3);
  EXPECT_NEAR(r.q_bar.value, 1e4, 0.01);
  // The reference profile has less heat load.
  EXPECT_LT(fly(Backend::cpp, 1e-10).state[6], r.state[6]);
}

// Final states converge as the tolerance tightens: each tolerance's
// relative difference from tol 1e-15 is within a small multiple of it.
void expect_convergence(std::optional<WindSamples> wind) {
  const FlightResult ref = fly(Backend::cpp, 1e-15, wind);
  double last = 1.0;
  for (double tol : {1e-8, 1e-10, 1e-12}) {
    const FlightResult r = fly(Backend::cpp, tol, wind);
    EXPECT_EQ(r.outcome, "taem");
    double diff = std::fabs(r.t - ref.t) / ref.t;
    for (int i = 0; i < 7; ++i) diff = std::max(diff, std::fabs(r.state[i] - ref.state[i]) / std::fabs(ref.state[i]));
    std::printf("tol %g: max relative difference from tol 1e-15: %.3e (%lld steps, order %d)\n", tol, diff,
                static_cast<long long>(r.steps), r.order);
    EXPECT_LE(diff, 300 * tol) << tol;
    EXPECT_LT(diff, last) << tol;
    last = diff;
  }
}

TEST(Convergence, FinalStatesConvergeWithTheTolerance) { expect_convergence(std::nullopt); }
TEST(Convergence, WithWindToo) { expect_convergence(wind_of_seed(1)); }

TEST(Determinism, SameInputsGiveTheSameJson) {
  const Simulator& sim = simulator(Backend::cpp, true);
  const WindSamples w = wind_of_seed(5);
  const auto json = [&] {
    const FlightResult r = fly(Backend::cpp, 1e-10, w);
    return json_report(r, context(r, sim, reference_profile())).dump();
  };
  const std::string a = json(), b = json();
  EXPECT_EQ(a, b);
  EXPECT_GT(a.size(), 500u);
}

TEST(Determinism, ExportedWindFlightIsBitIdentical) {
  const WindSamples w = wind_of_seed(8);
  const std::string path = std::string(::testing::TempDir()) + "/reentry_export_8.csv";
  write_wind_csv(w, path);
  const FlightResult a = fly(Backend::cpp, 1e-10, w), b = fly(Backend::cpp, 1e-10, read_wind_csv(path));
  const Simulator& sim = simulator(Backend::cpp, true);
  EXPECT_EQ(json_report(a, context(a, sim, reference_profile())).dump(),
            json_report(b, context(b, sim, reference_profile())).dump());
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.state, b.state);
}

TEST(Backends, JitAndInterpreterAgreeWithCpp) {
  const FlightResult c = fly(Backend::cpp, 1e-10), j = fly(Backend::jit, 1e-10);
  EXPECT_EQ(c.outcome, j.outcome);
  EXPECT_EQ(c.steps, j.steps);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(c.state[i], j.state[i], 1e-12 * std::fabs(c.state[i]) + 1e-15) << i;
  const FlightResult w1 = fly(Backend::cpp, 1e-10, wind_of_seed(2)), w2 = fly(Backend::jit, 1e-10, wind_of_seed(2));
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(w1.state[i], w2.state[i], 1e-12 * std::fabs(w1.state[i]) + 1e-15) << i;
}

TEST(Wind, ZeroWindProfileFliesLikeNoWind) {
  WindSamples zero;
  zero.alt_m = {0.0, 150000.0};
  for (auto& c : zero.v) c = {0.0, 0.0};
  const FlightResult a = fly(Backend::cpp, 1e-12), b = fly(Backend::cpp, 1e-12, zero);
  EXPECT_EQ(b.outcome, "taem");
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(a.state[i], b.state[i], 1e-10 * std::fabs(a.state[i]) + 1e-12) << i;
  // A real profile moves the end point and adds the knots' G-stops.
  const FlightResult w = fly(Backend::cpp, 1e-10, wind_of_seed(1));
  EXPECT_GT(w.gstops_table, a.gstops_table + 3 * 40);  // 2-km knots from 122 to ~27 km
  EXPECT_GT(std::fabs(w.H - a.H), 10.0);
}

// The maxima from the step polynomials are at least the maxima of a dense
// sampling of the same flight, and close to them.
TEST(Maxima, StepPolynomialMaximaBoundDenseSamples) {
  const FlightResult r = fly(Backend::cpp, 1e-10, std::nullopt, reference_profile(), 0.05);
  double qc = 0, ng = 0, qb = 0;
  for (const Sample& s : r.samples) {
    qc = std::max(qc, s.q_c);
    ng = std::max(ng, s.n_g);
    qb = std::max(qb, s.q_bar);
  }
  EXPECT_GE(r.q_c.value, qc * (1 - 1e-12));
  EXPECT_GE(r.n_g.value, ng * (1 - 1e-12));
  EXPECT_GE(r.q_bar.value, qb * (1 - 1e-12));
  EXPECT_NEAR(r.q_c.value, qc, 1e-5 * qc);
  EXPECT_NEAR(r.n_g.value, ng, 1e-5 * ng);
  EXPECT_NEAR(r.q_bar.value, qb, 1e-5 * qb);
}

// The recorder's shortcuts (step_maxima.hpp) on random step polynomials,
// against a fine grid: upper_bound() is above every value, and monotone()
// only where p' has one sign at every grid point; a hump is no monotone
// polynomial, and its maximum is found.
TEST(Maxima, StepPolynomialShortcutsHoldOnAGrid) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
  constexpr int K = 12;
  int monotone = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    double c[K + 1];
    const double decay = 0.1 + 0.08 * (trial % 10);
    for (int k = 0; k <= K; ++k) c[k] = coefficient(rng) * std::pow(decay, k);
    const detail::UnitPolynomial p(c, K, 0.5 + 0.25 * (trial % 7));
    const double bound = p.upper_bound();
    bool rises = false, falls = false;
    for (int i = 0; i <= 200; ++i) {
      const double u = i / 200.0;
      EXPECT_LE(p.value(u), bound);
      rises = rises || p.slope(u) > 0.0;
      falls = falls || p.slope(u) < 0.0;
    }
    EXPECT_LE(detail::polynomial_max(p).first, bound);
    if (!p.monotone()) continue;
    ++monotone;
    EXPECT_FALSE(rises && falls) << "trial " << trial;
  }
  EXPECT_GT(monotone, 100);                 // the shortcut is taken
  EXPECT_LT(monotone, 900);                 // and not always
  const double hump[3] = {0.0, 1.0, -1.0};  // u (1 - u): 1/4 at u = 1/2
  const detail::UnitPolynomial q(hump, 2, 1.0);
  EXPECT_FALSE(q.monotone());
  const auto [v, s] = detail::polynomial_max(q);
  EXPECT_NEAR(s, 0.5, 1e-12);
  EXPECT_NEAR(v, 0.25, 1e-15);
}

// The bisection of p' several halvings at a time ends on the number the
// plain one-at-a-time bisection ends on (the recorded maxima depend on its
// last bit), and on the critical point of a known quadratic.
TEST(Maxima, BisectionSeveralHalvingsAtATimeIsThePlainBisection) {
  const auto plain = [](const double* dq, int K, double a, double b) {
    const auto slope = [&](double u) {
      double s = dq[K - 1];
      for (int k = K - 2; k >= 0; --k) s = s * u + dq[k];
      return s;
    };
    for (int it = 0; it < 60 && b - a > 1e-16; ++it) {
      const double m = 0.5 * (a + b);
      (slope(m) > 0.0 ? a : b) = m;
    }
    return 0.5 * (a + b);
  };
  std::mt19937_64 rng(21);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20000; ++trial) {
    const int K = 2 + trial % 20;
    double c[32], dq[32];
    for (int k = 0; k <= K; ++k) c[k] = normal(rng) * std::pow(10.0, normal(rng));
    for (int k = 1; k <= K; ++k) dq[k - 1] = k * c[k];
    const detail::UnitPolynomial p(c, K, 1.0);
    const double a = 0.3 * std::abs(normal(rng));
    const double b = a + std::abs(normal(rng)) * (trial % 3 == 0 ? 1e-14 : 0.5);
    ASSERT_EQ(p.bisect_slope(dq, a, b), plain(dq, K, a, b)) << "trial " << trial;
  }
  const double hump[3] = {0.0, 0.6, -1.0};  // 0.6 u - u^2: p' = 0.6 - 2 u, zero at 0.3
  const double dq[2] = {0.6, -2.0};
  EXPECT_NEAR(detail::UnitPolynomial(hump, 2, 1.0).bisect_slope(dq, 0.0, 1.0), 0.3, 1e-15);
}

// A profile that breaks the limits: every violation interval from the
// record events brackets the samples above the limit, none outside.
TEST(Violations, IntervalsMatchTheDenseSamples) {
  Profile p;
  p.alpha_deg = {30, 30, 30, 30, 30, 20};
  p.sigma_deg = {0, 20, 60, 60, 60, 50};
  const FlightResult r = fly(Backend::cpp, 1e-10, std::nullopt, p, 0.1);
  ASSERT_FALSE(r.violations.empty());
  std::map<std::string, double> limit = {{"q_c", kHeatFluxLimit}, {"n_g", kLoadLimit}, {"q_bar", kDynPressureLimit}};
  for (const auto& v : r.violations) {
    EXPECT_LT(v.t_start, v.t_end) << v.constraint;
    EXPECT_TRUE(limit.count(v.constraint));
  }
  for (const Sample& s : r.samples) {
    const std::pair<const char*, double> values[3] = {{"q_c", s.q_c}, {"n_g", s.n_g}, {"q_bar", s.q_bar}};
    for (const auto& [name, value] : values) {
      bool inside = false;
      for (const auto& v : r.violations)
        if (v.constraint == name && s.t > v.t_start + 1e-6 && s.t < v.t_end - 1e-6) inside = true;
      bool near_edge = false;
      for (const auto& v : r.violations)
        if (v.constraint == name && (std::fabs(s.t - v.t_start) < 1e-6 || std::fabs(s.t - v.t_end) < 1e-6))
          near_edge = true;
      if (near_edge) continue;
      EXPECT_EQ(inside, value > limit[name]) << name << " at t = " << s.t << ": " << value;
    }
  }
}

TEST(Csv, SamplesOnTheGridAndAtTheEnd) {
  const FlightResult r = fly(Backend::cpp, 1e-10, std::nullopt, reference_profile(), 1.0);
  ASSERT_GT(r.samples.size(), 1000u);
  EXPECT_EQ(r.samples[0].t, 0.0);
  EXPECT_EQ(r.samples[10].t, 10.0);
  EXPECT_EQ(r.samples.back().t, r.t);
  EXPECT_EQ(r.samples.size(), static_cast<std::size_t>(std::floor(r.t)) + 2);
  EXPECT_NEAR(r.samples[0].H, 122000, 1e-6);
  EXPECT_EQ(r.samples.back().H, r.H);
  // Dense output agrees with the step ends: the last sample on the grid vs
  // an integration that ends there is beyond this test; continuity is.
  for (std::size_t i = 1; i < r.samples.size(); ++i) EXPECT_LT(std::fabs(r.samples[i].H - r.samples[i - 1].H), 500.0);
}

TEST(Profile, BoundsAreChecked) {
  Profile p = reference_profile();
  EXPECT_NO_THROW(check_profile(p));
  p.alpha_deg[2] = 41;
  EXPECT_THROW(check_profile(p), std::invalid_argument);
  p = reference_profile();
  p.sigma_deg[0] = -1;
  EXPECT_THROW(check_profile(p), std::invalid_argument);
  p.sigma_deg[0] = 90.5;
  EXPECT_THROW(check_profile(p), std::invalid_argument);
  EXPECT_THROW(parse_nodes("1,2,3", "--alpha"), std::invalid_argument);
  EXPECT_THROW(parse_nodes("1,2,3,4,5,x", "--alpha"), std::invalid_argument);
  EXPECT_EQ(parse_nodes("20, 21,22,23,24,25", "--alpha")[1], 21.0);
}

TEST(Optimize, ConstraintMeasureIsContinuousAtTheTaemLowMachBoundary) {
  FlightResult taem, low;
  taem.outcome = "taem";
  taem.mach = 2.5;
  taem.d = 0.75 * kDeg;
  low.outcome = "low_mach";
  low.mach = 2.5;
  low.d = 0.75 * kDeg;
  EXPECT_NEAR(constraint_values(taem, 0.02)[3], constraint_values(low, 0.02)[3], 1e-12);
}

}  // namespace
}  // namespace taylorc::reentry
