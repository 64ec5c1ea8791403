// The RKF step loop allocates nothing: malloc (which operator new and
// Eigen's allocator both end in) is counted around propagate_until, with and
// without G-stop (event log off: it is the one thing that grows per event).
// glibc only.
#include <gtest/gtest.h>

#include <cstddef>

#include "runtime/rk/rkf_integrator.hpp"
#include "runtime/tables/table_builders.hpp"
#include "tests/rk/rk_support.hpp"
#include "tests/support/kepler_kernel.hpp"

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

// Kepler (tests/support) with record events on r (row 7) and y (row 1),
// piecewise definitions and a table of r the kernel does not read (the
// orbit is the same whatever their branches), so every kind of G-stop runs.
// (The interpreter's action_values allocates its own tape, so assignments
// are left out: that is the kernel's allocation, not the integrator's.)
class KeplerEvents final : public Kernel<double> {
 public:
  KeplerEvents() : info_(kepler_.info()) {
    for (int i = 0; i < 4; ++i)
      info_.events.push_back({"far" + std::to_string(i), 7, events::Direction::any, false,
                              events::FinderKind::polynomial, {{ActionInfo::Kind::Record, -1, -1}}});
    info_.events.push_back(
        {"y_up", 1, events::Direction::up, false, events::FinderKind::polynomial, {{ActionInfo::Kind::Record, -1, -1}}});
    for (int i = 0; i < 3; ++i) info_.piecewise.push_back({7, {0.1, 1.0 + 0.05 * i, 10.0}});
    info_.n_piecewise = 3;
    info_.tables.push_back({"w", 7});
  }
  const KernelInfo& info() const override { return info_; }
  void jet(double* tape, int order, const StepInputs<double>& in) const override { kepler_.jet(tape, order, in); }
  void initial_state(const double* p, double* x) const override { kepler_.initial_state(p, x); }

 private:
  testing::KeplerKernel<double> kepler_;
  KernelInfo info_;
};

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

}  // namespace
}  // namespace taylorc::rk
