// The RKF and odeint step loops allocate nothing: malloc (which operator new
// and Eigen's allocator both end in) is counted around propagate_until, with
// and without G-stop (event log off: it is the one thing that grows per
// event).
// glibc only.
#include <gtest/gtest.h>

#include <cstddef>

#include "runtime/rk/odeint_adapter.hpp"
#include "runtime/rk/rkf_integrator.hpp"
#include "runtime/tables/table_builders.hpp"
#include "tests/rk/rk_support.hpp"
#include "tests/support/kepler_events_kernel.hpp"
#include "tests/support/malloc_counter.hpp"

namespace taylorc::rk {
namespace {

TEST(RkfNoAllocation, KeplerSteps) {
#ifndef TAYLORC_COUNT_MALLOC
  GTEST_SKIP() << "needs glibc malloc interposition";
#else
  testing::KeplerKernel<double> k;
  RkfIntegrator<double> rkf(k, rk_test::tolerance(1e-12));
  rkf.set_state(rk_test::to_vector(testing::kepler_initial_state<double>(0.5)));
  const long before = g_allocations.load();
  const auto r = rkf.propagate_until(20.0);
  const long after = g_allocations.load();
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  ASSERT_GT(r.n_steps, 100);
  EXPECT_EQ(after - before, 0);
#endif
}

using testing::KeplerEvents;

TEST(RkfNoAllocation, GstopsEventsAndTables) {
#ifndef TAYLORC_COUNT_MALLOC
  GTEST_SKIP() << "needs glibc malloc interposition";
#else
  KeplerEvents k;
  Eigen::VectorXd x(3), y(3);
  x << 0.8, 1.1, 1.3;
  y << 0, 1, 0;
  for (bool gstop : {true, false}) {
    RkOptions<double> o = rk_test::tolerance(1e-12, gstop);
    o.log = false;
    RkfIntegrator<double> rkf(k, o);
    rkf.set_table("w", tables::linear_table(x, y));
    rkf.set_state(rk_test::to_vector(testing::kepler_initial_state<double>(0.5)));
    const long before = g_allocations.load();
    const auto r = rkf.propagate_until(6 * 2 * M_PI);
    const long after = g_allocations.load();
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    if (gstop) {
      // Per orbit: y_up once, r crosses 1.0, 1.05, 1.1 and the knots 0.8,
      // 1.1, 1.3 twice each (the far events never: r - 0 has no root).
      EXPECT_EQ(r.n_events, 6 * (1 + 2 * 3 + 2 * 3));
    }
    EXPECT_EQ(after - before, 0) << "gstop " << gstop;
  }
#endif
}

TEST(OdeintNoAllocation, StepsEventsModesAndALocatedStop) {
#ifndef TAYLORC_COUNT_MALLOC
  GTEST_SKIP() << "needs glibc malloc interposition";
#else
  Eigen::VectorXd x(3), y(3);
  x << 0.8, 1.1, 1.3;
  y << 0, 1, 0;
  for (OdeintMethod m : {OdeintMethod::dopri5, OdeintMethod::fehlberg78}) {
    for (bool stop : {false, true}) {
      KeplerEvents k({.modes = true, .stop = stop});
      OdeintOptions<double> o;
      o.tol_abs = o.tol_rel = 1e-12;
      o.log = false;
      OdeintIntegrator<double> ode(k, m, o);
      ode.set_table("w", tables::linear_table(x, y));
      ode.set_state(rk_test::to_vector(testing::kepler_initial_state<double>(0.5)));
      const long before = g_allocations.load();
      const auto r = ode.propagate_until(6 * 2 * M_PI + 1);
      const StepResult<double> s = ode.step();
      const long after = g_allocations.load();
      if (stop) {
        // x crosses 0 going down in the first orbit: located, the end.
        ASSERT_EQ(r.status, IntegratorStatus::Stopped);
        EXPECT_EQ(ode.outcome(r), "x_down");
      } else {
        ASSERT_EQ(r.status, IntegratorStatus::Success);
        EXPECT_EQ(r.n_events, 6 * 2);    // y_up (not at the start) and y_down once per orbit
        EXPECT_EQ(ode.modes()[0], 1.0);  // flipped 6 times
        EXPECT_EQ(s.status, IntegratorStatus::Success);
      }
      EXPECT_EQ(after - before, 0) << to_string(m) << " stop " << stop;
    }
  }
#endif
}

}  // namespace
}  // namespace taylorc::rk
