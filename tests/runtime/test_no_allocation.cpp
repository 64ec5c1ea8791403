// The step loop allocates nothing: malloc (which operator new and Eigen's
// allocator both end in) is counted around propagate_until. glibc only: the
// counter interposes malloc/calloc/realloc and forwards to glibc's own.
#include <gtest/gtest.h>

#include <cstddef>

#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/integrator_fixtures.hpp"

#include "tests/support/malloc_counter.hpp"

namespace taylorc {
namespace {

TEST(NoAllocation, PropagateUntilAllocatesNothingPerStep) {
#ifndef TAYLORC_COUNT_MALLOC
  GTEST_SKIP() << "needs glibc malloc interposition";
#else
  testing::KeplerKernel<double> k;
  for (StepControl c : {StepControl::JorbaZou, StepControl::Paper}) {
    TaylorIntegrator<double> ti = testing::kepler_integrator(k, testing::options_with(c, 0, 1e-15), 0.5);
    const long before = g_allocations.load();
    const PropagateResult<double> r = ti.propagate_until(20.0);
    const long after = g_allocations.load();
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    ASSERT_GT(r.n_steps, 50);
    EXPECT_EQ(after - before, 0) << to_string(c);
  }
  // The counter works: a vector does allocate.
  const long before = g_allocations.load();
  Vector<double> v = Vector<double>::Zero(100);
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_EQ(v.sum(), 0.0);
#endif
}

}  // namespace
}  // namespace taylorc
