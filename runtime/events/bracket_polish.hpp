// Safeguarded Newton iteration inside a sign-change bracket: Newton steps
// with the polynomial's exact derivative while they stay in the bracket and
// converge fast, bisection otherwise, so it never leaves the bracket and
// always terminates. Used to polish isolated roots and as the Newton finder.
#pragma once

#include <span>

#include "runtime/events/polynomial.hpp"

namespace taylorc::events {

template <class T>
struct PolishResult {
  T s = T(0);
  int iterations = 0;
  bool converged = false;
};

// Root of c in [lo, hi], lo < hi, where c has sign `sign_lo` just above lo
// and the opposite sign just below hi (either end may be an exact zero);
// f_lo, f_hi are c(lo), c(hi), which callers have at hand. Stops at
// |c| <= eps_abs, at an exact zero, or when the bracket or the Newton
// correction is down to a few ulps.
template <class T>
PolishResult<T> polish_bracketed(std::span<const T> c, T lo, T hi, T f_lo, T f_hi, int sign_lo, T eps_abs,
                                 int max_iterations) {
  const T eps = math::epsilon<T>();
  // Absolute floor so that roots at (or next to) s = 0 also terminate.
  const T floor = eps * eps * (hi - lo);
  auto tolerance = [&](T x) { return T(2) * eps * math::fabs(x) + floor; };

  // Start from false position when both end values are usable.
  T x = lo + (hi - lo) / T(2);
  if (f_lo != T(0) && f_hi != T(0)) {
    const T fp = lo - f_lo * (hi - lo) / (f_hi - f_lo);
    if (fp > lo && fp < hi) x = fp;
  }
  T step_before_last = hi - lo, last_step = hi - lo;
  PolishResult<T> r;
  for (r.iterations = 1; r.iterations <= max_iterations; ++r.iterations) {
    T f, df;
    poly_eval_with_derivative(c, x, f, df);
    if (f == T(0) || math::fabs(f) <= eps_abs) return {x, r.iterations, true};
    if (sign_of(f) == sign_lo) lo = x;
    else hi = x;
    if (hi - lo <= tolerance(x)) return {x, r.iterations, true};

    // A Newton correction below the resolution means x is the root, even
    // when rounding put f's sign (and so x itself) on the bracket's edge.
    const T newton = df != T(0) ? f / df : math::infinity<T>();
    if (math::fabs(newton) <= tolerance(x)) return {x, r.iterations, true};
    // Newton unless it leaves the bracket or does not at least halve the
    // step every second iteration (slow convergence near multiple roots).
    T next = x - newton;
    const bool newton_ok = next > lo && next < hi && math::fabs(T(2) * (next - x)) <= math::fabs(step_before_last);
    if (!newton_ok) next = lo + (hi - lo) / T(2);
    step_before_last = last_step;
    last_step = next - x;
    x = next;
  }
  r.s = x;
  r.iterations = max_iterations;
  return r;
}

}  // namespace taylorc::events
