// The paper's Muller finder (Eq. 62-65): a parabola through the last three
// samples of g, its root nearest the newest sample is the next sample. The
// first three are the step ends and the false-position point between them.
// Safeguard: samples stay inside the end-point sign-change bracket (which
// shrinks with every sample); a parabola step outside it is replaced by
// bisection, so the iteration cannot leave [0, h] or diverge.
#pragma once

#include "runtime/events/end_point_bracket.hpp"

namespace taylorc::events {

// Muller's step (paper Eq. 62-65): the root nearest x2 of the parabola
// through (x0,f0), (x1,f1), (x2,f2). For a complex pair (near an extremum of
// g the parabola has no real root) `real` is false and x is the pair's real
// part; x is NaN/inf when the parabola degenerates. One step for both Muller
// finders: this one takes the real part, RKF5(6)'s (runtime/rk/rkf_gstop.cpp)
// bisects instead.
template <class T>
struct MullerStep {
  T x;
  bool real;
};

template <class T>
MullerStep<T> muller_step(T x0, T f0, T x1, T f1, T x2, T f2) {
  const T h1 = x1 - x0, h2 = x2 - x1;
  const T d1 = (f1 - f0) / h1, d2 = (f2 - f1) / h2;
  const T a = (d2 - d1) / (h2 + h1);
  const T b = a * h2 + d2;
  const T disc = b * b - T(4) * a * f2;
  const T rad = math::sqrt(disc > T(0) ? disc : T(0));
  const T den = math::fabs(b + rad) >= math::fabs(b - rad) ? b + rad : b - rad;
  return {x2 - T(2) * f2 / den, disc >= T(0)};
}

template <class T>
RootResult<T> muller_root(std::span<const T> g, T h, Direction direction, const RootOptions<T>& options = {}) {
  EndPointBracket<T> e = end_point_bracket(g, h, direction);
  if (!e.search) return e.result;
  RootResult<T> r;
  r.found = true;
  r.crossing = crossing_with_sign_after(-e.sign_lo);
  const T eps = math::epsilon<T>();
  const T floor = eps * eps * (e.hi - e.lo);
  auto tolerance = [&](T x) { return T(2) * eps * math::fabs(x) + floor; };

  T lo = e.lo, hi = e.hi;
  T x0 = lo, f0 = e.f_lo, x1 = hi, f1 = e.f_hi;
  T x2 = lo + (hi - lo) / T(2);
  if (f0 != T(0) && f1 != T(0)) {
    const T fp = lo - f0 * (hi - lo) / (f1 - f0);
    if (fp > lo && fp < hi) x2 = fp;
  }
  for (r.iterations = 1; r.iterations <= options.max_iterations; ++r.iterations) {
    const T f2 = poly_eval(g, x2);
    r.s = x2;
    if (f2 == T(0) || math::fabs(f2) <= options.eps_abs) return r;
    if (sign_of(f2) == e.sign_lo) lo = x2;
    else hi = x2;
    if (hi - lo <= tolerance(x2)) return r;
    T x3 = muller_step(x0, f0, x1, f1, x2, f2).x;  // a complex pair: its real part
    // A correction below the resolution: converged, even if rounding put x2
    // on the bracket's edge and x3 just outside it.
    if (math::fabs(x3 - x2) <= tolerance(x2)) return r;
    if (!(x3 > lo && x3 < hi)) x3 = lo + (hi - lo) / T(2);  // also catches NaN
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = f2;
    x2 = x3;
  }
  r.iterations = options.max_iterations;
  r.status = RootStatus::iteration_limit;
  return r;
}

}  // namespace taylorc::events
