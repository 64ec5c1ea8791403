// Automatic first step of an adaptive Runge-Kutta method (Hairer, Norsett &
// Wanner, Solving ODEs I, Sec. II.4, the "starting step size" algorithm),
// with Eq. 22 weights and max norms: the step whose explicit-Euler error
// would be 0.01 of the tolerance, from |x|, |f(x)| and one difference
// quotient of f (one extra evaluation).
#pragma once

#include "runtime/kernel/scalar_math.hpp"

namespace taylorc::rk {

// x, f0 = f(t, x), scale_i = eps_i (Eq. 22), y: scratch (n), f1: scratch
// (n); eval(t1, y, f1) evaluates f. Returns |h| <= 100 |h0|, |h0| <= bound.
template <class T, class Eval>
T starting_step(int n, const T* x, const T* f0, const T* scale, int order, int direction, T bound, T t, T* y, T* f1,
                Eval&& eval) {
  T d0 = T(0), d1 = T(0);
  for (int i = 0; i < n; ++i) {
    const T a = math::fabs(x[i]) / scale[i], b = math::fabs(f0[i]) / scale[i];
    if (a > d0) d0 = a;
    if (b > d1) d1 = b;
  }
  T h0 = (d0 < T(1e-5) || d1 < T(1e-5)) ? T(1e-6) : T(0.01) * d0 / d1;
  if (!(h0 > T(0)) || !math::isfinite(h0)) h0 = T(1e-6);
  if (h0 > bound) h0 = bound;
  const T signed_h0 = direction > 0 ? h0 : -h0;
  for (int i = 0; i < n; ++i) y[i] = x[i] + signed_h0 * f0[i];
  eval(t + signed_h0, y, f1);
  T d2 = T(0);
  for (int i = 0; i < n; ++i) {
    const T c = math::fabs(f1[i] - f0[i]) / scale[i];
    if (c > d2 || c != c) d2 = c;
  }
  d2 /= h0;
  const T d = d1 > d2 ? d1 : d2;
  T h1;
  if (!math::isfinite(d)) h1 = h0 * T(1e-3);
  else if (d <= T(1e-15)) h1 = (T(1e-6) > h0 * T(1e-3)) ? T(1e-6) : h0 * T(1e-3);
  else h1 = math::pow(T(0.01) / d, T(1) / T(order + 1));
  const T h = T(100) * h0 < h1 ? T(100) * h0 : h1;
  return h;
}

}  // namespace taylorc::rk
