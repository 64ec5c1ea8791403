// The paper's Newton finder (Eq. 66-67): Newton's method on g with the
// analytic derivative g' of the step polynomial, kept inside the end-point
// sign-change bracket by bisection (bracket_polish.hpp).
#pragma once

#include "runtime/events/bracket_polish.hpp"
#include "runtime/events/end_point_bracket.hpp"

namespace taylorc::events {

template <class T>
RootResult<T> newton_root(std::span<const T> g, T h, Direction direction, const RootOptions<T>& options = {}) {
  EndPointBracket<T> e = end_point_bracket(g, h, direction);
  if (!e.search) return e.result;
  const PolishResult<T> p =
      polish_bracketed(g, e.lo, e.hi, e.f_lo, e.f_hi, e.sign_lo, options.eps_abs, options.max_iterations);
  RootResult<T> r;
  r.found = true;
  r.s = p.s;
  r.crossing = crossing_with_sign_after(-e.sign_lo);
  r.iterations = p.iterations;
  r.status = p.converged ? RootStatus::ok : RootStatus::iteration_limit;
  return r;
}

}  // namespace taylorc::events
