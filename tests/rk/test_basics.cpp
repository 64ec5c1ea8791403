// RkfIntegrator's contract: landing on t_end, grids, statuses (never NaN
// with Success), invalid input, counts, options.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "runtime/rk/rkf_integrator.hpp"
#include "tests/rk/rk_support.hpp"
#include "tests/support/kepler_kernel.hpp"

namespace taylorc::rk {
namespace {

const char* kDecay = "model decay\nstate x = 1\nder x = -x\n";

TEST(RkfBasics, LandsExactlyOnTheTargetAndContinues) {
  const auto k = rk_test::kernel_from(kDecay);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  for (double t : {0.1, 0.3, 1.0 / 3.0, 2.0, 2.0, 7.5}) {
    const auto r = rkf.propagate_until(t);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    EXPECT_EQ(rkf.time(), t);
    EXPECT_NEAR(rkf.state()[0], std::exp(-t), 2e-11);  // absolute 1e-12 per step
  }
  // Clipping to a close target does not lose the controller's step.
  const double h = rkf.next_step();
  ASSERT_EQ(rkf.propagate_until(7.5 + 1e-9).status, IntegratorStatus::Success);
  EXPECT_GE(rkf.next_step(), h);
}

TEST(RkfBasics, GridByStepsAndByHermite) {
  const auto k = rk_test::kernel_from(kDecay);
  std::vector<double> grid;
  for (int j = 0; j <= 40; ++j) grid.push_back(0.1 * j);
  for (GridMode mode : {GridMode::step_to_points, GridMode::hermite}) {
    RkOptions<double> o = rk_test::tolerance(1e-10);
    o.grid = mode;
    RkfIntegrator<double> rkf(*k, o);
    const auto r = rkf.propagate_grid(grid);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    ASSERT_EQ(r.states.rows(), 41);
    EXPECT_EQ(rkf.time(), 4.0);
    double worst = 0;
    for (int j = 0; j <= 40; ++j)
      worst = std::max(worst, std::abs(r.states(j, 0) - std::exp(-grid[static_cast<std::size_t>(j)])));
    std::printf("  grid %s: %lld steps, worst error %.2e\n", mode == GridMode::hermite ? "hermite" : "steps",
                static_cast<long long>(r.n_steps), worst);
    // Steps onto the points: tolerance level; Hermite: O(h^4) between them.
    EXPECT_LT(worst, mode == GridMode::hermite ? 1e-6 : 2e-9);
    if (mode == GridMode::step_to_points) {
      EXPECT_GE(r.n_steps, 40);
    }
  }
}

TEST(RkfBasics, InvalidInputs) {
  const auto k = rk_test::kernel_from(kDecay);
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-10));
  EXPECT_EQ(rkf.propagate_until(std::numeric_limits<double>::quiet_NaN()).status, IntegratorStatus::InvalidInput);
  EXPECT_EQ(rkf.propagate_until(std::numeric_limits<double>::infinity()).status, IntegratorStatus::InvalidInput);
  EXPECT_EQ(rkf.step(0.0).status, IntegratorStatus::InvalidInput);
  EXPECT_EQ(rkf.propagate_grid({}).status, IntegratorStatus::InvalidInput);
  EXPECT_EQ(rkf.propagate_grid({1.0, 0.5}).status, IntegratorStatus::InvalidInput);
  RkOptions<double> bad;
  bad.tol_abs = 0;
  EXPECT_THROW(RkfIntegrator<double>(*k, bad), std::invalid_argument);
  bad = {};
  bad.abs_tol = Vector<double>::Constant(3, 1e-9);
  EXPECT_THROW(RkfIntegrator<double>(*k, bad), std::invalid_argument);
  bad = {};
  bad.fixed_step = true;
  EXPECT_THROW(RkfIntegrator<double>(*k, bad), std::invalid_argument);
  EXPECT_THROW(rkf.set_state(Vector<double>::Zero(2)), std::invalid_argument);
}

TEST(RkfBasics, NonFiniteRightHandSideIsAStatus) {
  // sqrt(1 - t) has no real value after t = 1: the integration stops there
  // with NonFinite and a finite state.
  const auto k = rk_test::kernel_from("model sqrt_stop\nstate x = 0\nder x = sqrt(1 - t)\n");
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-10));
  const auto r = rkf.propagate_until(2.0);
  EXPECT_EQ(r.status, IntegratorStatus::NonFinite);
  EXPECT_TRUE(std::isfinite(rkf.state()[0]));
  EXPECT_LE(rkf.time(), 1.0);
  EXPECT_GT(rkf.time(), 0.99);
  // Blow-up x' = x^2, x(0) = 1 (x = 1/(1-t)): never Success past t = 1.
  const auto b = rk_test::kernel_from("model blow\nstate x = 1\nder x = x^2\n");
  RkfIntegrator<double> rb(*b, rk_test::tolerance(1e-10));
  const auto rr = rb.propagate_until(2.0);
  EXPECT_NE(rr.status, IntegratorStatus::Success);
  EXPECT_TRUE(std::isfinite(rb.state()[0]));
  EXPECT_LT(rb.time(), 1.0);
  // A non-finite initial state.
  RkfIntegrator<double> rn(*k, rk_test::tolerance(1e-10));
  rn.set_state(Vector<double>::Constant(1, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(rn.propagate_until(0.5).status, IntegratorStatus::NonFinite);
}

TEST(RkfBasics, MaxStepsAndStepBounds) {
  testing::KeplerKernel<double> k;
  RkOptions<double> o = rk_test::tolerance(1e-12);
  o.max_steps = 10;
  RkfIntegrator<double> rkf(k, o);
  const auto r = rkf.propagate_until(100.0);
  EXPECT_EQ(r.status, IntegratorStatus::MaxSteps);
  EXPECT_EQ(r.n_steps, 10);
  o = rk_test::tolerance(1e-6);
  o.max_step = 0.01;
  RkfIntegrator<double> bounded(k, o);
  const auto rb = bounded.propagate_until(1.0);
  ASSERT_EQ(rb.status, IntegratorStatus::Success);
  EXPECT_LE(rb.max_h, 0.01);
  EXPECT_GE(rb.n_steps, 100);
  o = rk_test::tolerance(1e-12);
  o.min_step = 1.0;
  RkfIntegrator<double> floor(k, o);
  EXPECT_EQ(floor.propagate_until(10.0).status, IntegratorStatus::StepTooSmall);
}

TEST(RkfBasics, CountsAreConsistent) {
  testing::KeplerKernel<double> k;
  RkfIntegrator<double> rkf(k, rk_test::tolerance(1e-9));
  const auto r1 = rkf.propagate_until(5.0);
  const auto r2 = rkf.propagate_until(10.0);
  ASSERT_EQ(r1.status, IntegratorStatus::Success);
  ASSERT_EQ(r2.status, IntegratorStatus::Success);
  EXPECT_EQ(rkf.accepted_steps(), r1.n_steps + r2.n_steps);
  EXPECT_EQ(rkf.rejected_steps(), r1.n_rejected + r2.n_rejected);
  EXPECT_EQ(rkf.rhs_evaluations(), r1.n_rhs + r2.n_rhs);
  // The second call continues: no new first f or starting step.
  EXPECT_EQ(r2.n_rhs, 8 * r2.n_steps + 7 * r2.n_rejected);
  EXPECT_EQ(r1.n_locate_rhs, 0);
}

TEST(RkfBasics, DirectionChangeAndSetters) {
  const auto k = rk_test::kernel_from("model lin\nparam a = 1\nstate x = 1\nder x = -a * x\n");
  RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  rkf.set_params(std::vector<double>{2.0});
  ASSERT_EQ(rkf.propagate_until(1.0).status, IntegratorStatus::Success);
  EXPECT_NEAR(rkf.state()[0], std::exp(-2.0), 5e-11);
  ASSERT_EQ(rkf.propagate_until(-1.0).status, IntegratorStatus::Success);
  EXPECT_NEAR(rkf.state()[0], std::exp(2.0), 1e-9 * std::exp(2.0));
  rkf.set_time(5.0);
  rkf.set_state(Vector<double>::Constant(1, 3.0));
  ASSERT_EQ(rkf.propagate_until(6.0).status, IntegratorStatus::Success);
  EXPECT_NEAR(rkf.state()[0], 3.0 * std::exp(-2.0), 5e-11);
  EXPECT_EQ(rkf.outcome(rkf.propagate_until(6.0)), "t_end");
}

TEST(RkfBasics, Float128Instantiation) {
#ifdef TAYLORC_HAS_FLOAT128
  testing::KeplerKernel<__float128> k;
  RkfIntegrator<__float128> rkf(k, rk_test::tolerance<__float128>(__float128(1e-20)));
  const auto r = rkf.propagate_until(__float128(1));
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  // Circular orbit of radius 1: x = cos t.
  EXPECT_LT(static_cast<double>(math::fabs(rkf.state()[0] - math::cos(__float128(1)))), 1e-16);  // 1e-20 per step
#else
  TAYLORC_SKIP_WITHOUT_FLOAT128();
#endif
}

}  // namespace
}  // namespace taylorc::rk
