// The integrator on one-state problems with known solutions: zero-coefficient
// guards, both time directions, time-dependent right-hand sides, statuses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/integrator_fixtures.hpp"
#include "tests/support/simple_kernels.hpp"

namespace taylorc {
namespace {

using testing::ConstantRateKernel;
using testing::CosineKernel;
using testing::DecayKernel;
using testing::KeplerKernel;
using testing::ReferenceReal;
using testing::RiccatiKernel;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Vector<double> scalar(double x) { return Vector<double>::Constant(1, x); }

class BothControllers : public ::testing::TestWithParam<StepControl> {
 protected:
  TaylorOptions<double> options(int order = 0) const {
    TaylorOptions<double> o;
    o.controller = GetParam();
    o.order = order;
    return o;
  }
};

INSTANTIATE_TEST_SUITE_P(Controllers, BothControllers, ::testing::Values(StepControl::JorbaZou, StepControl::Paper),
                         testing::controller_test_name);

TEST_P(BothControllers, PolynomialSolutionTakesTheWholeDistance) {
  ConstantRateKernel<double> k;
  TaylorIntegrator<double> ti(k, options());
  // x' = 1 has zero coefficients from order 2 on: no bound from the
  // controller, so the first step is the distance to the target.
  const PropagateResult<double> r = ti.propagate_until(10.0);
  EXPECT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_EQ(r.n_steps, 1);
  EXPECT_EQ(ti.time(), 10.0);
  EXPECT_EQ(ti.state()[0], 10.0);
  // Backward: growth from the last step (x10) is clipped to the distance.
  const PropagateResult<double> b = ti.propagate_until(-5.0);
  EXPECT_EQ(b.status, IntegratorStatus::Success);
  EXPECT_EQ(b.n_steps, 1);
  EXPECT_EQ(ti.state()[0], -5.0);
}

TEST_P(BothControllers, UnboundedStepsGrowGeometrically) {
  ConstantRateKernel<double> k;
  TaylorIntegrator<double> ti(k, options(4));
  // No target and no last step: a unit step (on the scale of t), then x10 each.
  const double expected[] = {1.0, 10.0, 100.0, 1000.0};
  for (double h : expected) {
    const StepResult<double> s = ti.step();
    ASSERT_EQ(s.status, IntegratorStatus::Success);
    EXPECT_EQ(s.h, h);
    EXPECT_TRUE(std::isfinite(ti.state()[0]));
  }
  EXPECT_EQ(ti.state()[0], 1111.0);
  // max_h bounds the step and its sign sets the direction.
  const StepResult<double> back = ti.step(-0.5);
  EXPECT_EQ(back.h, -0.5);
  EXPECT_EQ(ti.time(), 1110.5);
}

TEST_P(BothControllers, ParamsAndModesReachTheKernel) {
  ConstantRateKernel<double> k;
  TaylorIntegrator<double> ti(k, options());
  EXPECT_EQ(ti.params()[0], 1.0);  // kernel defaults
  EXPECT_EQ(ti.modes()[0], 1.0);
  ti.set_params(std::vector<double>{2.0});
  ti.set_modes(std::vector<double>{-3.0});
  ASSERT_EQ(ti.propagate_until(1.0).status, IntegratorStatus::Success);
  EXPECT_EQ(ti.state()[0], -6.0);
}

TEST_P(BothControllers, ExponentialDecayBothDirections) {
  DecayKernel<double> k;
  TaylorIntegrator<double> ti(k, options());
  PropagateResult<double> r = ti.propagate_until(5.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_EQ(ti.time(), 5.0);
  EXPECT_NEAR(ti.state()[0], std::exp(-5.0), 4e-15 * std::exp(-5.0));
  EXPECT_GT(r.n_steps, 1);

  ti.set_time(0.0);
  ti.set_state(scalar(1.0));
  r = ti.propagate_until(-5.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_EQ(ti.time(), -5.0);
  EXPECT_NEAR(ti.state()[0], std::exp(5.0), 4e-15 * std::exp(5.0));
}

TEST_P(BothControllers, TimeDependentRightHandSide) {
  CosineKernel<double> k;
  TaylorIntegrator<double> ti(k, options());
  ASSERT_EQ(ti.propagate_until(10.0).status, IntegratorStatus::Success);
  EXPECT_NEAR(ti.state()[0], std::sin(10.0), 2e-15);
  ASSERT_EQ(ti.propagate_until(-3.0).status, IntegratorStatus::Success);
  EXPECT_NEAR(ti.state()[0], std::sin(-3.0), 2e-15);
  // Far from t = 0: the kernel must see the actual time.
  ti.set_time(100.0);
  ti.set_state(scalar(std::sin(100.0)));
  ASSERT_EQ(ti.propagate_until(103.0).status, IntegratorStatus::Success);
  EXPECT_NEAR(ti.state()[0], std::sin(103.0), 1e-14);
}

TEST_P(BothControllers, BlowUpStopsWithoutHanging) {
  RiccatiKernel<double> k;  // x' = x^2, x(0) = 1: x = 1/(1 - t)
  TaylorIntegrator<double> ti(k, options());
  // Accurate up to close to the singularity...
  ASSERT_EQ(ti.propagate_until(0.9).status, IntegratorStatus::Success);
  EXPECT_NEAR(ti.state()[0], 10.0, 1e-13);
  // ...and stopped, not hanging, at it: the coefficients overflow or the
  // step falls below the resolution of t.
  const PropagateResult<double> r = ti.propagate_until(2.0);
  EXPECT_TRUE(r.status == IntegratorStatus::NonFinite || r.status == IntegratorStatus::StepTooSmall)
      << to_string(r.status);
  EXPECT_LT(ti.time(), 1.0);
  EXPECT_GT(ti.time(), 1.0 - 1e-10);
  EXPECT_TRUE(std::isfinite(ti.state()[0]));
  EXPECT_GT(ti.state()[0], 1e10);
  EXPECT_LT(r.n_steps, 10000);
}

TEST_P(BothControllers, MinStepStopsEarlier) {
  RiccatiKernel<double> k;
  TaylorOptions<double> o = options();
  o.min_step = 1e-6;
  TaylorIntegrator<double> ti(k, o);
  const PropagateResult<double> r = ti.propagate_until(2.0);
  EXPECT_EQ(r.status, IntegratorStatus::StepTooSmall);
  EXPECT_LT(ti.time(), 1.0 - 1e-6);
  EXPECT_GT(ti.time(), 1.0 - 1e-4);
}

TEST_P(BothControllers, NonFiniteStateIsReported) {
  DecayKernel<double> k;
  TaylorIntegrator<double> ti(k, options());
  for (double bad : {kNaN, kInf}) {
    ti.set_time(0.0);
    ti.set_state(scalar(bad));
    const PropagateResult<double> r = ti.propagate_until(1.0);
    EXPECT_EQ(r.status, IntegratorStatus::NonFinite);
    EXPECT_EQ(r.n_steps, 0);
    EXPECT_EQ(ti.time(), 0.0);
  }
}

TEST(Integrator, NonFiniteStepKeepsTheLastFiniteState) {
  ConstantRateKernel<double> k;  // zero high coefficients: the controller accepts any h
  TaylorIntegrator<double> ti(k);
  ti.set_params(std::vector<double>{1e300});
  ti.set_state(scalar(1e300));
  // 1e300 + 1e300 * h overflows for h = 1e10: the step fails, nothing moves.
  const StepResult<double> s = ti.step(1e10);
  EXPECT_EQ(s.status, IntegratorStatus::NonFinite);
  EXPECT_EQ(ti.state()[0], 1e300);
  EXPECT_EQ(ti.time(), 0.0);
  EXPECT_FALSE(ti.dense().valid());
}

TEST(Integrator, MaxStepsStatus) {
  KeplerKernel<double> k;
  TaylorOptions<double> o;
  o.max_steps = 10;
  TaylorIntegrator<double> ti = testing::kepler_integrator(k, o, 0.5);
  PropagateResult<double> r = ti.propagate_until(20.0);
  EXPECT_EQ(r.status, IntegratorStatus::MaxSteps);
  EXPECT_EQ(r.n_steps, 10);
  EXPECT_GT(ti.time(), 0.0);
  EXPECT_LT(ti.time(), 20.0);
  // The count is per call: another call goes on from there.
  const double t1 = ti.time();
  r = ti.propagate_until(20.0);
  EXPECT_EQ(r.n_steps, 10);
  EXPECT_GT(ti.time(), t1);
}

TEST(Integrator, MaxStepCapsEveryStep) {
  KeplerKernel<double> k;
  TaylorOptions<double> o;
  o.max_step = 0.01;
  TaylorIntegrator<double> ti = testing::kepler_integrator(k, o, 0.5);
  const PropagateResult<double> r = ti.propagate_until(1.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_LE(r.max_h, 0.01);
  EXPECT_GE(r.n_steps, 100);
  EXPECT_LT(testing::position_error<ReferenceReal>(ti.state(), 0.5, 1.0), 1e-14);
}

TEST(Integrator, InvalidInputsAreStatuses) {
  DecayKernel<double> k;
  TaylorIntegrator<double> ti(k);
  EXPECT_EQ(ti.propagate_until(kNaN).status, IntegratorStatus::InvalidInput);
  EXPECT_EQ(ti.propagate_until(kInf).status, IntegratorStatus::InvalidInput);
  EXPECT_EQ(ti.step(0.0).status, IntegratorStatus::InvalidInput);
  EXPECT_EQ(ti.step(kNaN).status, IntegratorStatus::InvalidInput);
  EXPECT_EQ(ti.time(), 0.0);
  EXPECT_EQ(ti.state()[0], 1.0);
  // A target equal to the current time is reached without a step.
  const PropagateResult<double> r = ti.propagate_until(0.0);
  EXPECT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_EQ(r.n_steps, 0);
}

TEST(Integrator, ProgrammerErrorsThrow) {
  DecayKernel<double> k;
  TaylorIntegrator<double> ti(k);
  EXPECT_THROW(ti.set_state(Vector<double>::Zero(2)), std::invalid_argument);
  EXPECT_THROW(ti.set_params(std::vector<double>{1.0}), std::invalid_argument);  // no params
  EXPECT_THROW(ti.set_modes(std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(ti.evaluate_dense(0.0), std::logic_error);

  auto make = [&](auto edit) {
    TaylorOptions<double> o;
    edit(o);
    return TaylorIntegrator<double>(k, o);
  };
  EXPECT_THROW(make([](auto& o) { o.order = 1; }), std::invalid_argument);
  EXPECT_THROW(make([](auto& o) { o.order = -3; }), std::invalid_argument);
  EXPECT_THROW(make([](auto& o) { o.tol_abs = 0.0; }), std::invalid_argument);
  EXPECT_THROW(make([](auto& o) { o.tol_rel = -1.0; }), std::invalid_argument);
  EXPECT_THROW(make([](auto& o) { o.abs_tol = Vector<double>::Constant(2, 1e-9); }), std::invalid_argument);
  EXPECT_THROW(make([](auto& o) { o.max_step = -1.0; }), std::invalid_argument);
  EXPECT_THROW(make([](auto& o) { o.max_steps = -1; }), std::invalid_argument);
  EXPECT_NO_THROW(make([](auto& o) { o.tol_rel = 0.0; }));  // pure absolute tolerance
}

TEST(Integrator, OrderAndTolerancesResolved) {
  DecayKernel<double> k;
  TaylorIntegrator<double> automatic(k);  // tolerance = machine epsilon
  EXPECT_EQ(automatic.order(), 20);
  TaylorOptions<double> o;
  o.tol_abs = 1e-10;
  o.tol_rel = 1e-15;  // the smallest tolerance sets the order
  EXPECT_EQ(TaylorIntegrator<double>(k, o).order(), 19);
  o.order = 7;
  TaylorIntegrator<double> fixed(k, o);
  EXPECT_EQ(fixed.order(), 7);
  EXPECT_EQ(fixed.abs_tol()[0], 1e-10);
  EXPECT_EQ(fixed.rel_tol()[0], 1e-15);
}

TEST(Integrator, CopiesAreIndependent) {
  DecayKernel<double> k;
  TaylorIntegrator<double> a(k);
  TaylorIntegrator<double> b = a;
  ASSERT_EQ(a.propagate_until(1.0).status, IntegratorStatus::Success);
  EXPECT_EQ(b.time(), 0.0);
  ASSERT_EQ(b.propagate_until(1.0).status, IntegratorStatus::Success);
  EXPECT_EQ(a.state()[0], b.state()[0]);  // deterministic
}

TEST(Integrator, StatusNames) {
  EXPECT_STREQ(to_string(IntegratorStatus::Success), "success");
  EXPECT_STREQ(to_string(IntegratorStatus::MaxSteps), "max-steps");
  EXPECT_STREQ(to_string(IntegratorStatus::NonFinite), "non-finite");
  EXPECT_STREQ(to_string(IntegratorStatus::StepTooSmall), "step-too-small");
  EXPECT_STREQ(to_string(IntegratorStatus::InvalidInput), "invalid-input");
  EXPECT_STREQ(to_string(StepControl::JorbaZou), "jorba-zou");
  EXPECT_STREQ(to_string(StepControl::Paper), "paper");
}

}  // namespace
}  // namespace taylorc
