// The paper's ratio-test finder (Sec. IV A, Eq. 60). The nearest
// singularity of 1/g is the nearest zero of g, and the ratio test on 1/g's
// Taylor coefficients, r = (1/g)_{K-1} / (1/g)_K, estimates its distance.
// The finder walks towards the root by re-expanding g at each new point:
//
//   r < 0 (root behind, or no real estimate):  step = 0.6 (h - t_exp)
//   r > h - t_exp (beyond the step end):       step = 0.95 (h - t_exp)
//   otherwise:                                 step = eta r, eta = 0.8, then
//                                              sqrt(eta) every pass (-> 1)
//   a step that lands past the root is shrunk by 0.25 until it does not;
//   converged when |g| <= eps_abs, or when r is down to a few ulps of t.
//
// Approaching from one side, the answer is just before the root of
// g + sign(g(0)) safety_distance, i.e. past g's own root by about the safety
// distance (in units of g: the paper uses 1e-9 m for altitude), so that the
// switch has happened and is not triggered again. If that point lies beyond
// the step, the step end is returned. Works from an end-point sign change
// (end_point_bracket.hpp); integrates backward steps by s = -u.
//
// Re-expansion goes through a callback, expand(s, out): out[k] = the k-th
// normalised Taylor coefficient of g about the step offset s. For the step
// polynomial a Taylor shift is exact (TaylorShiftExpansion, the default); a
// caller may instead recompute the jet at the new point.
#pragma once

#include <utility>
#include <vector>

#include "runtime/events/end_point_bracket.hpp"

namespace taylorc::events {

template <class T>
struct TaylorShiftExpansion {
  std::span<const T> g;
  void operator()(T s, std::span<T> out) const {
    for (std::size_t k = 0; k < g.size(); ++k) out[k] = g[k];
    taylor_shift(out, s);
  }
};

namespace detail {
// Ratio-test distance estimate; scaled by lambda = |c_0 / c_1| so that the
// series of 1/c neither overflows nor underflows near the root.
template <class T>
T ratio_estimate(std::span<const T> c, std::span<T> scaled, std::span<T> w) {
  const std::size_t K = c.size() - 1;
  T lambda = math::fabs(c[0] / c[1]);
  if (!(lambda > T(0)) || !math::isfinite(lambda)) lambda = T(1);
  T power = T(1);
  for (std::size_t k = 0; k <= K; ++k, power *= lambda) scaled[k] = c[k] * power;
  reciprocal_series(std::span<const T>(scaled), w);
  return lambda * w[K - 1] / w[K];
}
}  // namespace detail

template <class T, class Expand>
RootResult<T> ratio_root(std::span<const T> g, T h, Direction direction, const RootOptions<T>& options,
                         Expand&& expand) {
  EndPointBracket<T> e = end_point_bracket(g, h, direction);
  if (!e.search) return e.result;
  const bool forward = h > T(0);
  const T H = math::fabs(h);
  const int sigma = forward ? e.sign_lo : -e.sign_lo;  // sign of g just after the start
  const T offset = T(sigma) * options.safety_distance;
  RootResult<T> r;
  r.found = true;
  r.crossing = crossing_with_sign_after(-e.sign_lo);

  const std::size_t n = g.size();
  std::vector<T> current(n), trial(n), scaled(n), w(n);
  // g about u = |s| from the start, in u, with the target offset.
  auto load = [&](T u, std::vector<T>& out) {
    expand(forward ? u : -u, std::span<T>(out));
    if (!forward) reflect(std::span<T>(out));
    out[0] += offset;
  };
  if (sign_of(poly_eval(g, h) + offset) != -sigma) {  // target beyond the step
    r.s = h;
    return r;
  }
  for (std::size_t k = 0; k < n; ++k) current[k] = g[k];
  if (!forward) reflect(std::span<T>(current));
  current[0] += offset;

  const T resolution = T(4) * math::epsilon<T>();
  T t = T(0), eta = T(0.8);
  constexpr int kMaxShrinks = 64;
  for (r.iterations = 1; r.iterations <= options.max_iterations; ++r.iterations) {
    if (current[0] == T(0) || math::fabs(current[0]) <= options.eps_abs) break;
    const T radius = detail::ratio_estimate(std::span<const T>(current), std::span<T>(scaled), std::span<T>(w));
    // The root is within a few ulps: further passes would only creep
    // towards the rounded root (which may test as already past).
    if (radius >= T(0) && radius <= resolution * (t + H * resolution)) break;
    const T remaining = H - t;
    T step;
    if (!(radius >= T(0))) step = T(0.6) * remaining;  // also NaN
    else if (radius > remaining) step = T(0.95) * remaining;
    else step = eta * radius;
    eta = math::sqrt(eta);

    bool moved = false, at_root = false;
    for (int shrink = 0; shrink < kMaxShrinks && t + step > t; ++shrink, step *= T(0.25)) {
      load(t + step, trial);
      if (sign_of(trial[0]) != -sigma) {  // not past the root
        moved = true;
        break;
      }
      // Past the root, but where the estimate puts it (within rounding):
      // the sign test is at rounding level there, so this is the root.
      if (shrink == 0 && math::fabs(step - radius) <= resolution * (t + step)) {
        at_root = true;
        break;
      }
    }
    if (at_root) {
      t += step;
      break;
    }
    if (!moved) break;  // the root is within rounding of t
    t += step;
    std::swap(current, trial);
  }
  if (r.iterations > options.max_iterations) {
    r.iterations = options.max_iterations;
    r.status = RootStatus::iteration_limit;
  }
  r.s = forward ? t : -t;
  return r;
}

template <class T>
RootResult<T> ratio_root(std::span<const T> g, T h, Direction direction, const RootOptions<T>& options = {}) {
  return ratio_root(g, h, direction, options, TaylorShiftExpansion<T>{g});
}

}  // namespace taylorc::events
