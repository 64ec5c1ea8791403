// Step-size control from the last two Taylor coefficients of the states.
//
// Both controllers use the per-component tolerance of Eq. 22,
//     eps_i = max(rel_i |x_i|, abs_i),
// through the tolerance-weighted norm of the order-j coefficients,
//     N_j = max_i |(x_i)_j| / eps_i,
// so a component with a tighter tolerance weighs more. eps is the reference
// tolerance (the smallest one, which also sets the automatic order).
//
// JorbaZou (Jorba & Zou 2005; heyoka's variant):
//   rho_j = (1 / (eps N_j))^(1/j)   their radius-of-convergence estimate, with
//                                   the relative/absolute switch per component
//                                   (|x_i| rel_i/eps or abs_i/eps as the scale)
//   h = exp(-0.7/(K-1)) * f * min(rho_{K-1}, rho_K), where
//     f = e^-2             with the automatic order: their optimal step rho/e^2
//                          (exactly heyoka's rule when abs = rel);
//     f = eps^(1/(K-1))    with a fixed order, so that the tolerance still
//                          sets the step (f = e^-2 at K - 1 = -ln(eps)/2).
//   The automatic order rounds K up, so there f = e^-2 is the more cautious
//   of the two (100 Kepler orbits at tol 1e-15, K = 19: position error 7e-13,
//   against 1.2e-11 with f = eps^(1/(K-1))).
// Paper (Bergsma & Mooij, Eq. 26-27), eta = 0.95:
//   h0 = N_{K-1}^(-1/(K-1)),
//   h  = eta * (max_i (|(x_i)_{K-1}| + K |(x_i)_K| h0) / eps_i)^(-1/(K-1)).
//
// All-zero coefficients of an order give "no bound" from it (+inf), never
// NaN: the controller falls back to the other order's estimate, and returns
// +inf when neither bounds the step (the integrator then grows the last
// step, see taylor_integrator.cpp). Powers are exp(-log(N)/j); JorbaZou takes
// the minimum in log space, so a step costs two logs and one exp.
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
  T h = T(0);          // > 0; +inf when the coefficients give no bound
  bool finite = true;  // false: a state or last-two coefficient is inf/NaN
};

template <class T>
class StepController {
 public:
  StepController() = default;
  // eps_ref: the reference tolerance (smallest one); automatic_order: K was
  // chosen from eps_ref, which selects the JorbaZou step factor.
  StepController(StepControl kind, int order, T eps_ref, bool automatic_order)
      : kind_(kind), order_(order), inv_km1_(T(1) / T(order - 1)), inv_k_(T(1) / T(order)) {
    if (kind == StepControl::Paper) {
      safety_km1_ = safety_k_ = T(0.95);
      return;
    }
    // h = safety * f * rho_j, rho_j = eps_ref^(-1/j) N_j^(-1/j), with
    // f = e^-2 (JZ's optimum at their order) or eps_ref^(1/(K-1)) (fixed K).
    const T log_eps = math::log(eps_ref);
    const T log_f = automatic_order ? T(-2) : log_eps * inv_km1_;
    const T log_safety = T(-0.7) * inv_km1_;
    log_safety_km1_ = log_safety + log_f - log_eps * inv_km1_;
    log_safety_k_ = log_safety + log_f - log_eps * inv_k_;
  }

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
      const T inv_eps = T(1) / tolerance(x, abs_tol[i], rel_tol[i]);
      n_km1 = max(n_km1, a * inv_eps);
      n_k = max(n_k, b * inv_eps);
    }
    if (!finite) return {T(0), false};
    if (kind_ == StepControl::Paper) {
      const T h0 = math::exp(-math::log(n_km1) * inv_km1_);
      if (!math::isfinite(h0)) return {safety_k_ * math::exp(-math::log(n_k) * inv_k_), true};
      return {safety_km1_ * paper_refinement(tape, n, abs_tol, rel_tol, h0), true};
    }
    // min of the two estimates in log space: one exp. log(0) = -inf gives
    // +inf, i.e. no bound from that order.
    const T log_h_km1 = log_safety_km1_ - math::log(n_km1) * inv_km1_;
    const T log_h_k = log_safety_k_ - math::log(n_k) * inv_k_;
    return {math::exp(log_h_k < log_h_km1 ? log_h_k : log_h_km1), true};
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
  T safety_km1_ = T(1);  // Paper: eta
  T safety_k_ = T(1);
  T log_safety_km1_ = T(0);  // JorbaZou: log of the factors of the K-1 and K estimates
  T log_safety_k_ = T(0);
};

}  // namespace taylorc
