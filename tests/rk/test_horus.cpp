// RKF5(6) on the HORUS reentry model (models/horus.ode, no wind) through the
// interpreter, against the Taylor integrator on the same kernel: with G-stop
// the same discontinuities in the same order and final states that agree to
// the RKF's tolerance level (paper Table 4's experiment, here at 1e-12);
// without G-stop the layer changes and bank reversals are stepped over and
// the end conditions differ by orders of magnitude more (Table 3, Fig. 4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/rk/rkf_integrator.hpp"
#include "tests/rk/horus_setup.hpp"
#include "tests/rk/rk_support.hpp"

namespace taylorc::rk {
namespace {

using rk_test::horus;
using rk_test::max_relative_difference;
using rk_test::setup;

TEST(RkfHorus, GstopAgreesWithTheTaylorIntegratorWithoutGstopItDoesNot) {
  const rk_test::Horus h = horus();
  ASSERT_EQ(h.kernel->info().tables.size(), 2u);
  TaylorOptions<double> to;
  to.tol_abs = to.tol_rel = 1e-14;
  TaylorIntegrator<double> ti(*h.kernel, to);
  setup(ti, h);
  const auto rt = ti.propagate_until(1e4);
  ASSERT_EQ(rt.status, IntegratorStatus::Stopped);
  ASSERT_EQ(ti.outcome(rt), "taem");

  double diff[2] = {0, 0};
  for (bool gstop : {true, false}) {
    RkfIntegrator<double> rkf(*h.kernel, rk_test::tolerance(1e-12, gstop));
    setup(rkf, h);
    const auto r = rkf.propagate_until(1e4);
    ASSERT_EQ(r.status, IntegratorStatus::Stopped) << gstop;
    diff[gstop] = max_relative_difference(rkf.state(), ti.state());
    std::printf(
        "  HORUS RKF5(6) tol 1e-12 %s: %s at t = %.9f (Taylor 1e-14: %.9f), %lld steps, %lld rejected, %lld RHS "
        "(%lld locating), %zu log entries (Taylor %zu); max relative state difference %.2e\n",
        gstop ? "G-stop   " : "no G-stop", rkf.outcome(r).c_str(), r.t, rt.t, static_cast<long long>(r.n_steps),
        static_cast<long long>(r.n_rejected), static_cast<long long>(r.n_rhs), static_cast<long long>(r.n_locate_rhs),
        rkf.event_log().size(), ti.event_log().size(), diff[gstop]);
    if (!gstop) continue;
    EXPECT_EQ(rkf.outcome(r), "taem");
    EXPECT_NEAR(r.t, rt.t, 1e-6);
    ASSERT_EQ(rkf.event_log().size(), ti.event_log().size());
    for (std::size_t i = 0; i < ti.event_log().size(); ++i) {
      const auto &a = ti.event_log()[i], &b = rkf.event_log()[i];
      EXPECT_EQ(ti.event_name(a), rkf.event_name(b)) << i;
      EXPECT_EQ(a.crossing, b.crossing) << i;
      EXPECT_EQ(a.from, b.from) << i;
      EXPECT_EQ(a.to, b.to) << i;
      EXPECT_NEAR(a.t, b.t, 1e-5) << i;
    }
  }
  EXPECT_LT(diff[1], 1e-7);
  EXPECT_GT(diff[0], 100 * diff[1]);
}

}  // namespace
}  // namespace taylorc::rk
