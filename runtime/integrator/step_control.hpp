// Step-size control from the last two Taylor coefficients of the states.
//
// Both controllers work with the per-component tolerance of Eq. 22,
//     eps_i = max(rel_i |x_i|, abs_i),
// and the tolerance-weighted norms of the coefficients of order j,
//     N_j = max_i |(x_i)_j| / eps_i,
// so a component with a tighter tolerance weighs more. rho_j = N_j^(-1/j) is
// the step at which the order-j term alone reaches the tolerance.
//
// JorbaZou:  h = exp(-0.7 / (K-1)) * min(rho_{K-1}, rho_K).
//   Jorba & Zou (2005) bound the last two terms by the tolerance this way; the
//   safety factor is heyoka's. With the automatic order (eps ~ e^(-2(K-1)))
//   rho_j equals their radius-of-convergence estimate times ~e^-2, i.e. their
//   optimal step rho/e^2; with a fixed order the tolerance still sets h.
// Paper (Eq. 26-27), eta = 0.95:
//   h0 = rho_{K-1},
//   h  = eta * (max_i (|(x_i)_{K-1}| + K |(x_i)_K| h0) / eps_i)^(-1/(K-1)).
//
// All-zero coefficients give rho = +inf ("no bound"), never NaN: the controller
// then falls back to the other estimate, and returns +inf when neither bounds
// the step (the integrator then grows the last step; see taylor_integrator).
// Powers are taken as exp(-log(N)/j): one log per norm, one exp per step.
#pragma once

#include <cmath>

#include "runtime/integrator/taylor_options.hpp"
#include "runtime/kernel/scalar_math.hpp"

namespace taylorc {

// K = max(2, ceil(-ln(eps)/2 + 1)); eps > 0 is the smallest tolerance.
template <class T>
int automatic_order(T eps) {
  const T k = math::ceil(-math::log(eps) / T(2) + T(1));
  return k < T(2) ? 2 : static_cast<int>(k);
}

template <class T>
struct StepEstimate {
  T h = T(0);           // > 0; +inf when the coefficients give no bound
  bool finite = true;   // false: a state or last-two coefficient is inf/NaN
};

template <class T>
class StepController {
 public:
  StepController() = default;
  StepController(StepControl kind, int order)
      : kind_(kind),
        order_(order),
        inv_km1_(T(1) / T(order - 1)),
        inv_k_(T(1) / T(order)),
        safety_(kind == StepControl::Paper ? T(0.95) : math::exp(T(-0.7) / T(order - 1))) {}

  // Step magnitude from a tape (state rows 0..n-1, row stride order + 1).
  StepEstimate<T> estimate(const T* tape, int n, const T* abs_tol, const T* rel_tol) const {
    const int stride = order_ + 1;
    T n_km1 = T(0), n_k = T(0);
    bool finite = true;
    // One pass: tolerances, both norms and the finiteness check.
    for (int i = 0; i < n; ++i) {
      const T* row = tape + i * stride;
      const T x = math::fabs(row[0]);
      const T a = math::fabs(row[order_ - 1]);
      const T b = math::fabs(row[order_]);
      finite = finite && math::isfinite(x) && math::isfinite(a) && math::isfinite(b);
      const T eps = tolerance(x, abs_tol[i], rel_tol[i]);
      n_km1 = max(n_km1, a / eps);
      n_k = max(n_k, b / eps);
    }
    if (!finite) return {T(0), false};
    const T rho_km1 = math::exp(-math::log(n_km1) * inv_km1_);
    if (kind_ == StepControl::Paper) {
      if (!math::isfinite(rho_km1)) return {safety_ * math::exp(-math::log(n_k) * inv_k_), true};
      return {safety_ * paper_refinement(tape, n, abs_tol, rel_tol, rho_km1), true};
    }
    const T rho_k = math::exp(-math::log(n_k) * inv_k_);
    return {safety_ * (rho_k < rho_km1 ? rho_k : rho_km1), true};
  }

  int order() const { return order_; }
  StepControl kind() const { return kind_; }

 private:
  static T max(T a, T b) { return a < b ? b : a; }
  static T tolerance(T abs_x, T abs_tol, T rel_tol) { return max(rel_tol * abs_x, abs_tol); }

  // Eq. 27: min_i eps_i / (|x_{K-1}| + K |x_K| h0), as a power 1/(K-1).
  T paper_refinement(const T* tape, int n, const T* abs_tol, const T* rel_tol, T h0) const {
    const int stride = order_ + 1;
    const T k_h0 = T(order_) * h0;
    T d = T(0);
    for (int i = 0; i < n; ++i) {
      const T* row = tape + i * stride;
      const T eps = tolerance(math::fabs(row[0]), abs_tol[i], rel_tol[i]);
      d = max(d, (math::fabs(row[order_ - 1]) + k_h0 * math::fabs(row[order_])) / eps);
    }
    return math::exp(-math::log(d) * inv_km1_);
  }

  StepControl kind_ = StepControl::JorbaZou;
  int order_ = 2;
  T inv_km1_ = T(1);
  T inv_k_ = T(0.5);
  T safety_ = T(1);
};

}  // namespace taylorc
