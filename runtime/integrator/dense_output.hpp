// Dense output: a step's Taylor polynomials, evaluated with Horner.
//
// Over a step starting at t0 with length h, state i is
//     x_i(t0 + tau) = sum_{k=0..K} (x_i)_k tau^k,   tau between 0 and h,
// as accurate inside the step as at its end. Times are double-length
// (t0 + t0_lo, see extended_time.hpp) so that tau is exact to working
// precision even far from t = 0.
#pragma once

#include <cstddef>
#include <vector>

namespace taylorc {

// sum_{k=0..order} c[k] tau^k
template <class T>
inline T horner(const T* c, int order, T tau) {
  T s = c[order];
  for (int k = order - 1; k >= 0; --k) s = s * tau + c[k];
  return s;
}

// The increments d_i = sum_{k=1..order} (x_i)_k h^k of rows 0..n-1 of a
// tape (row stride `stride`). Four rows are interleaved: each Horner chain is
// latency bound, four independent ones keep the FPU busy.
template <class T>
inline void horner_increments(const T* tape, int stride, int order, int n, T h, T* out) {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const T* c0 = tape + i * stride;
    const T* c1 = c0 + stride;
    const T* c2 = c1 + stride;
    const T* c3 = c2 + stride;
    T s0 = c0[order], s1 = c1[order], s2 = c2[order], s3 = c3[order];
    for (int k = order - 1; k >= 1; --k) {
      s0 = s0 * h + c0[k];
      s1 = s1 * h + c1[k];
      s2 = s2 * h + c2[k];
      s3 = s3 * h + c3[k];
    }
    out[i] = s0 * h;
    out[i + 1] = s1 * h;
    out[i + 2] = s2 * h;
    out[i + 3] = s3 * h;
  }
  for (; i < n; ++i) out[i] = h * horner(tape + i * stride + 1, order - 1, h);
}

// A view of one step's polynomials: state i's coefficients are
// coeffs[i * stride + k], k = 0..order. Valid while its owner is unchanged.
template <class T>
struct StepPolynomial {
  const T* coeffs = nullptr;
  int stride = 0;
  int order = 0;
  int n_states = 0;
  T t0 = T(0);
  T t0_lo = T(0);  // low part of the start time
  T h = T(0);      // signed step length

  bool valid() const { return coeffs != nullptr; }
  T coeff(int i, int k) const { return coeffs[i * stride + k]; }
  // tau = t - t0, with the low part of t0.
  T offset(T t) const { return (t - t0) - t0_lo; }

  void evaluate_offset(T tau, T* out) const {
    for (int i = 0; i < n_states; ++i) out[i] = horner(coeffs + i * stride, order, tau);
  }
  void evaluate(T t, T* out) const { evaluate_offset(offset(t), out); }
};

// Every step's polynomials, in integration order (one direction).
template <class T>
class DenseHistory {
 public:
  void reset(int n_states, int order) {
    n_states_ = n_states;
    order_ = order;
    clear();
  }
  void clear() {
    t0_.clear();
    t0_lo_.clear();
    h_.clear();
    coeffs_.clear();
  }

  // Copies the state rows of `p`.
  void append(const StepPolynomial<T>& p) {
    t0_.push_back(p.t0);
    t0_lo_.push_back(p.t0_lo);
    h_.push_back(p.h);
    for (int i = 0; i < n_states_; ++i)
      coeffs_.insert(coeffs_.end(), p.coeffs + i * p.stride, p.coeffs + i * p.stride + order_ + 1);
  }

  std::size_t size() const { return h_.size(); }
  bool empty() const { return h_.empty(); }

  StepPolynomial<T> step(std::size_t j) const {
    const int stride = order_ + 1;
    return {coeffs_.data() + j * static_cast<std::size_t>(n_states_ * stride),
            stride,
            order_,
            n_states_,
            t0_[j],
            t0_lo_[j],
            h_[j]};
  }

  // Evaluates at t if a step covers it (false otherwise, out untouched).
  bool evaluate(T t, T* out) const {
    if (empty()) return false;
    const bool forward = h_.front() > T(0);
    // Last step whose start is not after t (in the direction of integration).
    std::size_t lo = 0, hi = size();
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      const T tau = step(mid).offset(t);
      if (forward ? tau >= T(0) : tau <= T(0)) lo = mid;
      else hi = mid;
    }
    const StepPolynomial<T> p = step(lo);
    const T tau = p.offset(t);
    const bool inside = forward ? (tau >= T(0) && tau <= p.h) : (tau <= T(0) && tau >= p.h);
    if (!inside) return false;
    p.evaluate_offset(tau, out);
    return true;
  }

 private:
  int n_states_ = 0;
  int order_ = 0;
  std::vector<T> t0_, t0_lo_, h_;
  std::vector<T> coeffs_;
};

}  // namespace taylorc
