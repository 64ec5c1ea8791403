// Small operations on a step polynomial c(s) = sum_{k=0..n} c_k s^k, stored
// lowest order first, used by every root finder. All are O(n) or O(n^2),
// allocate nothing and work for double, long double and __float128.
#pragma once

#include <cmath>
#include <span>

#include "runtime/kernel/recurrences.hpp"
#include "runtime/kernel/scalar_math.hpp"

namespace taylorc::events {

template <class T>
inline int sign_of(T v) {
  return (v > T(0)) - (v < T(0));
}

// c(s) by Horner.
template <class T>
inline T poly_eval(std::span<const T> c, T s) {
  T v = T(0);
  for (std::size_t k = c.size(); k-- > 0;) v = v * s + c[k];
  return v;
}

// c(s) and c'(s) together.
template <class T>
inline void poly_eval_with_derivative(std::span<const T> c, T s, T& value, T& derivative) {
  T v = T(0), d = T(0);
  for (std::size_t k = c.size(); k-- > 0;) {
    d = d * s + v;
    v = v * s + c[k];
  }
  value = v;
  derivative = d;
}

// sum_k |c_k| |s|^k: bounds |c| on |s'| <= |s| and scales rounding errors.
template <class T>
inline T poly_eval_abs(std::span<const T> c, T s) {
  const T a = math::fabs(s);
  T v = T(0);
  for (std::size_t k = c.size(); k-- > 0;) v = v * a + math::fabs(c[k]);
  return v;
}

// c(s) -> c(s + a), in place (the polynomial re-centred at a).
template <class T>
inline void taylor_shift(std::span<T> c, T a) {
  const int n = static_cast<int>(c.size()) - 1;
  for (int i = 0; i < n; ++i)
    for (int j = n - 1; j >= i; --j) c[j] += a * c[j + 1];
}

// c(s) -> c(s + 1), in place: additions only, so no rounding beyond them.
template <class T>
inline void taylor_shift_by_one(std::span<T> c) {
  const int n = static_cast<int>(c.size()) - 1;
  for (int i = 0; i < n; ++i)
    for (int j = n - 1; j >= i; --j) c[j] += c[j + 1];
}

// c(s) -> c(-s), in place (exact).
template <class T>
inline void reflect(std::span<T> c) {
  for (std::size_t k = 1; k < c.size(); k += 2) c[k] = -c[k];
}

// w = 1/c as a series, by the division recurrence of taylor-method.md §1
// (the kernel's own recurrence, so it agrees with a kernel computing 1/g).
template <class T>
inline void reciprocal_series(std::span<const T> c, std::span<T> w) {
  for (std::size_t k = 0; k < c.size(); ++k) w[k] = rec::scalar_div(T(1), c.data(), w.data(), static_cast<int>(k));
}

// Sign changes in c, zeros skipped, counting stops at `cap`.
template <class T>
inline int sign_changes(std::span<const T> c, int cap) {
  int count = 0, previous = 0;
  for (const T& v : c) {
    const int s = sign_of(v);
    if (s == 0) continue;
    if (previous != 0 && s != previous && ++count >= cap) return count;
    previous = s;
  }
  return count;
}

template <class T>
inline bool all_finite(std::span<const T> c) {
  for (const T& v : c)
    if (!math::isfinite(v)) return false;
  return true;
}

template <class T>
inline bool all_zero(std::span<const T> c) {
  for (const T& v : c)
    if (v != T(0)) return false;
  return true;
}

// Signs of c just before and just after a point where c is exactly zero,
// from the first non-zero coefficient of c re-centred there: order m, sign
// sigma gives c ~ sigma (s - s0)^m, so a sign change iff m is odd. `work`
// holds c.size() values. Both 0 if every coefficient vanishes.
struct ZeroSides {
  int before = 0;
  int after = 0;
};

template <class T>
inline ZeroSides zero_sides(std::span<const T> c, T s0, std::span<T> work) {
  for (std::size_t k = 0; k < c.size(); ++k) work[k] = c[k];
  if (s0 != T(0)) taylor_shift(work, s0);
  for (std::size_t m = 1; m < c.size(); ++m) {
    const int sigma = sign_of(work[m]);
    if (sigma != 0) return {m % 2 == 1 ? -sigma : sigma, sigma};
  }
  return {};
}

// frexp/ldexp for every scalar type (scalar_math.hpp has no such pair).
template <class T>
inline T frexp_any(T x, int* e) {
#ifdef TAYLORC_HAS_FLOAT128
  if constexpr (std::is_same_v<T, __float128>) return frexpq(x, e);
  else
#endif
    return std::frexp(x, e);
}
template <class T>
inline T ldexp_any(T x, int e) {
#ifdef TAYLORC_HAS_FLOAT128
  if constexpr (std::is_same_v<T, __float128>) return ldexpq(x, e);
  else
#endif
    return std::ldexp(x, e);
}

// q_k proportional to c_k h^k: c(h x) on x in [0, 1] up to a positive
// factor, without the overflow or underflow of forming h^k for large or tiny
// h (then max |q_k| is in [1/2, 1)). Returns false if c or h is not finite.
template <class T>
inline bool rescale_to_unit(std::span<const T> c, T h, std::span<T> q) {
  if (!math::isfinite(h) || !all_finite(c)) return false;
  // Fast path: plain powers, kept when the largest term is far from both
  // overflow and underflow (later only signs and ratios matter).
  T hk = T(1), largest = T(0);
  bool finite = true;
  for (std::size_t k = 0; k < c.size(); ++k, hk *= h) {
    q[k] = c[k] * hk;
    finite = finite && math::isfinite(q[k]);
    largest = math::fabs(q[k]) > largest ? math::fabs(q[k]) : largest;
  }
  if (finite && largest > math::sqrt(math::min_normal<T>()) && largest < math::sqrt(math::max_value<T>())) return true;
  // Exact power-of-two bookkeeping instead.
  int eh = 0;
  const T mh = frexp_any(h, &eh);
  // Visits c_k h^k as mantissa m (|m| in [1/2, 1) or 0) and exponent e.
  auto for_each_term = [&](auto&& visit) {
    T power = T(1);  // h^k = power 2^power_exp, power kept normalised
    int power_exp = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
      int ec = 0, et = 0, ep = 0;
      const T m = frexp_any(frexp_any(c[k], &ec) * power, &et);
      visit(k, m, ec + et + power_exp);
      power = frexp_any(power * mh, &ep);
      power_exp += ep + eh;
    }
  };
  int max_exp = 0;
  bool any = false;
  for_each_term([&](std::size_t, T m, int e) {
    if (m != T(0) && (!any || e > max_exp)) {
      max_exp = e;
      any = true;
    }
  });
  for_each_term([&](std::size_t k, T m, int e) { q[k] = m == T(0) ? T(0) : ldexp_any(m, e - max_exp); });
  return true;
}

}  // namespace taylorc::events
