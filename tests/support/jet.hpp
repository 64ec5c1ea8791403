// An independent oracle for Taylor coefficients: a truncated power series
// type with operator overloading. Nothing here shares code or algorithm with
// the recurrences under test:
//   - division, powers, exp, log, sin, cos are compositions f(y0 + d) =
//     sum_n f^(n)(y0)/n! d^n with the closed-form derivatives of f;
//   - the inverse functions integrate their derivative: asin y = asin y0 +
//     int y' / sqrt(1 - y^2);
//   - an ODE's solution series comes from Picard iteration.
// The compositions amplify rounding errors (by up to ~1e10 at order 30), so
// tests run the oracle in 50-digit arithmetic (Boost.Multiprecision); the
// elementary functions are found by argument-dependent lookup.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

namespace taylorc::testing {

namespace jet_detail {
using std::acos, std::asin, std::atan, std::atan2, std::cos, std::exp, std::log, std::pow, std::sin;
template <class T>
T fn_pow(T x, T a) {
  return pow(x, a);
}
template <class T>
T fn_exp(T x) {
  return exp(x);
}
template <class T>
T fn_log(T x) {
  return log(x);
}
template <class T>
T fn_sin(T x) {
  return sin(x);
}
template <class T>
T fn_cos(T x) {
  return cos(x);
}
template <class T>
T fn_asin(T x) {
  return asin(x);
}
template <class T>
T fn_acos(T x) {
  return acos(x);
}
template <class T>
T fn_atan(T x) {
  return atan(x);
}
template <class T>
T fn_atan2(T y, T x) {
  return atan2(y, x);
}
}  // namespace jet_detail

template <class T>
class Jet {
  // The scalar functions at the expansion point.
  static T fn_pow(T x, T a) { return jet_detail::fn_pow<T>(x, a); }
  static T fn_exp(T x) { return jet_detail::fn_exp<T>(x); }
  static T fn_log(T x) { return jet_detail::fn_log<T>(x); }
  static T fn_sin(T x) { return jet_detail::fn_sin<T>(x); }
  static T fn_cos(T x) { return jet_detail::fn_cos<T>(x); }
  static T fn_asin(T x) { return jet_detail::fn_asin<T>(x); }
  static T fn_acos(T x) { return jet_detail::fn_acos<T>(x); }
  static T fn_atan(T x) { return jet_detail::fn_atan<T>(x); }
  static T fn_atan2(T y, T x) { return jet_detail::fn_atan2<T>(y, x); }

 public:
  Jet() = default;
  Jet(std::size_t order, T constant) : c_(order + 1, T(0)) { c_[0] = constant; }
  static Jet variable(std::size_t order, T at) {
    Jet j(order, at);
    if (order >= 1) j.c_[1] = T(1);
    return j;
  }

  std::size_t order() const { return c_.size() - 1; }
  T& operator[](std::size_t k) { return c_[k]; }
  const T& operator[](std::size_t k) const { return c_[k]; }
  const std::vector<T>& coefficients() const { return c_; }

  friend Jet operator+(Jet a, const Jet& b) {
    for (std::size_t k = 0; k < a.c_.size(); ++k) a.c_[k] += b.c_[k];
    return a;
  }
  friend Jet operator-(Jet a, const Jet& b) {
    for (std::size_t k = 0; k < a.c_.size(); ++k) a.c_[k] -= b.c_[k];
    return a;
  }
  friend Jet operator-(Jet a) {
    for (auto& c : a.c_) c = -c;
    return a;
  }
  friend Jet operator*(const Jet& a, const Jet& b) {
    Jet r(a.order(), T(0));
    for (std::size_t i = 0; i < a.c_.size(); ++i)
      for (std::size_t j = 0; i + j < a.c_.size(); ++j) r.c_[i + j] += a.c_[i] * b.c_[j];
    return r;
  }
  friend Jet operator/(const Jet& a, const Jet& b) { return a * reciprocal(b); }

  friend Jet operator+(Jet a, T s) {
    a.c_[0] += s;
    return a;
  }
  friend Jet operator+(T s, Jet a) {
    a.c_[0] += s;
    return a;
  }
  friend Jet operator-(Jet a, T s) {
    a.c_[0] -= s;
    return a;
  }
  friend Jet operator-(T s, const Jet& a) { return -a + s; }
  friend Jet operator*(Jet a, T s) {
    for (auto& c : a.c_) c *= s;
    return a;
  }
  friend Jet operator*(T s, Jet a) { return a * s; }
  friend Jet operator/(Jet a, T s) {
    for (auto& c : a.c_) c /= s;
    return a;
  }
  friend Jet operator/(T s, const Jet& a) { return reciprocal(a) * s; }

  // d/dt and the integral with zero constant.
  Jet derivative() const {
    Jet r(order(), T(0));
    for (std::size_t k = 0; k < order(); ++k) r.c_[k] = T(k + 1) * c_[k + 1];
    return r;
  }
  Jet integral() const {
    Jet r(order(), T(0));
    for (std::size_t k = 1; k <= order(); ++k) r.c_[k] = c_[k - 1] / T(k);
    return r;
  }

  // sum_n taylor[n] d^n with d = y - y0 (Horner; d has no constant term, so
  // terms beyond the order vanish).
  static Jet compose(const Jet& y, const std::vector<T>& taylor) {
    Jet d = y;
    d.c_[0] = T(0);
    Jet r(y.order(), taylor.back());
    for (std::size_t n = taylor.size() - 1; n-- > 0;) r = r * d + taylor[n];
    return r;
  }

  friend Jet reciprocal(const Jet& y) {
    // 1/(y0 + d) = sum_n (-1)^n d^n / y0^(n+1)
    std::vector<T> t(y.c_.size());
    T p = T(1) / y.c_[0];
    for (std::size_t n = 0; n < t.size(); ++n, p = -p / y.c_[0]) t[n] = p;
    return compose(y, t);
  }
  friend Jet pow(const Jet& y, T a) {
    // (y0 + d)^a = sum_n binom(a, n) y0^(a-n) d^n
    std::vector<T> t(y.c_.size());
    T binom = T(1);
    for (std::size_t n = 0; n < t.size(); ++n) {
      t[n] = binom * fn_pow(y.c_[0], a - T(n));
      binom = binom * (a - T(n)) / T(n + 1);
    }
    return compose(y, t);
  }
  friend Jet sqrt(const Jet& y) { return pow(y, T(0.5)); }
  friend Jet exp(const Jet& y) {
    std::vector<T> t(y.c_.size());
    T f = fn_exp(y.c_[0]);
    for (std::size_t n = 0; n < t.size(); ++n, f /= T(n)) t[n] = f;
    return compose(y, t);
  }
  friend Jet log(const Jet& y) {
    std::vector<T> t(y.c_.size());
    t[0] = fn_log(y.c_[0]);
    T p = T(1) / y.c_[0];
    for (std::size_t n = 1; n < t.size(); ++n, p = -p / y.c_[0]) t[n] = p / T(n);
    return compose(y, t);
  }
  // The n-th derivative of sin at y0 is sin(y0 + n pi/2): the cycle s, c, -s, -c.
  static Jet sin_like(const Jet& y, int shift) {
    const T s = fn_sin(y.c_[0]);
    const T c = fn_cos(y.c_[0]);
    const T cycle[4] = {s, c, -s, -c};
    std::vector<T> t(y.c_.size());
    T fact = T(1);
    for (std::size_t n = 0; n < t.size(); ++n) {
      if (n > 0) fact *= T(n);
      t[n] = cycle[(n + static_cast<std::size_t>(shift)) % 4] / fact;
    }
    return compose(y, t);
  }
  friend Jet sin(const Jet& y) { return sin_like(y, 0); }
  friend Jet cos(const Jet& y) { return sin_like(y, 1); }
  friend Jet tan(const Jet& y) { return sin(y) / cos(y); }
  friend Jet sinh(const Jet& y) { return (exp(y) - exp(-y)) * T(0.5); }
  friend Jet cosh(const Jet& y) { return (exp(y) + exp(-y)) * T(0.5); }
  friend Jet tanh(const Jet& y) { return sinh(y) / cosh(y); }
  friend Jet asin(const Jet& y) { return (y.derivative() / sqrt(T(1) - y * y)).integral() + fn_asin(y.c_[0]); }
  friend Jet acos(const Jet& y) { return (-y.derivative() / sqrt(T(1) - y * y)).integral() + fn_acos(y.c_[0]); }
  friend Jet atan(const Jet& y) { return (y.derivative() / (T(1) + y * y)).integral() + fn_atan(y.c_[0]); }
  friend Jet atan2(const Jet& y, const Jet& x) {
    return ((x * y.derivative() - y * x.derivative()) / (x * x + y * y)).integral() + fn_atan2(y.c_[0], x.c_[0]);
  }

 private:
  std::vector<T> c_;
};

// The solution series of x' = f(t, x) at (t0, x0) by Picard iteration:
// x_{m+1} = x0 + int f(t, x_m); each pass fixes one more coefficient.
template <class T>
std::vector<Jet<T>> picard(std::size_t order, T t0, const std::vector<T>& x0,
                           const std::function<std::vector<Jet<T>>(const Jet<T>& t, const std::vector<Jet<T>>& x)>& f) {
  const Jet<T> t = Jet<T>::variable(order, t0);
  std::vector<Jet<T>> x;
  for (T v : x0) x.emplace_back(order, v);
  for (std::size_t pass = 0; pass <= order; ++pass) {
    const std::vector<Jet<T>> dx = f(t, x);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = dx[i].integral() + x0[i];
  }
  return x;
}

}  // namespace taylorc::testing
