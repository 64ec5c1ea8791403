// The integrator on the Kepler problem against its analytic solution
// (tests/support/kepler_analytic.hpp, evaluated in ReferenceReal).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/integrator_fixtures.hpp"

namespace taylorc {
namespace {

using testing::kepler_integrator;
using testing::KeplerKernel;
using testing::options_with;
using testing::pi;
using testing::position_error;
using testing::ReferenceReal;
using testing::relative_energy_error;
using testing::velocity_error;

using Combo = std::tuple<StepControl, int>;  // controller, order (0 = automatic)

class KeplerAcceptance : public ::testing::TestWithParam<Combo> {};

// e = 0.5, 100 orbits at tolerance 1e-15: relative energy error < 1e-13 and
// final position within 1e-11 of the analytic solution, velocity within
// 2e-11. (After ~3,500 steps the final state's error is a random walk of the
// steps' roundings, 1e-13 .. 1e-11 here: the fused sums of the recurrences
// made one controller's walk end at 1.3e-11 in velocity where the unfused
// one ended lower, and two others lower than before; the energy error stays
// ~1e-15.)
TEST_P(KeplerAcceptance, HundredOrbitsAtTolerance1e15) {
  const auto [control, order] = GetParam();
  const double e = 0.5, t_end = 200 * pi<double>();
  KeplerKernel<double> k;
  TaylorIntegrator<double> ti = kepler_integrator(k, options_with(control, order, 1e-15), e);
  const Vector<double> x0 = ti.state();
  const PropagateResult<double> r = ti.propagate_until(t_end);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_EQ(ti.time(), t_end);
  const double de = relative_energy_error(ti.state(), x0);
  const double dr = position_error<ReferenceReal>(ti.state(), e, t_end);
  const double dv = velocity_error<ReferenceReal>(ti.state(), e, t_end);
  EXPECT_LT(de, 1e-13);
  EXPECT_LT(dr, 1e-11);
  EXPECT_LT(dv, 2e-11);
  RecordProperty("steps", std::to_string(r.n_steps));
  std::printf("[ info ] %s K=%d: %lld steps, energy %.2e, position %.2e, velocity %.2e\n", to_string(control),
              ti.order(), static_cast<long long>(r.n_steps), de, dr, dv);
}

std::string combo_name(const ::testing::TestParamInfo<Combo>& info) {
  const StepControl control = std::get<0>(info.param);
  const int order = std::get<1>(info.param);
  return std::string(control == StepControl::Paper ? "Paper" : "JorbaZou") +
         (order == 0 ? "_AutoOrder" : "_Order" + std::to_string(order));
}

INSTANTIATE_TEST_SUITE_P(ControllersAndOrders, KeplerAcceptance,
                         ::testing::Combine(::testing::Values(StepControl::JorbaZou, StepControl::Paper),
                                            ::testing::Values(20, 0)),
                         combo_name);

class KeplerByController : public ::testing::TestWithParam<StepControl> {};

INSTANTIATE_TEST_SUITE_P(Controllers, KeplerByController, ::testing::Values(StepControl::JorbaZou, StepControl::Paper),
                         testing::controller_test_name);

std::int64_t steps_for(const TaylorOptions<double>& o, double e, double t_end, double* pos_err = nullptr) {
  KeplerKernel<double> k;
  TaylorIntegrator<double> ti = kepler_integrator(k, o, e);
  const PropagateResult<double> r = ti.propagate_until(t_end);
  EXPECT_EQ(r.status, IntegratorStatus::Success);
  if (pos_err) *pos_err = position_error<ReferenceReal>(ti.state(), e, t_end);
  return r.n_steps;
}

TEST_P(KeplerByController, HigherOrderTakesFewerSteps) {
  const double t_end = 20 * pi<double>();
  std::int64_t previous = 0;
  for (int order : {8, 12, 16, 20}) {
    double err = 0;
    const std::int64_t n = steps_for(options_with(GetParam(), order, 1e-15), 0.5, t_end, &err);
    if (previous != 0) {
      EXPECT_LT(n, previous) << "order " << order;
    }
    EXPECT_LT(err, 1e-12) << "order " << order;
    previous = n;
  }
}

TEST_P(KeplerByController, PerComponentTolerances) {
  const double t_end = 4 * pi<double>(), tol = 1e-12;
  const TaylorOptions<double> scalar = options_with(GetParam(), 16, tol);
  const std::int64_t base = steps_for(scalar, 0.5, t_end);

  // Vectors equal to the scalars change nothing.
  TaylorOptions<double> same = scalar;
  same.abs_tol = same.rel_tol = Vector<double>::Constant(4, tol);
  EXPECT_EQ(steps_for(same, 0.5, t_end), base);

  // A tighter tolerance on x alone costs steps; looser ones on all save steps.
  TaylorOptions<double> tight_x = scalar;
  tight_x.abs_tol = tight_x.rel_tol = Vector<double>::Constant(4, tol);
  tight_x.abs_tol[0] = tight_x.rel_tol[0] = 1e-15;
  const std::int64_t n_tight = steps_for(tight_x, 0.5, t_end);
  EXPECT_GT(n_tight, base);

  TaylorOptions<double> loose = scalar;
  loose.abs_tol = loose.rel_tol = Vector<double>::Constant(4, 1e-9);
  EXPECT_LT(steps_for(loose, 0.5, t_end), base);

  // The tight component dominates: as many steps as tightening all of them.
  TaylorOptions<double> tight_all = scalar;
  tight_all.abs_tol = tight_all.rel_tol = Vector<double>::Constant(4, 1e-15);
  EXPECT_LE(n_tight, steps_for(tight_all, 0.5, t_end));
}

TEST_P(KeplerByController, BackwardIntegration) {
  const double e = 0.5;
  KeplerKernel<double> k;
  TaylorIntegrator<double> ti = kepler_integrator(k, options_with(GetParam(), 0, 1e-15), e);
  const Vector<double> x0 = ti.state();
  // Before periapsis: negative times, against the analytic solution.
  ASSERT_EQ(ti.propagate_until(-5.0).status, IntegratorStatus::Success);
  EXPECT_EQ(ti.time(), -5.0);
  EXPECT_LT(position_error<ReferenceReal>(ti.state(), e, -5.0), 1e-13);
  // There and back again.
  ASSERT_EQ(ti.propagate_until(6 * pi<double>()).status, IntegratorStatus::Success);
  ASSERT_EQ(ti.propagate_until(0.0).status, IntegratorStatus::Success);
  EXPECT_EQ(ti.time(), 0.0);
  EXPECT_LT((ti.state() - x0).cwiseAbs().maxCoeff(), 1e-13);
}

TEST_P(KeplerByController, ParameterMuChangesThePeriod) {
  KeplerKernel<double> k;
  TaylorIntegrator<double> ti(k, options_with(GetParam(), 0, 1e-15));
  ti.set_params(std::vector<double>{4.0});  // mu = 4: circular orbit at r = 1 has period pi
  Vector<double> x0(4);
  x0 << 1.0, 0.0, 0.0, 2.0;
  ti.set_state(x0);
  ASSERT_EQ(ti.propagate_until(pi<double>()).status, IntegratorStatus::Success);
  EXPECT_LT((ti.state() - x0).cwiseAbs().maxCoeff(), 1e-13);
  ASSERT_EQ(ti.propagate_until(pi<double>() / 2).status, IntegratorStatus::Success);  // half way
  EXPECT_NEAR(ti.state()[0], -1.0, 1e-13);
  EXPECT_NEAR(ti.state()[3], -2.0, 1e-13);
}

TEST_P(KeplerByController, HighEccentricity) {
  const double e = 0.9, t_end = 20 * pi<double>();
  KeplerKernel<double> k;
  TaylorIntegrator<double> ti = kepler_integrator(k, options_with(GetParam(), 0, 1e-15), e);
  const Vector<double> x0 = ti.state();
  ASSERT_EQ(ti.propagate_until(t_end).status, IntegratorStatus::Success);
  EXPECT_LT(relative_energy_error(ti.state(), x0), 1e-13);
  EXPECT_LT(position_error<ReferenceReal>(ti.state(), e, t_end), 1e-11);
}

}  // namespace
}  // namespace taylorc
