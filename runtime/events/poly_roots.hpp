// Every crossing of the step polynomial g(s) = sum_k g_k s^k, s between 0
// and h, by root isolation (Descartes' rule of signs with bisection, the
// Vincent-Collins-Akritas scheme heyoka uses) and bracketed polishing.
//
//  1. Fast exclusion: |g_0| > sum_{k>=1} |g_k| |h|^k means |g| > 0 on the
//     whole step; a step without events costs one pass over the coefficients.
//  2. Isolation on x = s/h in [0, 1]: for each interval, p(a + (b-a) y) is
//     mapped to (1+y)^n p(1/(1+y)); its coefficient sign changes bound the
//     roots in (a, b). 0: no root; 1: exactly one (simple) root; more: bisect,
//     down to 2^-digits(T) (then the interval is kept as unresolved).
//  3. Classification by the sign of g itself (Horner, in s) at the interval
//     ends: an interval reports a crossing iff g has opposite signs at its
//     ends, polished with safeguarded Newton to full precision. Exact zeros
//     at interval ends are classified by g's first non-vanishing derivative.
//
// Policies (design decisions):
//  - Only sign changes are crossings. A touching (even-multiplicity) zero is
//    never reported, not even for Direction::any: G-stop switches equations
//    where g changes sign, and a touch leaves the sign as it was.
//  - Adjacent opposite crossings whose dip between them is below g's rounding
//    level (a double root split by rounding) are dropped as one touch.
//  - Roots closer together than the isolation resolution with no net sign
//    change are a touch; with a net change they are one crossing.
//  - g == 0 identically: no crossing, status zero_polynomial.
//  - A crossing exactly at s = 0 or s = h is reported (the caller decides
//    whether one at s = 0 is the event it has just handled).
//  - NaN/inf coefficients or step: status non_finite_input, nothing found.
//  - Work is bounded (depth and node count): status iteration_limit, with
//    every crossing that could still be classified.
#pragma once

#include <span>
#include <vector>

#include "runtime/events/polynomial.hpp"
#include "runtime/events/root_types.hpp"

namespace taylorc::events {

template <class T>
struct PolyRoot {
  T s;
  Direction crossing;  // up or down
};

template <class T>
struct PolyRoots {
  RootStatus status = RootStatus::ok;
  std::vector<PolyRoot<T>> roots;  // matching the direction, by increasing |s|
  int nodes = 0;                   // Descartes tests made; 0: excluded up front
};

// The fast exclusion test alone: true if g certainly has no zero on the
// step, with a margin for the rounding of the sum. False for non-finite input
// (NaN compares false), so bad input always reaches the full check.
template <class T>
inline bool excludes_roots(std::span<const T> g, T h) {
  if (g.empty()) return false;
  const T a = math::fabs(h);
  T tail = T(0);  // sum_{k>=1} |g_k| |h|^(k-1), by Horner
  for (std::size_t k = g.size(); k-- > 1;) tail = tail * a + math::fabs(g[k]);
  tail *= a;
  const T margin = T(1) + T(2 * g.size() + 2) * math::epsilon<T>();
  const T g0 = math::fabs(g[0]);
  return g0 > tail * margin && g0 <= math::max_value<T>();
}

template <class T>
PolyRoots<T> poly_roots(std::span<const T> g, T h, Direction direction = Direction::any);

// The earliest crossing, as the other finders report it.
template <class T>
RootResult<T> poly_earliest_root(std::span<const T> g, T h, Direction direction);

extern template PolyRoots<double> poly_roots<double>(std::span<const double>, double, Direction);
extern template PolyRoots<long double> poly_roots<long double>(std::span<const long double>, long double, Direction);
extern template RootResult<double> poly_earliest_root<double>(std::span<const double>, double, Direction);
extern template RootResult<long double> poly_earliest_root<long double>(std::span<const long double>, long double,
                                                                        Direction);

}  // namespace taylorc::events

#include "runtime/events/poly_roots_impl.hpp"
