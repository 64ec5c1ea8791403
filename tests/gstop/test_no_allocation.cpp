// Steps with events allocate nothing: malloc is counted around
// propagate_until (glibc: the counter interposes malloc/calloc/realloc).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/kepler_events_kernel.hpp"
#include "tests/support/malloc_counter.hpp"

namespace taylorc {
namespace {

// Kepler with 10 record events on r, one on y and 5 piecewise definitions
// of r the orbit does not read.
const testing::KeplerEventsSpec kSpec{.far = 10, .piecewise = 5, .table = false};

TEST(NoAllocation, StepsWithEventsAndGstopsAllocateNothing) {
#ifndef TAYLORC_COUNT_MALLOC
  GTEST_SKIP() << "needs glibc malloc interposition";
#else
  testing::KeplerEvents k(kSpec);
  TaylorOptions<double> o;
  o.tol_abs = o.tol_rel = 1e-15;
  o.events.log = false;
  TaylorIntegrator<double> ti(k, o);
  Vector<double> x0(4);
  x0 << 0.5, 0.0, 0.0, std::sqrt(3.0);  // e = 0.5: r in [0.5, 1.5]
  ti.set_state(x0);
  // Warm-up: the finders' per-thread scratch is sized on first use.
  ASSERT_EQ(ti.propagate_until(2 * M_PI).status, IntegratorStatus::Success);
  const long before = g_allocations.load();
  const auto r = ti.propagate_until(6 * 2 * M_PI);
  const long after = g_allocations.load();
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  // Per orbit: y_up once, and r crosses 1.0..1.2 twice each (5 piecewise).
  EXPECT_EQ(r.n_events, 5 * (1 + 2 * 5));
  EXPECT_EQ(ti.gstop_count(EventKind::piecewise), 6 * 10);
  EXPECT_EQ(after - before, 0);
#endif
}

}  // namespace
}  // namespace taylorc
