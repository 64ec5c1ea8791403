// The Taylor recurrences of taylor-method.md §1, written once.
//
// Each function returns (or writes) the k-th normalised Taylor coefficient of
// an auxiliary variable from its operands' coefficient rows (pointers to
// coefficient 0). Operand coefficients up to k and the result's up to k-1 are
// available. The interpreter dispatches to these and the generated C++ calls
// them directly, so the two agree bit for bit; tests check them against an
// independent jet type.
//
// Every sum of products accumulates with math::mul_add (s = fma(x, y, s) for
// double: one rounding per term, and one instruction), term by term from +0;
// the generated code and the JIT perform the same fused operations in the
// same order.
#pragma once

// lanes.hpp: the math:: overloads for Lanes<T, W> (batch interpreter) must be
// declared before these templates.
#include "runtime/kernel/lanes.hpp"
#include "runtime/kernel/scalar_math.hpp"

namespace taylorc::rec {

// sum_{j=lo..hi} a_j b_{k-j}
template <class T>
inline T convolution(const T* a, const T* b, int k, int lo, int hi) {
  T s = T(0);
  for (int j = lo; j <= hi; ++j) s = math::mul_add(a[j], b[k - j], s);
  return s;
}

// sum_{j=1..hi} j a_j b_{k-j}
template <class T>
inline T weighted_convolution(const T* a, const T* b, int k, int hi) {
  T s = T(0);
  for (int j = 1; j <= hi; ++j) s = math::mul_add(T(j) * a[j], b[k - j], s);
  return s;
}

template <class T>
inline T time(T t, int k) {
  return k == 0 ? t : (k == 1 ? T(1) : T(0));
}

template <class T>
inline T from_scalar(T s, int k) {
  return k == 0 ? s : T(0);
}

template <class T>
inline T add(const T* a, const T* b, int k) {
  return a[k] + b[k];
}
template <class T>
inline T add_scalar(const T* a, T s, int k) {
  return k == 0 ? a[0] + s : a[k];
}
template <class T>
inline T sub(const T* a, const T* b, int k) {
  return a[k] - b[k];
}
template <class T>
inline T sub_scalar(const T* a, T s, int k) {
  return k == 0 ? a[0] - s : a[k];
}
template <class T>
inline T scalar_sub(T s, const T* a, int k) {
  return k == 0 ? s - a[0] : -a[k];
}
template <class T>
inline T neg(const T* a, int k) {
  return -a[k];
}
template <class T>
inline T mul(const T* a, const T* b, int k) {
  return convolution(a, b, k, 0, k);
}
// b constant over the step (b_j = 0 for j >= 1): the product's convolution
// has the one term a_k b_0.
template <class T>
inline T scale(const T* a, const T* b, int k) {
  return a[k] * b[0];
}
template <class T>
inline T mul_scalar(const T* a, T s, int k) {
  return a[k] * s;
}
// w = a / b: w_k = [a_k - sum_{j=1..k} b_j w_{k-j}] / b_0
template <class T>
inline T div(const T* a, const T* b, const T* w, int k) {
  return (a[k] - convolution(b, w, k, 1, k)) / b[0];
}
template <class T>
inline T div_scalar(const T* a, T s, int k) {
  return a[k] / s;
}
// w = s / a: w_k = [s delta_k0 - sum_{j=1..k} a_j w_{k-j}] / a_0
template <class T>
inline T scalar_div(T s, const T* a, const T* w, int k) {
  return k == 0 ? s / a[0] : -convolution(a, w, k, 1, k) / a[0];
}
// sum_j a_j a_{k-j} with half the products.
template <class T>
inline T square(const T* a, int k) {
  T s = T(0);
  for (int j = 0; j < (k + 1) / 2; ++j) s = math::mul_add(a[j], a[k - j], s);
  s += s;
  if (k % 2 == 0) s = math::mul_add(a[k / 2], a[k / 2], s);
  return s;
}
// w = a^p: w_k = (1/a_0) sum_{j=1..k} (j (p+1)/k - 1) a_j w_{k-j}
template <class T>
inline T pow(const T* a, T p, const T* w, int k) {
  if (k == 0) return math::pow(a[0], p);
  T s = T(0);
  for (int j = 1; j <= k; ++j) s = math::mul_add((T(j) * (p + T(1)) / T(k) - T(1)) * a[j], w[k - j], s);
  return s / a[0];
}
// w = sqrt(a): w_k = [a_k - sum_{j=1..k-1} w_j w_{k-j}] / (2 w_0)
template <class T>
inline T sqrt(const T* a, const T* w, int k) {
  if (k == 0) return math::sqrt(a[0]);
  T s = T(0);
  for (int j = 1; j < (k + 1) / 2; ++j) s = math::mul_add(w[j], w[k - j], s);
  s += s;
  if (k % 2 == 0) s = math::mul_add(w[k / 2], w[k / 2], s);
  return (a[k] - s) / (T(2) * w[0]);
}
// w = exp(a): w_k = (1/k) sum_{j=1..k} j a_j w_{k-j}
template <class T>
inline T exp(const T* a, const T* w, int k) {
  if (k == 0) return math::exp(a[0]);
  return weighted_convolution(a, w, k, k) / T(k);
}
// w = log(a): w_k = [a_k - (1/k) sum_{j=1..k-1} j w_j a_{k-j}] / a_0
template <class T>
inline T log(const T* a, const T* w, int k) {
  if (k == 0) return math::log(a[0]);
  return (a[k] - weighted_convolution(w, a, k, k - 1) / T(k)) / a[0];
}
// s = sin(a), c = cos(a), computed together.
template <class T>
inline void sin_cos(const T* a, T* s, T* c, int k) {
  if (k == 0) {
    s[0] = math::sin(a[0]);
    c[0] = math::cos(a[0]);
    return;
  }
  s[k] = weighted_convolution(a, c, k, k) / T(k);
  c[k] = -weighted_convolution(a, s, k, k) / T(k);
}
template <class T>
inline void sinh_cosh(const T* a, T* s, T* c, int k) {
  if (k == 0) {
    s[0] = math::sinh(a[0]);
    c[0] = math::cosh(a[0]);
    return;
  }
  s[k] = weighted_convolution(a, c, k, k) / T(k);
  c[k] = weighted_convolution(a, s, k, k) / T(k);
}
// An angle w from w' b = sign * a' (Eq. 12): asin (b = sqrt(1-a^2), +),
// acos (same b, -), atan (b = 1 + a^2, +):
// w_k = [sign a_k - (1/k) sum_{j=1..k-1} j w_j b_{k-j}] / b_0
template <class T>
inline T inverse_trig_tail(const T* a, const T* b, const T* w, T sign, int k) {
  return (sign * a[k] - weighted_convolution(w, b, k, k - 1) / T(k)) / b[0];
}
template <class T>
inline T asin(const T* a, const T* b, const T* w, int k) {
  return k == 0 ? math::asin(a[0]) : inverse_trig_tail(a, b, w, T(1), k);
}
template <class T>
inline T acos(const T* a, const T* b, const T* w, int k) {
  return k == 0 ? math::acos(a[0]) : inverse_trig_tail(a, b, w, T(-1), k);
}
template <class T>
inline T atan(const T* a, const T* b, const T* w, int k) {
  return k == 0 ? math::atan(a[0]) : inverse_trig_tail(a, b, w, T(1), k);
}
// w = atan2(y, x), c = x^2 + y^2: w' c = x y' - y x', so
// w_k = [(1/k) sum_{j=1..k} j (x_{k-j} y_j - y_{k-j} x_j)
//        - (1/k) sum_{j=1..k-1} j w_j c_{k-j}] / c_0
template <class T>
inline T atan2(const T* y, const T* x, const T* c, const T* w, int k) {
  if (k == 0) return math::atan2(y[0], x[0]);
  T num = weighted_convolution(y, x, k, k) - weighted_convolution(x, y, k, k);
  return (num - weighted_convolution(w, c, k, k - 1)) / (T(k) * c[0]);
}

// w = atan2(sin a, cos a) = a + 2 pi n with n constant while cos a, sin a are
// not both zero (never): w_0 as written, w_k = a_k.
template <class T>
inline T angle_wrap(const T* a, int k) {
  return k == 0 ? math::atan2(math::sin(a[0]), math::cos(a[0])) : a[k];
}

}  // namespace taylorc::rec
