// Scalar helpers of the Runge-Kutta integrators, for every T of
// scalar_math.hpp (double, long double, __float128).
#pragma once

#include "runtime/kernel/scalar_math.hpp"

namespace taylorc::rk::detail {

template <class T>
T abs_value(T x) {
  return math::fabs(x);
}

// a > b ? a : b (and b for a NaN a), as written in the integrators.
template <class T>
T max_of(T a, T b) {
  return a > b ? a : b;
}

template <class T>
T min_of(T a, T b) {
  return a < b ? a : b;
}

}  // namespace taylorc::rk::detail
