// Adaptive runs on Kepler (e = 0.5, models/kepler.ode as generated C++):
// RKF5(6) and the odeint baselines against the analytic solution; forward
// and back; long double.
#include <gtest/gtest.h>

#include <cstdio>

#include "model_kepler/kepler.hpp"
#include "runtime/rk/odeint_adapter.hpp"
#include "runtime/rk/rkf_integrator.hpp"
#include "tests/rk/rk_support.hpp"

namespace taylorc::rk {
namespace {

constexpr double kE = 0.5;

double orbits(int n) { return 2.0 * n * testing::pi<double>(); }

TEST(RkfKepler, TenOrbitsAtTolerance1e12) {
  const auto kernel = generated::kepler::make_kernel<double>();
  RkfIntegrator<double> rkf(*kernel, rk_test::tolerance(1e-12));
  const auto x0 = testing::kepler_initial_state<double>(kE);
  for (int i = 0; i < 4; ++i) ASSERT_EQ(rkf.state()[i], x0[i]);  // the model's own initial state
  const double t_end = orbits(10);
  const auto r = rkf.propagate_until(t_end);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_EQ(rkf.time(), t_end);
  const auto err = rk_test::kepler_errors(rkf.state(), kE, t_end);
  std::printf("  RKF5(6) tol 1e-12: %lld steps, %lld rejected, %lld RHS, energy %.2e, position %.2e, velocity %.2e\n",
              static_cast<long long>(r.n_steps), static_cast<long long>(r.n_rejected), static_cast<long long>(r.n_rhs),
              err.energy, err.position, err.velocity);
  // The expected level: a local error <= 1e-12 per step (error per step,
  // not per unit step) over ~2600 steps accumulates to an energy error of a
  // few 1e-10 (secular, not random); the period error it implies makes the
  // along-track position error grow linearly, to ~3e-8 after 10 orbits
  // (measured: energy 4.4e-10, position 3.4e-8, velocity 8.0e-8).
  EXPECT_LT(err.energy, 1.5e-9);
  EXPECT_LT(err.position, 1e-7);
  EXPECT_LT(err.velocity, 2.5e-7);
  // The two are consistent: along-track drift ~ (3/2) (dE/E) n t (n = a = 1).
  EXPECT_LT(err.position, 3 * 1.5 * err.energy * t_end);
  // Cost: 8 evaluations per accepted step, 7 per rejected attempt, the
  // first f and the starting-step estimate.
  EXPECT_EQ(r.n_rhs, 8 * r.n_steps + 7 * r.n_rejected + 2);
  EXPECT_LT(r.n_rejected, r.n_steps / 10);
}

TEST(RkfKepler, ErrorFollowsTheTolerance) {
  const auto kernel = generated::kepler::make_kernel<double>();
  double prev = 0;
  for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    RkfIntegrator<double> rkf(*kernel, rk_test::tolerance(tol));
    const auto r = rkf.propagate_until(orbits(10));
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    const auto err = rk_test::kepler_errors(rkf.state(), kE, orbits(10));
    std::printf("  tol %.0e: %6lld steps, position error %.2e\n", tol, static_cast<long long>(r.n_steps), err.position);
    EXPECT_LT(err.position, 6e4 * tol);  // ~10 orbits of accumulated local errors (see above)
    if (prev > 0) {
      EXPECT_LT(err.position, prev);  // tighter tolerance, smaller error
    }
    prev = err.position;
  }
}

TEST(RkfKepler, BackwardReturnsToTheStart) {
  const auto kernel = generated::kepler::make_kernel<double>();
  RkfIntegrator<double> rkf(*kernel, rk_test::tolerance(1e-12));
  const Vector<double> x0 = rkf.state();
  ASSERT_EQ(rkf.propagate_until(orbits(2)).status, IntegratorStatus::Success);
  const auto r = rkf.propagate_until(0.0);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_EQ(rkf.time(), 0.0);
  EXPECT_LT((rkf.state() - x0).norm(), 3e-8);
  // Backward from t = 0 too: the analytic solution is valid for t < 0.
  RkfIntegrator<double> back(*kernel, rk_test::tolerance(1e-12));
  ASSERT_EQ(back.propagate_until(-orbits(1) - 1.0).status, IntegratorStatus::Success);
  EXPECT_LT(rk_test::kepler_errors(back.state(), kE, -orbits(1) - 1.0).position, 1e-9);
}

TEST(RkfKepler, LongDoubleIsTighter) {
  const auto kernel = generated::kepler::make_kernel<long double>();
  RkfIntegrator<long double> rkf(*kernel, rk_test::tolerance<long double>(1e-15L));
  const auto r = rkf.propagate_until(static_cast<long double>(orbits(2)));
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  const auto err = rk_test::kepler_errors(rkf.state(), kE, orbits(2));
  std::printf("  long double tol 1e-15, 2 orbits: %lld steps, position %.2e\n", static_cast<long long>(r.n_steps),
              err.position);
  EXPECT_LT(err.position, 2e-11);  // 1e-15 local over ~1700 steps
}

TEST(RkfKepler, PerComponentTolerances) {
  const auto kernel = generated::kepler::make_kernel<double>();
  RkOptions<double> o;
  o.abs_tol = Vector<double>::Constant(4, 1e-12);
  o.rel_tol = Vector<double>::Constant(4, 1e-12);
  o.abs_tol[1] = 1e-6;  // y loosely
  RkfIntegrator<double> loose(*kernel, o);
  RkfIntegrator<double> tight(*kernel, rk_test::tolerance(1e-12));
  const auto a = loose.propagate_until(orbits(1));
  const auto b = tight.propagate_until(orbits(1));
  ASSERT_EQ(a.status, IntegratorStatus::Success);
  ASSERT_EQ(b.status, IntegratorStatus::Success);
  EXPECT_LT(a.n_steps, b.n_steps);
}

struct OdeintCase {
  OdeintMethod method;
  OdeintNorm norm;
};

class OdeintKepler : public ::testing::TestWithParam<OdeintCase> {};

TEST_P(OdeintKepler, TenOrbitsAgreeWithTheAnalyticSolution) {
  const auto kernel = generated::kepler::make_kernel<double>();
  for (double tol : {1e-8, 1e-12}) {
    OdeintOptions<double> o;
    o.tol_abs = o.tol_rel = tol;
    o.norm = GetParam().norm;
    OdeintIntegrator<double> ode(*kernel, GetParam().method, o);
    const auto r = ode.propagate_until(orbits(10));
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    EXPECT_EQ(ode.time(), orbits(10));
    const auto err = rk_test::kepler_errors(ode.state(), kE, orbits(10));
    std::printf("  %s (%s) tol %.0e: %lld steps, ~%lld rejected, %lld RHS, energy %.2e, position %.2e\n",
                to_string(GetParam().method), GetParam().norm == OdeintNorm::eq22 ? "eq22" : "native", tol,
                static_cast<long long>(r.n_steps), static_cast<long long>(r.n_rejected),
                static_cast<long long>(r.n_rhs), err.energy, err.position);
    // Their controllers keep the global error nearer the tolerance than
    // RKF5(6)'s (dopri5 propagates the higher order; rkf78 is 8th order).
    EXPECT_LT(err.position, 1e4 * tol);
    EXPECT_LT(err.energy, 300 * tol);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, OdeintKepler,
                         ::testing::Values(OdeintCase{OdeintMethod::dopri5, OdeintNorm::eq22},
                                           OdeintCase{OdeintMethod::fehlberg78, OdeintNorm::eq22},
                                           OdeintCase{OdeintMethod::dopri5, OdeintNorm::native},
                                           OdeintCase{OdeintMethod::fehlberg78, OdeintNorm::native}),
                         [](const auto& p) {
                           return std::string(to_string(p.param.method)) +
                                  (p.param.norm == OdeintNorm::eq22 ? "_eq22" : "_native");
                         });

TEST(OdeintKepler, GridStepsOntoEveryPoint) {
  const auto kernel = generated::kepler::make_kernel<double>();
  OdeintOptions<double> o;
  o.tol_abs = o.tol_rel = 1e-12;
  OdeintIntegrator<double> ode(*kernel, OdeintMethod::fehlberg78, o);
  std::vector<double> grid;
  for (int j = 0; j <= 20; ++j) grid.push_back(0.5 * j);
  const auto r = ode.propagate_grid(grid);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  ASSERT_EQ(r.states.rows(), 21);
  for (int j = 0; j <= 20; ++j) {
    const Vector<double> x = r.states.row(j).transpose();
    EXPECT_LT(rk_test::kepler_errors(x, kE, grid[static_cast<std::size_t>(j)]).position, 1e-10) << j;
  }
}

}  // namespace
}  // namespace taylorc::rk
