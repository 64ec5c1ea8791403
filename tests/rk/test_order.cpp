// Convergence order of RKF5(6): fixed-step runs (no error control), global
// error ~ h^5 on smooth problems; the embedded estimate ~ h^6 per step and
// asymptotically equal to minus the true local error of the propagated
// solution.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "runtime/rk/rkf_integrator.hpp"
#include "tests/rk/rk_support.hpp"
#include "tests/support/kepler_analytic.hpp"
#include "tests/support/kepler_kernel.hpp"

namespace taylorc::rk {
namespace {

using testing::kepler_initial_state;
using testing::kepler_state;
using testing::ReferenceReal;

template <class T>
RkOptions<T> fixed(T h) {
  RkOptions<T> o;
  o.fixed_step = true;
  o.initial_step = h;
  return o;
}

// Global error of fixed steps on Kepler (e = 0.5) over one orbit.
double kepler_fixed_error(int n_steps) {
  testing::KeplerKernel<double> k;
  const double e = 0.5, t_end = 2 * testing::pi<double>();
  RkfIntegrator<double> rkf(k, fixed(t_end / n_steps));
  rkf.set_state(rk_test::to_vector(kepler_initial_state<double>(e)));
  const auto r = rkf.propagate_until(t_end);
  EXPECT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_EQ(r.n_steps, n_steps);
  // 8 per step (stage 1 is the previous step's f(x_{n+1})), plus the first f.
  EXPECT_EQ(r.n_rhs, 8LL * n_steps + 1);
  const auto ref = kepler_state<ReferenceReal>(ReferenceReal(e), ReferenceReal(t_end));
  double err = 0;
  for (int i = 0; i < 4; ++i) err = std::max(err, std::abs(rkf.state()[i] - static_cast<double>(ref[i])));
  return err;
}

TEST(RkfOrder, GlobalErrorOfFixedStepsOnKeplerIsFifthOrder) {
  std::vector<int> ns{100, 200, 400, 800, 1600};
  std::vector<double> err;
  for (int n : ns) err.push_back(kepler_fixed_error(n));
  std::printf("  Kepler e=0.5, one orbit, fixed steps:\n");
  for (std::size_t i = 0; i < ns.size(); ++i) {
    const double p = i == 0 ? 0 : std::log2(err[i - 1] / err[i]);
    std::printf("    N = %5d  max error %.3e  observed order %.3f\n", ns[i], err[i], p);
    if (i >= 2) {  // asymptotic range
      EXPECT_GT(p, 4.7) << ns[i];
      EXPECT_LT(p, 5.4) << ns[i];
    }
  }
}

TEST(RkfOrder, GlobalErrorOnLinearDecayIsFifthOrder) {
  const auto k = rk_test::kernel_from("model decay\nstate x = 1\nder x = -x\n");
  std::vector<double> err;
  std::printf("  x' = -x on [0, 2], fixed steps:\n");
  for (int n : {5, 10, 20, 40, 80}) {
    RkfIntegrator<double> rkf(*k, fixed(2.0 / n));
    const auto r = rkf.propagate_until(2.0);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    err.push_back(std::abs(rkf.state()[0] - std::exp(-2.0)));
    const double p = err.size() == 1 ? 0 : std::log2(err[err.size() - 2] / err.back());
    std::printf("    N = %3d  error %.3e  observed order %.3f\n", n, err.back(), p);
    if (err.size() >= 4) {
      EXPECT_GT(p, 4.8);
      EXPECT_LT(p, 5.2);
    }
  }
}

TEST(RkfOrder, EmbeddedEstimateIsSixthOrderAndTracksTheLocalError) {
  testing::KeplerKernel<long double> k;
  const long double e = 0.5L;
  std::printf("  one step from periapsis (e=0.5), long double:\n");
  double prev_est = 0, prev_true = 0;
  for (long double h : {0.2L, 0.1L, 0.05L, 0.025L, 0.0125L}) {
    RkfIntegrator<long double> rkf(k, fixed(h));
    rkf.set_state(rk_test::to_vector(kepler_initial_state<long double>(e)));
    const auto s = rkf.step(h);
    ASSERT_EQ(s.status, IntegratorStatus::Success);
    const auto ref = kepler_state<ReferenceReal>(ReferenceReal(e), ReferenceReal(h));
    double est = 0, tru = 0, diff = 0;
    for (int i = 0; i < 4; ++i) {
      const long double local = rkf.state()[i] - static_cast<long double>(ref[i]);  // x5 - exact
      est = std::max(est, static_cast<double>(std::abs(rkf.last_error()[i])));
      tru = std::max(tru, static_cast<double>(std::abs(local)));
      // err = x6 - x5 = (x6 - exact) - (x5 - exact) ~ -(x5 - exact).
      diff = std::max(diff, static_cast<double>(std::abs(rkf.last_error()[i] + local)));
    }
    const double p_est = prev_est > 0 ? std::log2(prev_est / est) : 0;
    const double p_true = prev_true > 0 ? std::log2(prev_true / tru) : 0;
    std::printf("    h = %.4f  estimate %.3e (order %.2f)  true local error %.3e (order %.2f)  |est + true| %.2e\n",
                static_cast<double>(h), est, p_est, tru, p_true, diff);
    if (h < 0.06L) {
      EXPECT_NEAR(p_est, 6.0, 0.35);
      EXPECT_NEAR(p_true, 6.0, 0.35);
      EXPECT_LT(diff, 0.15 * tru);  // the estimate is the local error to leading order
    }
    prev_est = est;
    prev_true = tru;
  }
}

}  // namespace
}  // namespace taylorc::rk
