// Maxima of a step's Taylor polynomial p(s) = sum_k c_k s^k, s in [0, h]
// (h != 0): the flight's maxima of q_c, n_g, q_bar (flight_taylor.cpp) and
// the gradient flight's local peaks (flight_gradient.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

namespace taylorc::reentry::detail {

// p in the unit variable u = s / h: q_k = c_k h^k (order <= 127).
class UnitPolynomial {
 public:
  UnitPolynomial(const double* c, int order, double h) : K_(std::clamp(order, 0, 127)), h_(h) {
    double hk = 1.0;
    for (int k = 0; k <= K_; ++k) {
      q_[k] = c[k] * hk;
      hk *= h;
    }
  }
  double value(double u) const {
    double s = q_[K_];
    for (int k = K_ - 1; k >= 0; --k) s = s * u + q_[k];
    return s;
  }
  // dp/du (= h dp/ds).
  double slope(double u) const {
    double s = K_ * q_[K_];
    for (int k = K_ - 1; k >= 1; --k) s = s * u + k * q_[k];
    return s;
  }
  double h() const { return h_; }

  // An upper bound on p over [0, 1] that value() cannot exceed:
  // q_0 + sum_{k>=1} max(q_k, 0), plus a margin for its own rounding and
  // Horner's (4 K eps sum |q_k| at most; 1e-12 of it covers K <= 127).
  double upper_bound() const {
    double b = q_[0], a = std::abs(q_[0]);
    for (int k = 1; k <= K_; ++k) {
      b += std::max(q_[k], 0.0);
      a += std::abs(q_[k]);
    }
    return b + 1e-12 * a;
  }
  // Whether p' certainly keeps its sign on [0, 1] (then p has no interior
  // extremum and slope() no sign change at any sample):
  // |q_1| > sum_{k>=2} k |q_k| by more than the rounding of slope().
  bool monotone() const {
    double tail = 0.0;
    for (int k = 2; k <= K_; ++k) tail += k * std::abs(q_[k]);
    const double lead = std::abs(q_[1]);
    return lead - tail > 1e-12 * (lead + tail);
  }

  // Calls f(value, u) at every interior local maximum: a sign change + to -
  // of p' on `n` sub-intervals of [0, 1], then bisection. None without
  // sampling when p is monotone() (most steps).
  template <class F>
  void for_each_interior_maximum(F&& f) const {
    if (K_ < 1 || monotone()) return;
    // p''s coefficients once (k q_k, the products slope() forms), for the
    // 17 samples and the bisection.
    double dq[128];
    for (int k = 1; k <= K_; ++k) dq[k - 1] = k * q_[k];
    const auto slope = [&](double u) {
      double s = dq[K_ - 1];
      for (int k = K_ - 2; k >= 0; --k) s = s * u + dq[k];
      return s;
    };
    constexpr int n = 16;
    double u0 = 0.0, d0 = slope(0.0);
    for (int j = 1; j <= n; ++j) {
      const double u1 = static_cast<double>(j) / n, d1 = slope(u1);
      if (d0 > 0.0 && d1 <= 0.0) {
        const double um = bisect_slope(dq, u0, u1);
        f(value(um), um);
      }
      u0 = u1;
      d0 = d1;
    }
  }

  // The bisection of p' (coefficients dq) on [a, b], p'(a) > 0 >= p'(b):
  // halve while b - a > 1e-16, at most 60 times, keeping the half where p'
  // changes sign; returns the last midpoint. kLevels halvings at a time: the
  // midpoints of every path through them (a binary tree of 2^kLevels - 1
  // intervals, each midpoint 0.5 (lo + hi) of its interval, the numbers one
  // halving at a time would form) are evaluated together -- independent
  // Horner chains, where one halving at a time waits on each -- and the
  // signs then walk the tree. Bit for bit the one-at-a-time bisection.
  double bisect_slope(const double* dq, double a, double b) const {
    constexpr int kLevels = 4, kNodes = 1 << kLevels;  // node i's halves: 2i, 2i + 1
    double lo[kNodes], hi[kNodes], mid[kNodes], d[kNodes];
    for (int it = 0; it < 60 && b - a > 1e-16;) {
      lo[1] = a;
      hi[1] = b;
      for (int i = 1; i < kNodes; ++i) {
        mid[i] = 0.5 * (lo[i] + hi[i]);
        if (2 * i + 1 < kNodes) {
          lo[2 * i] = lo[i];
          hi[2 * i] = mid[i];
          lo[2 * i + 1] = mid[i];
          hi[2 * i + 1] = hi[i];
        }
      }
      mid[0] = mid[1];  // a padding lane
      for (int i = 0; i < kNodes; ++i) d[i] = dq[K_ - 1];
      for (int k = K_ - 2; k >= 0; --k)
        for (int i = 0; i < kNodes; ++i) d[i] = d[i] * mid[i] + dq[k];
      for (int node = 1, level = 0; level < kLevels && it < 60 && b - a > 1e-16; ++level, ++it) {
        if (d[node] > 0.0) {
          a = mid[node];
          node = 2 * node + 1;
        } else {
          b = mid[node];
          node = 2 * node;
        }
      }
    }
    return 0.5 * (a + b);
  }

 private:
  int K_;
  double h_;
  double q_[128];
};

// The maximum of p over [0, h]: the ends and the interior maxima. Returns
// {value, s}.
inline std::pair<double, double> polynomial_max(const UnitPolynomial& p) {
  double best_u = 0.0, best = p.value(0.0);
  const double end = p.value(1.0);
  if (end > best) {
    best = end;
    best_u = 1.0;
  }
  p.for_each_interior_maximum([&](double v, double u) {
    if (v > best) {
      best = v;
      best_u = u;
    }
  });
  return {best, best_u * p.h()};
}
inline std::pair<double, double> polynomial_max(const double* c, int order, double h) {
  return polynomial_max(UnitPolynomial(c, order, h));
}

}  // namespace taylorc::reentry::detail
