// Steps with events allocate nothing: malloc is counted around
// propagate_until (glibc: the counter interposes malloc/calloc/realloc).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/kepler_kernel.hpp"

#include "tests/support/malloc_counter.hpp"

namespace taylorc {
namespace {

// Kepler (tests/support) with events on r = |x| (row 7) and y (row 1), and
// piecewise definitions of r the kernel does not use (so the orbit is the
// same whatever their branches).
class KeplerEvents final : public Kernel<double> {
 public:
  KeplerEvents() : info_(kepler_.info()) {
    for (int i = 0; i < 10; ++i)
      info_.events.push_back({"far" + std::to_string(i),
                              7,
                              events::Direction::any,
                              false,
                              events::FinderKind::polynomial,
                              {{ActionInfo::Kind::Record, -1, -1}}});
    info_.events.push_back({"y_up",
                            1,
                            events::Direction::up,
                            false,
                            events::FinderKind::polynomial,
                            {{ActionInfo::Kind::Record, -1, -1}}});
    for (int i = 0; i < 5; ++i) info_.piecewise.push_back({7, {0.1, 1.0 + 0.05 * i, 10.0}});
    info_.n_piecewise = 5;
  }
  const KernelInfo& info() const override { return info_; }
  void jet(double* tape, int order, const StepInputs<double>& in) const override { kepler_.jet(tape, order, in); }
  void initial_state(const double* p, double* x) const override { kepler_.initial_state(p, x); }

 private:
  testing::KeplerKernel<double> kepler_;
  KernelInfo info_;
};

TEST(NoAllocation, StepsWithEventsAndGstopsAllocateNothing) {
#ifndef TAYLORC_COUNT_MALLOC
  GTEST_SKIP() << "needs glibc malloc interposition";
#else
  KeplerEvents k;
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
