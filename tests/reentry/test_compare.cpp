// The paper's accuracy experiments (experiments.md E4, E5; reentry compare):
// RKF5(6) with G-stop agrees with TSI to Table 4's ~1e-11 and without it
// only to ~1e-5 (Table 3); TSI agrees with an independent high-precision
// reference (another number type, tol 1e-18); along the no-wind flight at
// 1e-15 the non-G-stop difference jumps at the discontinuities and the
// G-stop one does not (Fig. 4); the Cartesian model agrees with the
// spherical one; every integrator of `simulate --integrator` ends its flight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "apps/reentry/commands.hpp"
#include "apps/reentry/compare.hpp"
#include "apps/reentry/flight.hpp"
#include "apps/reentry/kernels.hpp"
#include "apps/reentry/reference.hpp"
#include "runtime/kernel/scalar_math.hpp"
#include "tests/reentry/reentry_support.hpp"

namespace taylorc::reentry {
namespace {

using testing::kModels;
using testing::Model;
using testing::wind_of_seed;

// The generated (cpp) kernels.
const Simulator& simulator(Model m) { return testing::cached_simulator(Backend::cpp, m); }

// What `reentry compare` runs by default: no wind and seeds 1-4 at eps 1e-14
// with the long-double reference, and the Fig. 4 flights at 1e-15 (once).
const CompareResult& default_compare() {
  static const CompareResult r = [] {
    CompareSpec spec;
    for (std::uint64_t s = 1; s <= 4; ++s) spec.winds.emplace_back(s, wind_of_seed(s));
    return run_compare(simulator(Model::plain), &simulator(Model::wind), spec);
  }();
  return r;
}

double max_abs(const std::array<double, kCompared>& d) {
  double m = 0;
  for (double v : d) m = std::max(m, std::fabs(v));
  return m;
}

void print_diffs(const char* what, const CompareCase& c, const std::array<double, kCompared>& d) {
  std::printf("%-14s %-13s %-9s", what, c.name.c_str(), c.tsi.outcome.c_str());
  for (double v : d) std::printf(" %+.3e", v);
  std::printf("\n");
}

TEST(Compare, GStopRkfAgreesWithTsiAsInTable4AndWithoutItOnlyAsInTable3) {
  const CompareResult& r = default_compare();
  ASSERT_EQ(r.cases.size(), 5u);
  double worst_gstop = 0, worst_plain = 0;
  for (const CompareCase& c : r.cases) {
    const auto g = relative_difference(c.rkf_gstop, c.tsi), p = relative_difference(c.rkf, c.tsi);
    print_diffs("gstop vs tsi", c, g);
    print_diffs("plain vs tsi", c, p);
    // The same terminal event (seed 4 ends low_mach for all three).
    EXPECT_EQ(c.rkf_gstop.outcome, c.tsi.outcome) << c.name;
    EXPECT_EQ(c.rkf.outcome, c.tsi.outcome) << c.name;
    EXPECT_LT(max_abs(g), 1e-10) << c.name;
    // Orders of magnitude apart in every case, not only in the worst.
    EXPECT_GT(max_abs(p), 100 * max_abs(g)) << c.name;
    worst_gstop = std::max(worst_gstop, max_abs(g));
    worst_plain = std::max(worst_plain, max_abs(p));
  }
  std::printf("max |RKF G-stop - TSI| / TSI = %.3e, max |RKF - TSI| / TSI = %.3e\n", worst_gstop, worst_plain);
  EXPECT_GT(worst_plain, 1e-8);
  EXPECT_GT(worst_plain, 100 * worst_gstop);
}

TEST(Compare, TsiAgreesWithTheHighPrecisionReference) {
  const CompareResult& r = default_compare();
  double worst = 0;
  for (const CompareCase& c : r.cases) {
    ASSERT_TRUE(c.reference.has_value()) << c.name;
    EXPECT_EQ(c.reference->outcome, c.tsi.outcome) << c.name;
    const auto d = relative_difference(c.tsi, *c.reference);
    print_diffs("tsi vs ref", c, d);
    EXPECT_LT(max_abs(d), 1e-11) << c.name;
    worst = std::max(worst, max_abs(d));
  }
  std::printf("max |TSI - reference| / reference = %.3e\n", worst);
}

TEST(Compare, LongDoubleAndFloat128ReferencesAgree) {
  FlightSpec spec;
  spec.profile = reference_profile();
  const Simulator& sim = simulator(Model::plain);
  const ReferenceResult ld = reference_flight(sim, spec, Precision::long_double);
  EXPECT_EQ(ld.tol, 1e-18);
  EXPECT_EQ(ld.outcome, "taem");
#ifdef TAYLORC_HAS_FLOAT128
  const ReferenceResult q = reference_flight(sim, spec, Precision::float128);
  EXPECT_EQ(q.tol, 1e-28);
  EXPECT_EQ(q.outcome, "taem");
  EXPECT_GT(q.order, ld.order);
  long double worst = std::fabs(ld.t - q.t) / q.t;
  for (std::size_t i = 0; i < 7; ++i) worst = std::max(worst, std::fabs((ld.state[i] - q.state[i]) / q.state[i]));
  worst = std::max(worst, std::fabs((ld.H - q.H) / q.H));
  std::printf(
      "long double (tol 1e-18, order %d, %lld steps, %.3f s) vs __float128 (tol 1e-28, order %d, %lld steps, "
      "%.3f s): max relative difference %.3Le\n",
      ld.order, static_cast<long long>(ld.steps), ld.seconds, q.order, static_cast<long long>(q.steps), q.seconds,
      worst);
  EXPECT_LT(worst, 1e-15L);
#else
  GTEST_SKIP() << "no __float128 in this build";
#endif
}

// Fig. 4: the no-wind flight at eps 1e-15 on a 2-s grid.
TEST(Compare, Figure4DifferencesJumpAtTheDiscontinuitiesOnlyWithoutGStop) {
  const CompareResult& r = default_compare();
  ASSERT_TRUE(r.figure.has_value());
  const Figure& f = *r.figure;
  EXPECT_EQ(f.tol, 1e-15);
  ASSERT_GT(f.rows.size(), 500u);
  EXPECT_EQ(f.rows.front().t, 0.0);
  // The discontinuities: the first atmosphere-layer or Mach G-stop, the
  // first bank reversal.
  double t_layer = -1, t_reversal = -1;
  for (const FigureMark& m : f.marks) {
    const bool layer = m.kind == "gstop" && (m.what.rfind("H = ", 0) == 0 || m.what.rfind("Mach = ", 0) == 0);
    if (layer && t_layer < 0) t_layer = m.t;
    if (m.kind == "reversal" && t_reversal < 0) t_reversal = m.t;
  }
  ASSERT_GT(t_layer, 0);
  ASSERT_GT(t_reversal, t_layer);
  EXPECT_TRUE(std::is_sorted(f.marks.begin(), f.marks.end(),
                             [](const FigureMark& a, const FigureMark& b) { return a.t < b.t; }));

  // The largest |dH|, |dV| of the rows in [t0, t1), without or with G-stop.
  const auto envelope = [&](double t0, double t1, bool gstop) {
    double m = 0;
    for (const FigureRow& row : f.rows)
      if (row.t >= t0 && row.t < t1)
        m = std::max(
            {m, std::fabs(gstop ? row.dH_rkf_gstop : row.dH_rkf), std::fabs(gstop ? row.dV_rkf_gstop : row.dV_rkf)});
    return m;
  };
  const auto max_dv = [&](double t0, double t1, bool gstop) {
    double m = 0;
    for (const FigureRow& row : f.rows)
      if (row.t >= t0 && row.t < t1) m = std::max(m, std::fabs(gstop ? row.dV_rkf_gstop : row.dV_rkf));
    return m;
  };
  const double inf = 1e9;

  // With G-stop: below 1e-12 all along, at the last grid time too.
  const double gstop_all = envelope(0, inf, true);
  const FigureRow& last = f.rows.back();
  std::printf(
      "Fig. 4: %zu rows, %zu marks; G-stop: max |dH|,|dV| %.3e, at t = %g s dV %.3e; first layer G-stop "
      "%.2f s, first reversal %.2f s\n",
      f.rows.size(), f.marks.size(), gstop_all, last.t, last.dV_rkf_gstop, t_layer, t_reversal);
  EXPECT_LT(gstop_all, 1e-12);
  EXPECT_LT(std::fabs(last.dV_rkf_gstop), 1e-12);

  // Without G-stop: the V difference after the first reversal is orders of
  // magnitude above the one before the first layer G-stop, and above the
  // G-stop run's anywhere.
  const double before = max_dv(0, t_layer, false), after = max_dv(t_reversal, inf, false);
  std::printf("no G-stop: max |dV| before %.2f s %.3e, after %.2f s %.3e (x %.2e); at t = %g s dV %.3e\n", t_layer,
              before, t_reversal, after, after / std::max(before, 1e-300), last.t, last.dV_rkf);
  EXPECT_GT(after, 100 * before);
  EXPECT_GT(after, 1e4 * gstop_all);
  EXPECT_GT(std::fabs(last.dV_rkf), 1e-8);

  // The jumps themselves: across the first layer G-stop and the first
  // reversal the largest difference so far grows by more than 30x within
  // 30 s without G-stop; with G-stop it grows by less than 10x across every
  // mark. (Differences below 1e-14, a few roundings, count as 1e-14.)
  const auto growth = [&](double t, bool gstop) {
    const double a = std::max(envelope(0, t, gstop), 1e-14), b = std::max(envelope(0, t + 30, gstop), 1e-14);
    return b / a;
  };
  std::printf("no G-stop: growth x %.1f across %.2f s, x %.1f across %.2f s\n", growth(t_layer, false), t_layer,
              growth(t_reversal, false), t_reversal);
  EXPECT_GT(growth(t_layer, false), 30);
  EXPECT_GT(growth(t_reversal, false), 30);
  double worst = 0;
  for (const FigureMark& m : f.marks) worst = std::max(worst, growth(m.t, true));
  std::printf("G-stop: largest growth across a mark x %.2f\n", worst);
  EXPECT_LT(worst, 10);
}

TEST(Compare, CartesianGStopRkfAgreesWithSphericalTsi) {
  FlightSpec spec;
  spec.profile = reference_profile();
  spec.tol = 1e-13;
  const FlightResult tsi = simulator(Model::plain).fly(spec);
  spec.integrator = Integrator::rkf56_gstop;
  const FlightResult cart = simulator(Model::cartesian).fly(spec);
  ASSERT_EQ(tsi.outcome, "taem");
  EXPECT_EQ(cart.outcome, "taem");
  EXPECT_EQ(cart.gstops_piecewise, tsi.gstops_piecewise);
  EXPECT_EQ(cart.gstops_table, tsi.gstops_table);
  EXPECT_EQ(cart.reversals.size(), tsi.reversals.size());
  const auto d = relative_difference(final_values(cart), final_values(tsi));
  std::printf("Cartesian RKF G-stop vs spherical TSI at 1e-13:");
  for (double v : d) std::printf(" %+.3e", v);
  std::printf(" (t %+.3e)\n", (cart.t - tsi.t) / tsi.t);
  EXPECT_LT(max_abs(d), 1e-10);
  EXPECT_LT(std::fabs(cart.t - tsi.t), 1e-10 * tsi.t);
}

TEST(Simulate, EveryIntegratorReachesATerminalEvent) {
  FlightSpec spec;
  spec.profile = reference_profile();
  spec.tol = 1e-10;
  for (Integrator i :
       {Integrator::tsi, Integrator::rkf56, Integrator::rkf56_gstop, Integrator::dopri5, Integrator::rkf78}) {
    spec.integrator = i;
    const FlightResult r = simulator(Model::plain).fly(spec);
    std::printf("%-11s %-9s t = %.4f s, H = %.3f m, %lld steps, %lld rejected, %lld RHS calls, G-stops %lld + %lld\n",
                to_string(i), r.outcome.c_str(), r.t, r.H, static_cast<long long>(r.steps),
                static_cast<long long>(r.rejected_steps), static_cast<long long>(r.rhs_calls),
                static_cast<long long>(r.gstops_piecewise), static_cast<long long>(r.gstops_table));
    EXPECT_TRUE(r.terminal) << to_string(i) << ": " << r.outcome;
    EXPECT_EQ(r.integrator, to_string(i));
    EXPECT_GT(r.steps, 0) << to_string(i);
    const bool gstop = i == Integrator::tsi || i == Integrator::rkf56_gstop;
    if (gstop) {
      EXPECT_EQ(r.outcome, "taem") << to_string(i);
      EXPECT_EQ(r.gstops_piecewise, 31) << to_string(i);
      EXPECT_EQ(r.gstops_table, 10) << to_string(i);
    } else {
      EXPECT_TRUE(r.outcome == "taem" || r.outcome == "low_mach") << to_string(i) << ": " << r.outcome;
      EXPECT_EQ(r.gstops_piecewise + r.gstops_table, 0) << to_string(i);
    }
    if (i != Integrator::tsi) {
      EXPECT_GT(r.rhs_calls, r.steps) << to_string(i);
    }
  }
  EXPECT_EQ(parse_integrator("rkf56-gstop"), Integrator::rkf56_gstop);
  EXPECT_THROW(parse_integrator("euler"), std::invalid_argument);
}

}  // namespace
}  // namespace taylorc::reentry
