// The acceptance runs of the core, on the product's own pipeline: the Kepler
// model file compiled to C++ at build time, integrated for 100 orbits and
// compared with the analytic solution, for both step controllers, fixed and
// automatic order; long double and __float128 tighter.
#include <gtest/gtest.h>

#include <cmath>

#include "model_kepler/kepler.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/kepler_analytic.hpp"

namespace taylorc {
namespace {

struct KeplerRun {
  StepControl controller;
  int order;
};

template <class T>
void check_orbits(const KeplerRun& run, T tol, int orbits, double energy_bound, double position_bound) {
  const auto kernel = generated::kepler::make_kernel<T>();
  TaylorOptions<T> opts;
  opts.order = run.order;
  opts.controller = run.controller;
  opts.tol_abs = opts.tol_rel = tol;
  TaylorIntegrator<T> ti(*kernel, opts);  // initial state from the model: e = 0.5 at periapsis
  const T e = T(0.5);
  const auto x0 = testing::kepler_initial_state<T>(e);
  for (int i = 0; i < 4; ++i) ASSERT_EQ(static_cast<double>(ti.state()[i]), static_cast<double>(x0[i]));

  const T t_end = T(2 * orbits) * testing::pi<T>();
  const auto r = ti.propagate_until(t_end);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  const auto& x = ti.state();
  const T e0 = testing::kepler_energy<T>(x0[0], x0[1], x0[2], x0[3]);
  const T e1 = testing::kepler_energy<T>(x[0], x[1], x[2], x[3]);
  const auto exact = testing::kepler_state<T>(e, t_end);
  const double energy_error = static_cast<double>(math::fabs((e1 - e0) / e0));
  const double position_error =
      static_cast<double>(math::sqrt((x[0] - exact[0]) * (x[0] - exact[0]) + (x[1] - exact[1]) * (x[1] - exact[1])));
  EXPECT_LT(energy_error, energy_bound);
  EXPECT_LT(position_error, position_bound);
  std::printf("  %s order %d: %lld steps, energy %.2e, position %.2e\n", to_string(run.controller), ti.order(),
              static_cast<long long>(r.n_steps), energy_error, position_error);
}

class KeplerGenerated : public ::testing::TestWithParam<KeplerRun> {};

TEST_P(KeplerGenerated, HundredOrbitsDouble) { check_orbits<double>(GetParam(), 1e-15, 100, 1e-13, 1e-11); }
TEST_P(KeplerGenerated, TenOrbitsLongDouble) { check_orbits<long double>(GetParam(), 1e-18L, 10, 1e-16, 1e-14); }
#ifdef TAYLORC_HAS_FLOAT128
TEST_P(KeplerGenerated, TwoOrbitsFloat128) {
  KeplerRun run = GetParam();
  if (run.order != 0) run.order = 30;  // a fixed order fit for 1e-28
  check_orbits<__float128>(run, __float128(1e-28), 2, 1e-26, 1e-24);
}
#endif

INSTANTIATE_TEST_SUITE_P(Controllers, KeplerGenerated,
                         ::testing::Values(KeplerRun{StepControl::JorbaZou, 0}, KeplerRun{StepControl::JorbaZou, 20},
                                           KeplerRun{StepControl::Paper, 0}, KeplerRun{StepControl::Paper, 20}),
                         [](const auto& info) {
                           return std::string(info.param.controller == StepControl::Paper ? "Paper" : "JorbaZou") +
                                  (info.param.order == 0 ? "Auto" : "Fixed" + std::to_string(info.param.order));
                         });

}  // namespace
}  // namespace taylorc
