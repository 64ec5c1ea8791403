// Helpers of the RK tests: models from source text through the interpreter,
// options with a tolerance, Kepler errors against the analytic solution.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "runtime/rk/rk_options.hpp"
#include "tests/support/discontinuous_models.hpp"
#include "tests/support/kepler_analytic.hpp"

namespace taylorc::rk_test {

using testing::kernel_from;

template <class T>
Vector<T> to_vector(const std::array<T, 4>& a) {
  Vector<T> v(4);
  for (int i = 0; i < 4; ++i) v[i] = a[i];
  return v;
}

template <class T = double>
rk::RkOptions<T> tolerance(T tol, bool gstop = true) {
  rk::RkOptions<T> o;
  o.tol_abs = o.tol_rel = tol;
  o.gstop = gstop;
  return o;
}

struct KeplerErrors {
  double energy = 0;    // |(E - E0) / E0|
  double position = 0;  // |r - r_ref|
  double velocity = 0;
};

// Errors of a Kepler state (x, y, vx, vy) at time t, e the eccentricity (mu = 1, a = 1, periapsis at 0).
template <class V>
KeplerErrors kepler_errors(const V& x, double e, double t) {
  using R = testing::ReferenceReal;
  const auto ref = testing::kepler_state<R>(R(e), R(t));
  const auto x0 = testing::kepler_initial_state<R>(R(e));
  const R e0 = testing::kepler_energy<R>(x0[0], x0[1], x0[2], x0[3]);
  const R e1 = testing::kepler_energy<R>(R(x[0]), R(x[1]), R(x[2]), R(x[3]));
  KeplerErrors out;
  out.energy = static_cast<double>(math::fabs((e1 - e0) / e0));
  const R dx = R(x[0]) - ref[0], dy = R(x[1]) - ref[1], dvx = R(x[2]) - ref[2], dvy = R(x[3]) - ref[3];
  out.position = static_cast<double>(math::sqrt(dx * dx + dy * dy));
  out.velocity = static_cast<double>(math::sqrt(dvx * dvx + dvy * dvy));
  return out;
}

}  // namespace taylorc::rk_test
