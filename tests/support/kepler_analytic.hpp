// Analytic solution of the planar Kepler problem for mu = 1, a = 1: the
// reference the integrator tests compare against.
//
// Start at periapsis at t = 0: x = 1 - e, y = 0, vx = 0,
// vy = sqrt((1 + e) / (1 - e)); the mean motion is 1, so M = t. The
// eccentric anomaly solves Kepler's equation E - e sin E = M (Newton, to
// full precision of R); then
//     x = cos E - e,          y = sqrt(1 - e^2) sin E,
//     vx = -sin E / (1 - e cos E),   vy = sqrt(1 - e^2) cos E / (1 - e cos E).
// Evaluate in a wider R than the integrator's T (ReferenceReal for double:
// tests/support/reference_real.hpp) so the reference error is negligible.
#pragma once

#include <array>

#include "runtime/kernel/scalar_math.hpp"
#include "tests/support/reference_real.hpp"

namespace taylorc::testing {

template <class R>
R pi() {
  return R(4) * math::atan(R(1));
}

// E - e sin E = M, e in [0, 1).
template <class R>
R solve_kepler_equation(R e, R mean_anomaly) {
  const R two_pi = R(2) * pi<R>();
  // Reduce M to [-pi, pi]: the Newton iteration below then converges from E = M
  // (or pi for large e), and sin/cos are evaluated on small arguments.
  const R m = mean_anomaly - two_pi * math::floor(mean_anomaly / two_pi + R(0.5));
  R E = e < R(0.8) ? m : (m < R(0) ? -pi<R>() : pi<R>());
  for (int it = 0; it < 100; ++it) {
    const R f = E - e * math::sin(E) - m;
    const R d = f / (R(1) - e * math::cos(E));
    E -= d;
    if (math::fabs(d) <= R(4) * math::epsilon<R>() * (R(1) + math::fabs(E))) {
      // One more iteration polishes the last bits (quadratic convergence).
      E -= (E - e * math::sin(E) - m) / (R(1) - e * math::cos(E));
      break;
    }
  }
  return E;
}

// {x, y, vx, vy} at time t.
template <class R>
std::array<R, 4> kepler_state(R e, R t) {
  const R E = solve_kepler_equation(e, t);
  const R s = math::sin(E), c = math::cos(E);
  const R b = math::sqrt(R(1) - e * e);
  const R denom = R(1) - e * c;
  return {c - e, b * s, -s / denom, b * c / denom};
}

template <class R>
std::array<R, 4> kepler_initial_state(R e) {
  return {R(1) - e, R(0), R(0), math::sqrt((R(1) + e) / (R(1) - e))};
}

// Specific orbital energy v^2/2 - 1/r (mu = 1).
template <class T>
T kepler_energy(T x, T y, T vx, T vy) {
  return (vx * vx + vy * vy) / T(2) - T(1) / math::sqrt(x * x + y * y);
}

}  // namespace taylorc::testing
