// The end-point test the paper's finders (ratio, Muller, Newton) start
// from: they search only where g has opposite signs at the two ends of the
// step, so a brief excursion through zero and back inside one step is
// invisible to them (poly_roots.hpp finds it).
//
// Exact zeros at an end are classified as in poly_roots: by the first
// non-vanishing derivative there (a crossing iff its order is odd).
#pragma once

#include <span>
#include <vector>

#include "runtime/events/polynomial.hpp"
#include "runtime/events/root_types.hpp"

namespace taylorc::events {

template <class T>
struct EndPointBracket {
  RootResult<T> result;        // final unless `search`: an exact end crossing, or none
  bool search = false;         // a matching sign change inside: search [lo, hi]
  T lo = T(0), hi = T(0);      // in s, lo < hi
  T f_lo = T(0), f_hi = T(0);  // g(lo), g(hi)
  int sign_lo = 0;             // sign of g just above lo (the opposite just below hi)
};

template <class T>
EndPointBracket<T> end_point_bracket(std::span<const T> g, T h, Direction direction) {
  EndPointBracket<T> e;
  RootResult<T>& r = e.result;
  if (g.empty()) {
    r.status = RootStatus::zero_polynomial;
    return e;
  }
  const T g0 = g[0], gh = poly_eval(g, h);
  if (!math::isfinite(h) || !math::isfinite(g0) || !math::isfinite(gh) || (h == T(0) && !all_finite(g))) {
    r.status = RootStatus::non_finite_input;
    return e;
  }
  if (h == T(0)) return e;

  ZeroSides at0{sign_of(g0), sign_of(g0)}, ath{sign_of(gh), sign_of(gh)};
  if (g0 == T(0) || gh == T(0)) {
    if (all_zero(g)) {
      r.status = RootStatus::zero_polynomial;
      return e;
    }
    std::vector<T> work(g.size());
    if (g0 == T(0)) at0 = zero_sides(g, T(0), std::span<T>(work));
    if (gh == T(0)) ath = zero_sides(g, h, std::span<T>(work));
  }
  auto exact_crossing = [&](T value, ZeroSides sides, T s) {
    if (value != T(0) || sides.before == 0 || sides.after == 0 || sides.before == sides.after) return false;
    if (!accepts(direction, crossing_with_sign_after(sides.after))) return false;
    r.found = true;
    r.s = s;
    r.crossing = crossing_with_sign_after(sides.after);
    return true;
  };
  if (exact_crossing(g0, at0, T(0))) return e;

  const bool forward = h > T(0);
  const int in0 = forward ? at0.after : at0.before;  // just inside the step
  const int inh = forward ? ath.before : ath.after;
  if (in0 != 0 && inh != 0 && in0 != inh && accepts(direction, crossing_with_sign_after(forward ? inh : in0))) {
    e.search = true;
    e.lo = forward ? T(0) : h;
    e.hi = forward ? h : T(0);
    e.f_lo = forward ? g0 : gh;
    e.f_hi = forward ? gh : g0;
    e.sign_lo = forward ? in0 : inh;
    return e;
  }
  exact_crossing(gh, ath, h);
  return e;
}

}  // namespace taylorc::events
