// Dense output: the step polynomials against the analytic Kepler solution.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "runtime/integrator/dense_output.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/integrator_fixtures.hpp"
#include "tests/support/simple_kernels.hpp"

namespace taylorc {
namespace {

using testing::kepler_integrator;
using testing::KeplerKernel;
using testing::options_with;
using testing::pi;
using testing::position_error;
using testing::ReferenceReal;
using testing::velocity_error;

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> g(n);
  for (int j = 0; j < n; ++j) g[j] = a + (b - a) * j / (n - 1);
  g.back() = b;
  return g;
}

TEST(Horner, EvaluatesThePolynomial) {
  const double c[] = {1.0, -2.0, 0.5, 3.0};  // 1 - 2t + t^2/2 + 3t^3
  for (double t : {-1.5, 0.0, 0.25, 2.0})
    EXPECT_DOUBLE_EQ(horner(c, 3, t), 1.0 - 2.0 * t + 0.5 * t * t + 3.0 * t * t * t);
  double d[4];
  horner_increments(c, 1, 3, 1, 2.0, d);  // one row of 4 coefficients
  EXPECT_DOUBLE_EQ(d[0], horner(c, 3, 2.0) - 1.0);
}

class DenseByController : public ::testing::TestWithParam<StepControl> {};

INSTANTIATE_TEST_SUITE_P(Controllers, DenseByController, ::testing::Values(StepControl::JorbaZou, StepControl::Paper),
                         testing::controller_test_name);

TEST_P(DenseByController, GridMatchesAnalyticSolution) {
  const double e = 0.5;
  KeplerKernel<double> k;
  TaylorIntegrator<double> ti = kepler_integrator(k, options_with(GetParam(), 0, 2.220446049250313e-16), e);
  const std::vector<double> grid = linspace(0.0, 6 * pi<double>(), 997);  // not aligned with steps
  const GridResult<double> r = ti.propagate_grid(grid);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  ASSERT_EQ(r.states.rows(), static_cast<Eigen::Index>(grid.size()));
  EXPECT_EQ(ti.time(), grid.back());
  EXPECT_LT(r.n_steps, 200);  // far fewer steps than grid points
  double worst = 0;
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const Vector<double> x = r.states.row(static_cast<Eigen::Index>(j)).transpose();
    worst = std::max(worst, position_error<ReferenceReal>(x, e, grid[j]));
    worst = std::max(worst, velocity_error<ReferenceReal>(x, e, grid[j]));
  }
  EXPECT_LT(worst, 1e-13);
  // The first point is the initial state itself, the last the final state.
  EXPECT_EQ(r.states(0, 0), 1.0 - e);
  EXPECT_EQ(r.states(static_cast<Eigen::Index>(grid.size()) - 1, 1), ti.state()[1]);
}

TEST_P(DenseByController, BackwardGrid) {
  const double e = 0.5;
  KeplerKernel<double> k;
  TaylorIntegrator<double> ti = kepler_integrator(k, options_with(GetParam(), 0, 1e-15), e);
  const std::vector<double> grid = linspace(-0.5, -8.0, 101);  // starts after t = 0 (backwards)
  const GridResult<double> r = ti.propagate_grid(grid);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  ASSERT_EQ(r.states.rows(), 101);
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const Vector<double> x = r.states.row(static_cast<Eigen::Index>(j)).transpose();
    EXPECT_LT(position_error<ReferenceReal>(x, e, grid[j]), 1e-13) << grid[j];
  }
}

TEST(Dense, RepeatedPointsAndPointsAtTheStart) {
  testing::DecayKernel<double> k;
  TaylorIntegrator<double> ti(k);
  const GridResult<double> r = ti.propagate_grid({0.0, 0.0, 0.5, 0.5, 2.0});
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  ASSERT_EQ(r.states.rows(), 5);
  EXPECT_EQ(r.states(0, 0), 1.0);
  EXPECT_EQ(r.states(1, 0), 1.0);
  EXPECT_NEAR(r.states(2, 0), std::exp(-0.5), 1e-15);
  EXPECT_EQ(r.states(3, 0), r.states(2, 0));
  EXPECT_NEAR(r.states(4, 0), std::exp(-2.0), 1e-15);
}

TEST(Dense, InvalidGridsAreStatuses) {
  testing::DecayKernel<double> k;
  TaylorIntegrator<double> ti(k);
  ti.set_time(1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::vector<double>& bad :
       std::vector<std::vector<double>>{{}, {0.5, 2.0}, {1.0, 3.0, 2.0}, {1.5, nan, 2.0}, {2.0, 0.0}}) {
    const GridResult<double> r = ti.propagate_grid(bad);
    EXPECT_EQ(r.status, IntegratorStatus::InvalidInput);
    EXPECT_EQ(r.states.rows(), 0);
    EXPECT_EQ(r.n_steps, 0);
    EXPECT_EQ(ti.time(), 1.0);
  }
}

TEST(Dense, GridStoppedByMaxStepsKeepsThePointsReached) {
  const double e = 0.5;
  KeplerKernel<double> k;
  TaylorOptions<double> o;
  o.max_steps = 5;
  TaylorIntegrator<double> ti = kepler_integrator(k, o, e);
  const std::vector<double> grid = linspace(0.0, 20.0, 201);
  const GridResult<double> r = ti.propagate_grid(grid);
  EXPECT_EQ(r.status, IntegratorStatus::MaxSteps);
  EXPECT_EQ(r.n_steps, 5);
  ASSERT_GT(r.states.rows(), 1);
  ASSERT_LT(r.states.rows(), 201);
  // Exactly the points up to the time reached.
  EXPECT_LE(grid[r.states.rows() - 1], ti.time());
  EXPECT_GT(grid[r.states.rows()], ti.time());
  const Eigen::Index last = r.states.rows() - 1;
  EXPECT_LT(position_error<ReferenceReal>(Vector<double>(r.states.row(last).transpose()), e, grid[last]), 1e-14);
}

TEST(Dense, LastStepPolynomial) {
  const double e = 0.5;
  KeplerKernel<double> k;
  TaylorIntegrator<double> ti = kepler_integrator(k, TaylorOptions<double>{}, e);
  EXPECT_FALSE(ti.dense().valid());
  const Vector<double> x0 = ti.state();
  ASSERT_EQ(ti.step().status, IntegratorStatus::Success);
  const StepPolynomial<double> p = ti.dense();
  ASSERT_TRUE(p.valid());
  EXPECT_EQ(p.t0, 0.0);
  EXPECT_GT(p.h, 0.0);
  EXPECT_EQ(p.h, ti.time());
  EXPECT_EQ(p.order, ti.order());
  EXPECT_EQ(p.coeff(0, 0), x0[0]);
  EXPECT_EQ(p.coeff(1, 1), x0[3]);  // y' = vy
  EXPECT_EQ(ti.evaluate_dense(0.0), x0);
  EXPECT_LT((ti.evaluate_dense(p.h) - ti.state()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(position_error<ReferenceReal>(ti.evaluate_dense(p.h / 3), e, p.h / 3), 1e-15);
  // set_state invalidates it.
  ti.set_state(x0);
  EXPECT_FALSE(ti.dense().valid());
}

TEST(Dense, HistoryCoversEveryStep) {
  const double e = 0.5;
  KeplerKernel<double> k;
  TaylorOptions<double> o;
  o.dense_output = true;
  TaylorIntegrator<double> ti = kepler_integrator(k, o, e);
  const PropagateResult<double> r = ti.propagate_until(4 * pi<double>());
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  const DenseHistory<double>& hist = ti.dense_history();
  ASSERT_EQ(hist.size(), static_cast<std::size_t>(r.n_steps));
  Vector<double> x(4);
  for (double t : linspace(0.0, 4 * pi<double>(), 301)) {
    ASSERT_TRUE(hist.evaluate(t, x.data())) << t;
    EXPECT_LT(position_error<ReferenceReal>(x, e, t), 1e-13) << t;
  }
  EXPECT_FALSE(hist.evaluate(-0.1, x.data()));
  EXPECT_FALSE(hist.evaluate(4 * pi<double>() + 0.1, x.data()));
  // Backward steps start a new history.
  ASSERT_EQ(ti.propagate_until(2 * pi<double>()).status, IntegratorStatus::Success);
  ASSERT_FALSE(hist.empty());
  EXPECT_LT(hist.step(0).h, 0.0);
  ASSERT_TRUE(hist.evaluate(3 * pi<double>(), x.data()));
  EXPECT_LT(position_error<ReferenceReal>(x, e, 3 * pi<double>()), 1e-13);
  ti.set_state(ti.state());
  EXPECT_TRUE(hist.empty());
}

}  // namespace
}  // namespace taylorc
