// The arithmetic of one RKF5(6) step (rkf56_tableau.hpp) for RkfIntegrator:
// the stages, the embedded error estimate and the state update, written out
// with the tableau's zeros skipped (as a hand-optimised implementation
// would be). f is evaluated through a callable eval(t, y, f).
#pragma once

#include "runtime/integrator/extended_time.hpp"
#include "runtime/kernel/scalar_math.hpp"
#include "runtime/rk/rkf56_tableau.hpp"

namespace taylorc::rk {

// The tableau as constants of T (exact to T's precision).
template <class T>
struct Rkf56Coef {
  static constexpr T c2 = value_of<T>(Rkf56::c[1]);
  static constexpr T c3 = value_of<T>(Rkf56::c[2]);
  static constexpr T c4 = value_of<T>(Rkf56::c[3]);
  static constexpr T c5 = value_of<T>(Rkf56::c[4]);
  static constexpr T a21 = value_of<T>(Rkf56::a[1][0]);
  static constexpr T a31 = value_of<T>(Rkf56::a[2][0]);
  static constexpr T a32 = value_of<T>(Rkf56::a[2][1]);
  static constexpr T a41 = value_of<T>(Rkf56::a[3][0]);
  static constexpr T a42 = value_of<T>(Rkf56::a[3][1]);
  static constexpr T a43 = value_of<T>(Rkf56::a[3][2]);
  static constexpr T a51 = value_of<T>(Rkf56::a[4][0]);
  static constexpr T a52 = value_of<T>(Rkf56::a[4][1]);
  static constexpr T a53 = value_of<T>(Rkf56::a[4][2]);
  static constexpr T a54 = value_of<T>(Rkf56::a[4][3]);
  static constexpr T a61 = value_of<T>(Rkf56::a[5][0]);
  static constexpr T a62 = value_of<T>(Rkf56::a[5][1]);
  static constexpr T a63 = value_of<T>(Rkf56::a[5][2]);
  static constexpr T a64 = value_of<T>(Rkf56::a[5][3]);
  static constexpr T a65 = value_of<T>(Rkf56::a[5][4]);
  static constexpr T a71 = value_of<T>(Rkf56::a[6][0]);
  static constexpr T a73 = value_of<T>(Rkf56::a[6][2]);
  static constexpr T a74 = value_of<T>(Rkf56::a[6][3]);
  static constexpr T a75 = value_of<T>(Rkf56::a[6][4]);
  static constexpr T a81 = value_of<T>(Rkf56::a[7][0]);
  static constexpr T a82 = value_of<T>(Rkf56::a[7][1]);
  static constexpr T a83 = value_of<T>(Rkf56::a[7][2]);
  static constexpr T a84 = value_of<T>(Rkf56::a[7][3]);
  static constexpr T a85 = value_of<T>(Rkf56::a[7][4]);
  static constexpr T a87 = value_of<T>(Rkf56::a[7][6]);
  static constexpr T b1 = value_of<T>(Rkf56::b[0]);
  static constexpr T b3 = value_of<T>(Rkf56::b[2]);
  static constexpr T b4 = value_of<T>(Rkf56::b[3]);
  static constexpr T b5 = value_of<T>(Rkf56::b[4]);
  static constexpr T b6 = value_of<T>(Rkf56::b[5]);
  // bhat - b = e (-1, 0, 0, 0, 0, -1, 1, 1)
  static constexpr T e = value_of<T>(Rkf56::bhat[6]);
};

// The zero-valued entries the stage formulas skip, checked once here.
static_assert(Rkf56::a[6][1].num == 0 && Rkf56::a[6][5].num == 0 && Rkf56::a[7][5].num == 0);
static_assert(Rkf56::b[1].num == 0 && Rkf56::b[6].num == 0 && Rkf56::b[7].num == 0);
static_assert(Rkf56::c[6].num == 0 && Rkf56::c[5].num == 1 && Rkf56::c[5].den == 1 && Rkf56::c[7].num == 1 &&
              Rkf56::c[7].den == 1);

// Stages 2..6 of a step h from (time, x) with k1 = f there into k (n
// values each: k2 .. k6), and with `embedded` also stages 7 and 8 (k7, k8,
// for the error estimate); y is scratch.
template <class T, class Eval>
void rkf56_stages(int n, const ExtendedTime<T>& time, const T* x, const T* k1, T* k, T* y, T h, bool embedded,
                  Eval&& eval) {
  using C = Rkf56Coef<T>;
  const T t = time.hi(), tl = time.lo();
  T* k2 = k;
  T* k3 = k2 + n;
  T* k4 = k3 + n;
  T* k5 = k4 + n;
  T* k6 = k5 + n;
  T* k7 = k6 + n;
  T* k8 = k7 + n;
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a21 * k1[i]);
  eval(t + (tl + C::c2 * h), y, k2);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a31 * k1[i] + C::a32 * k2[i]);
  eval(t + (tl + C::c3 * h), y, k3);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a41 * k1[i] + C::a42 * k2[i] + C::a43 * k3[i]);
  eval(t + (tl + C::c4 * h), y, k4);
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a51 * k1[i] + C::a52 * k2[i] + C::a53 * k3[i] + C::a54 * k4[i]);
  eval(t + (tl + C::c5 * h), y, k5);
  for (int i = 0; i < n; ++i)
    y[i] = x[i] + h * (C::a61 * k1[i] + C::a62 * k2[i] + C::a63 * k3[i] + C::a64 * k4[i] + C::a65 * k5[i]);
  eval(t + (tl + h), y, k6);
  if (!embedded) return;
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * (C::a71 * k1[i] + C::a73 * k3[i] + C::a74 * k4[i] + C::a75 * k5[i]);
  eval(time.value(), y, k7);  // c7 = 0
  for (int i = 0; i < n; ++i)
    y[i] = x[i] +
           h * (C::a81 * k1[i] + C::a82 * k2[i] + C::a83 * k3[i] + C::a84 * k4[i] + C::a85 * k5[i] + C::a87 * k7[i]);
  eval(t + (tl + h), y, k8);
}

// The embedded estimate err = (5/66) h (k7 + k8 - k1 - k6) into err and
// its norm max_i |err_i| / scale_i (inf when not finite).
template <class T>
T rkf56_error(int n, const T* k1, const T* k, T h, const T* scale, T* err) {
  const T* k6 = k + 4 * n;
  const T* k7 = k6 + n;
  const T* k8 = k7 + n;
  T e = T(0);
  const T he = h * Rkf56Coef<T>::e;
  for (int i = 0; i < n; ++i) {
    err[i] = he * ((k7[i] + k8[i]) - (k1[i] + k6[i]));
    const T q = math::fabs(err[i]) / scale[i];
    if (q > e || q != q) e = q;  // a NaN sticks
  }
  return e <= math::max_value<T>() ? e : math::infinity<T>();
}

// The 5th-order solution x + h sum b_i k_i into xn (with `compensated`, a
// two-sum with the low parts x_lo of x, the new low parts into lo; else
// lo = 0). Returns whether it is finite.
template <class T>
bool rkf56_update(int n, const T* x, const T* x_lo, const T* k1, const T* k, T h, bool compensated, T* xn, T* lo) {
  using C = Rkf56Coef<T>;
  const T* k3 = k + n;
  const T* k4 = k3 + n;
  const T* k5 = k4 + n;
  const T* k6 = k5 + n;
  bool finite = true;
  for (int i = 0; i < n; ++i) {
    const T d = h * (C::b1 * k1[i] + C::b3 * k3[i] + C::b4 * k4[i] + C::b5 * k5[i] + C::b6 * k6[i]);
    if (compensated) {
      xn[i] = two_sum(x[i], d + x_lo[i], lo[i]);
    } else {
      xn[i] = x[i] + d;
      lo[i] = T(0);
    }
    finite = finite && math::isfinite(xn[i]);
  }
  return finite;
}

}  // namespace taylorc::rk
