// Small helpers shared by the integrator tests: Kepler set-up at periapsis
// and error measures against the analytic solution.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/kepler_analytic.hpp"
#include "tests/support/kepler_kernel.hpp"

namespace taylorc::testing {

// Test-name suffix of a controller-parametrised test.
inline std::string controller_test_name(const ::testing::TestParamInfo<StepControl>& p) {
  return p.param == StepControl::Paper ? "Paper" : "JorbaZou";
}

template <class T>
Vector<T> to_vector(const std::array<T, 4>& a) {
  Vector<T> v(4);
  for (int i = 0; i < 4; ++i) v[i] = a[i];
  return v;
}

template <class T>
TaylorOptions<T> options_with(StepControl c, int order, T tol) {
  TaylorOptions<T> o;
  o.controller = c;
  o.order = order;
  o.tol_abs = tol;
  o.tol_rel = tol;
  return o;
}

// Integrator over `kernel` at periapsis of an orbit with eccentricity e.
template <class T>
TaylorIntegrator<T> kepler_integrator(const KeplerKernel<T>& kernel, TaylorOptions<T> o, T e) {
  TaylorIntegrator<T> ti(kernel, std::move(o));
  ti.set_state(to_vector(kepler_initial_state<T>(e)));
  return ti;
}

// |r - r_ref| with the reference evaluated in R (wider than or equal to T).
template <class R, class T>
double position_error(const Vector<T>& x, T e, T t) {
  const std::array<R, 4> ref = kepler_state<R>(R(e), R(t));
  const R dx = R(x[0]) - ref[0], dy = R(x[1]) - ref[1];
  return static_cast<double>(math::sqrt(dx * dx + dy * dy));
}

template <class R, class T>
double velocity_error(const Vector<T>& x, T e, T t) {
  const std::array<R, 4> ref = kepler_state<R>(R(e), R(t));
  const R dx = R(x[2]) - ref[2], dy = R(x[3]) - ref[3];
  return static_cast<double>(math::sqrt(dx * dx + dy * dy));
}

template <class T>
double relative_energy_error(const Vector<T>& x, const Vector<T>& x0) {
  const T e0 = kepler_energy(x0[0], x0[1], x0[2], x0[3]);
  const T e1 = kepler_energy(x[0], x[1], x[2], x[3]);
  return static_cast<double>(math::fabs((e1 - e0) / e0));
}

}  // namespace taylorc::testing
