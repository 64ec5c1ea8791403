// RkfIntegrator with G-stop: which switching and event functions cross over
// a step, and Muller's method on true RKF sub-steps to locate a root
// (rkf_integrator.hpp). What a crossing means once located is the
// discontinuity layer's (runtime/discontinuity/layer.hpp).
#include "runtime/rk/rkf_integrator.hpp"

#include "runtime/events/muller_finder.hpp"
#include "runtime/rk/rk_scalar.hpp"

namespace taylorc::rk {

namespace {

using detail::abs_value;
using detail::max_of;

// Muller's step on the samples; NaN for a complex pair (near an extremum
// of g the parabola's vertex is no root: the caller bisects).
template <class T>
T muller_step(T x0, T f0, T x1, T f1, T x2, T f2) {
  const events::MullerStep<T> m = events::muller_step(x0, f0, x1, f1, x2, f2);
  return m.real ? m.x : math::quiet_nan<T>();
}

// Strictly between a and b (either order).
template <class T>
bool strictly_between(T x, T a, T b) {
  return (x - a) * (x - b) < T(0);
}

}  // namespace

template <class T>
bool RkfIntegrator<T>::locatable(int fn) const {
  if (fn < n_sw_) return options_.gstop;
  return options_.gstop || options_.locate_events ||
         (options_.locate_stop_events && rhs_.layer().event(fn - n_sw_).stops);
}

template <class T>
bool RkfIntegrator<T>::crosses(int fn, const Slot& slot, int direction) const {
  const T v = slot.g[static_cast<std::size_t>(fn)];
  if (fn < n_sw_) {
    if (!options_.gstop || !(v == v)) return false;
    if (rhs_.region_for(fn, v) == rhs_.switch_set(fn).region) return false;
    // Just switched at p, the argument still within rounding of p on the old
    // side: not a crossing back.
    const std::size_t k = static_cast<std::size_t>(fn);
    return !(sw_held_[k] && abs_value(v - fired_point_[k]) <= hair_[k]);
  }
  return event_crosses(fn - n_sw_, v, direction);
}

template <class T>
bool RkfIntegrator<T>::event_crosses(int j, T v, int direction) const {
  // A function held on its root crosses only once clear of it.
  if (hair_held_[static_cast<std::size_t>(j)] && abs_value(v) <= hair_[static_cast<std::size_t>(n_sw_ + j)])
    return false;
  return rhs_.layer().event_crossing(j, sig_[static_cast<std::size_t>(j)], v, direction) != 0;
}

template <class T>
int RkfIntegrator<T>::crossing_side(int fn, const Slot& slot) const {
  const SwitchSet<T>& s = rhs_.switch_set(fn);
  return rhs_.region_for(fn, slot.g[static_cast<std::size_t>(fn)]) > s.region ? 1 : -1;
}

template <class T>
T RkfIntegrator<T>::crossed_point(int fn, int side) const {
  if (fn >= n_sw_) return T(0);
  const SwitchSet<T>& s = rhs_.switch_set(fn);
  return s.points[static_cast<std::size_t>(side > 0 ? s.region : s.region - 1)];
}

template <class T>
int RkfIntegrator<T>::inside_sign(int fn, int side) const {
  if (fn < n_sw_) return side > 0 ? -1 : 1;
  return sig_[static_cast<std::size_t>(fn - n_sw_)];
}

template <class T>
T RkfIntegrator<T>::estimate(int fn, const Slot& slot) const {
  const int side = fn < n_sw_ ? crossing_side(fn, slot) : 0;
  const T p = crossed_point(fn, side);
  const T g_lo = g0_[static_cast<std::size_t>(fn)] - p;
  const T g_hi = slot.g[static_cast<std::size_t>(fn)] - p;
  if (sign_of(g_lo) != inside_sign(fn, side)) return T(0);
  const T s = abs_value(slot.s) * (g_lo / (g_lo - g_hi));
  return math::isfinite(s) ? s : T(0);
}

template <class T>
T RkfIntegrator<T>::g_tolerance(int fn, T p, T g_lo, T g_hi) const {
  if (options_.polish_roots) {
    // To rounding: g within its own rounding noise, estimated from the
    // magnitude of the argument (switches) or of g at the step start
    // (events); else the iteration ends on the time resolution.
    const T scale = fn < n_sw_ ? max_of(abs_value(p), abs_value(g_lo + p)) : abs_value(g_lo);
    return T(16) * math::epsilon<T>() * scale;
  }
  // The paper's |g| <= eps_abs, in the function's own units.
  const T scale = fn < n_sw_ ? abs_value(p) : max_of(abs_value(g_lo), abs_value(g_hi));
  return max_of(abs_min_, rel_min_ * scale);
}

template <class T>
typename RkfIntegrator<T>::Located RkfIntegrator<T>::locate(int fn, Slot* bound) {
  const std::int64_t calls_before = rhs_.calls();
  Located r;
  const int side = fn < n_sw_ ? crossing_side(fn, *bound) : 0;
  const T p = crossed_point(fn, side);
  const int in_sign = inside_sign(fn, side);
  const std::size_t k = static_cast<std::size_t>(fn);
  const T g_hi = bound->g[k] - p;
  const T tol = g_tolerance(fn, p, g0_[k] - p, g_hi);
  if (g_hi == T(0) || abs_value(g_hi) <= tol) {
    r.slot = bound;  // the bracket's end is on the root (within tolerance)
    return r;
  }
  // Scratch slots: the two that are not the bracket's end.
  Slot* scratch[2];
  int ns = 0;
  for (Slot& s : slots_)
    if (&s != bound && ns < 2) scratch[ns++] = &s;
  Slot* out = bound;  // newest sample on the outside (crossed) side
  auto free_slot = [&]() { return out == scratch[0] ? scratch[1] : scratch[0]; };
  const T t_abs = abs_value(time_.hi());
  auto time_tol = [&](T s) { return T(4) * math::epsilon<T>() * (t_abs + abs_value(s)); };

  T lo = T(0), f_lo = g0_[k] - p;
  T hi = bound->s, f_hi = g_hi;
  if (sign_of(f_lo) != in_sign) {
    // The start is not on the inside (rounding left the argument of a
    // switch just made on the far side of its point, or a fired event's
    // function starts on its root): find an inside sample first, halving
    // towards the start.
    T s = hi / T(2);
    bool found = false;
    for (int it = 0; it < 64 && !found; ++it) {
      if (abs_value(s) <= time_tol(s)) break;
      Slot* cur = free_slot();
      trial(s, *cur);
      const T f = cur->g[k] - p;
      if (f == f && sign_of(f) == in_sign) {
        lo = s;
        f_lo = f;
        found = true;
      } else {
        if (f == f) {
          hi = s;
          f_hi = f;
          out = cur;
        }
        s /= T(2);
      }
    }
    if (!found) {
      r.at_start = true;
      locate_calls_ += rhs_.calls() - calls_before;
      return r;
    }
  }

  T x0 = lo, f0 = f_lo, x1 = hi, f1 = f_hi;
  T x2 = x0 - f0 * (x1 - x0) / (f1 - f0);  // false position
  if (!strictly_between(x2, lo, hi)) x2 = lo + (hi - lo) / T(2);
  r.slot = out;
  for (int it = 1; it <= options_.max_iterations; ++it) {
    Slot* cur = free_slot();
    trial(x2, *cur);
    const T f2 = cur->g[k] - p;
    if (!(f2 == f2) || !math::isfinite(f2)) {
      // No value there: shrink towards the inside end.
      x2 = lo + (x2 - lo) / T(2);
      continue;
    }
    const bool inside = sign_of(f2) == in_sign;
    if (inside) {
      lo = x2;
    } else {
      hi = x2;
      out = cur;
    }
    // Converged: |g| within tolerance on the crossed side, or on the inside
    // when the inside end is not itself within tolerance of zero (else a
    // function that starts on a root just fired would "converge" at once
    // next to the start, short of its real crossing).
    if (f2 == T(0) || (abs_value(f2) <= tol && (!inside || abs_value(f_lo) > tol))) {
      r.slot = cur;
      break;
    }
    // Converged: the sign-change bracket is within the time resolution
    // (the sample on the crossed side is the cut).
    if (abs_value(hi - lo) <= T(4) * time_tol(hi)) {
      r.slot = out;
      break;
    }
    T x3 = muller_step(x0, f0, x1, f1, x2, f2);
    const T mid = lo + (hi - lo) / T(2);
    if (abs_value(x3 - x2) <= time_tol(x2)) {
      // Muller has converged from one side: a sample just past its root on
      // the other side closes the bracket (so the cut is on the crossed
      // side, to the resolution, and a root is confirmed, not assumed).
      const T d = T(2) * time_tol(x2);
      const T other = inside ? hi : lo;
      x3 = x2 + (other > x2 ? d : -d);
      if (!strictly_between(x3, lo, hi)) x3 = mid;
    } else if (!strictly_between(x3, lo, hi) || abs_value(x3 - x2) > abs_value(x2 - x1) / T(2)) {
      // Outside the bracket (or NaN), or the steps stopped shrinking (Muller
      // next to an extremum of g, two roots close together): bisect.
      x3 = mid;
    }
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = f2;
    x2 = x3;
    r.slot = out;
  }
  locate_calls_ += rhs_.calls() - calls_before;
  return r;
}

// The members defined here, for the types rkf_integrator.cpp instantiates
// the class with.
#define TAYLORC_RKF_GSTOP(T)                                            \
  template bool RkfIntegrator<T>::locatable(int) const;                 \
  template bool RkfIntegrator<T>::crosses(int, const Slot&, int) const; \
  template bool RkfIntegrator<T>::event_crosses(int, T, int) const;     \
  template int RkfIntegrator<T>::crossing_side(int, const Slot&) const; \
  template T RkfIntegrator<T>::crossed_point(int, int) const;           \
  template int RkfIntegrator<T>::inside_sign(int, int) const;           \
  template T RkfIntegrator<T>::estimate(int, const Slot&) const;        \
  template T RkfIntegrator<T>::g_tolerance(int, T, T, T) const;         \
  template typename RkfIntegrator<T>::Located RkfIntegrator<T>::locate(int, Slot*);

TAYLORC_RKF_GSTOP(double)
TAYLORC_RKF_GSTOP(long double)
#ifdef TAYLORC_HAS_FLOAT128
TAYLORC_RKF_GSTOP(__float128)
#endif
#undef TAYLORC_RKF_GSTOP

}  // namespace taylorc::rk
