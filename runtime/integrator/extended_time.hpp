// Double-length time t = hi + lo (|lo| <= ulp(hi)/2).
//
// Adding ~10^5 steps to t in working precision loses ~sqrt(n) ulp(t), which
// over long integrations is a larger position error than the steps make
// themselves; an error-free sum keeps t exact to about twice the precision.
// Requires round-to-nearest arithmetic without -ffast-math.
#pragma once

namespace taylorc {

// Knuth's two-sum: returns s = fl(a + b) and sets e so that s + e == a + b.
template <class T>
inline T two_sum(T a, T b, T& e) {
  const T s = a + b;
  const T bb = s - a;
  e = (a - (s - bb)) + (b - bb);
  return s;
}

template <class T>
class ExtendedTime {
 public:
  ExtendedTime() = default;
  explicit ExtendedTime(T t) : hi_(t) {}

  T hi() const { return hi_; }
  T lo() const { return lo_; }
  T value() const { return hi_ + lo_; }

  void add(T h) {
    T e;
    const T s = two_sum(hi_, h, e);
    // Renormalise; two-sum again since s may cancel to below lo (crossing 0).
    hi_ = two_sum(s, lo_ + e, lo_);
  }

  // (t - this), rounded once more than necessary: exact when t is close.
  T distance_to(T t) const { return (t - hi_) - lo_; }

 private:
  T hi_ = T(0);
  T lo_ = T(0);
};

}  // namespace taylorc
