// long double and __float128 (where the build has it:
// tests/support/reference_real.hpp): the same integrator at tighter
// tolerances, and the pieces that make extended precision work (Eigen traits, time sum).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "runtime/integrator/extended_time.hpp"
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
using testing::relative_energy_error;

#ifdef TAYLORC_HAS_FLOAT128
using f128 = __float128;
#endif

template <class T>
struct Accuracy {
  T tol;
  int orbits;
  double energy;    // bound on the relative energy error
  double position;  // bound on the position error
};

template <class T>
void kepler_accuracy(StepControl control, const Accuracy<T>& a) {
  const T e = T(0.5);
  const T t_end = T(2 * a.orbits) * pi<T>();
  KeplerKernel<T> k;
  TaylorIntegrator<T> ti = kepler_integrator(k, options_with(control, 0, a.tol), e);
  const Vector<T> x0 = ti.state();
  const PropagateResult<T> r = ti.propagate_until(t_end);
  ASSERT_EQ(r.status, IntegratorStatus::Success);
  EXPECT_TRUE(ti.time() == t_end);
  const double de = relative_energy_error(ti.state(), x0);
  const double dr = position_error<ReferenceReal>(ti.state(), e, t_end);
  EXPECT_LT(de, a.energy);
  EXPECT_LT(dr, a.position);
  std::printf("[ info ] %s K=%d: %lld steps, energy %.2e, position %.2e\n", to_string(control), ti.order(),
              static_cast<long long>(r.n_steps), de, dr);
}

class ExtendedByController : public ::testing::TestWithParam<StepControl> {};

INSTANTIATE_TEST_SUITE_P(Controllers, ExtendedByController,
                         ::testing::Values(StepControl::JorbaZou, StepControl::Paper), testing::controller_test_name);

// 100 orbits at 1e-18: a thousand times tighter than the double acceptance.
TEST_P(ExtendedByController, LongDoubleKepler) {
  kepler_accuracy<long double>(GetParam(), {1e-18L, 100, 1e-16, 1e-14});
}

// 10 orbits at 1e-28 (order 34; software arithmetic, so fewer orbits).
TEST_P(ExtendedByController, Float128Kepler) {
#ifdef TAYLORC_HAS_FLOAT128
  kepler_accuracy<f128>(GetParam(), {f128(1e-28), 10, 1e-28, 1e-27});
#else
  TAYLORC_SKIP_WITHOUT_FLOAT128();
#endif
}

TEST(Float128, DecayToFullPrecision) {
#ifdef TAYLORC_HAS_FLOAT128
  testing::DecayKernel<f128> k;
  TaylorIntegrator<f128> ti(k);  // tolerance = epsilon of __float128: order 40
  EXPECT_EQ(ti.order(), 40);
  ASSERT_EQ(ti.propagate_until(f128(5)).status, IntegratorStatus::Success);
  const f128 exact = math::exp(f128(-5));
  EXPECT_LT(static_cast<double>(math::fabs(ti.state()[0] - exact) / exact), 1e-32);
#else
  TAYLORC_SKIP_WITHOUT_FLOAT128();
#endif
}

TEST(Float128, EigenTraits) {
#ifdef TAYLORC_HAS_FLOAT128
  using Traits = Eigen::NumTraits<f128>;
  EXPECT_TRUE(Traits::epsilon() == math::epsilon<f128>());
  EXPECT_GT(static_cast<double>(Traits::highest()), 1e300);
  EXPECT_EQ(int(Traits::IsSigned), 1);
  EXPECT_EQ(Traits::digits(), 113);
  Vector<f128> v(3);
  v << f128(3), f128(-4), f128(12);
  EXPECT_TRUE(v.norm() == f128(13));
  EXPECT_TRUE(v.cwiseAbs().maxCoeff() == f128(12));
  EXPECT_TRUE((v * f128(2)).sum() == f128(22));
#else
  TAYLORC_SKIP_WITHOUT_FLOAT128();
#endif
}

TEST(ExtendedTime, SumIsExactToDoublePrecisionSquared) {
  // 10^6 steps of fl(0.1): the plain double sum drifts by ~1e-10, the
  // double-length one stays within ~1e-22 of the exact sum.
  ExtendedTime<double> t;
  double plain = 0;
  const double h = 0.1;
  for (int i = 0; i < 1000000; ++i) {
    t.add(h);
    plain += h;
  }
  // The exact sum h * 10^6 (53 + 20 bits) as p + q: p rounded, q = h * 10^6 - p
  // exactly (fma). The differences to it are exact where their terms are
  // within a factor 2 (Sterbenz); the last one rounds at ~1e-28.
  const double n = 1000000, p = h * n, q = std::fma(h, n, -p);
  const double err = std::abs((t.hi() - p) + (t.lo() - q));
  const double plain_err = std::abs((plain - p) - q);
  EXPECT_LT(err, 1e-20);
  EXPECT_GT(plain_err, 1e-12);
  EXPECT_EQ(t.distance_to(t.hi()), -t.lo());
  // Crossing zero backwards keeps it normalised.
  ExtendedTime<double> u(0.3);
  for (int i = 0; i < 6; ++i) u.add(-0.1);
  EXPECT_LT(std::abs(u.value() - (0.3 - 6 * 0.1)), 1e-16);
}

}  // namespace
}  // namespace taylorc
