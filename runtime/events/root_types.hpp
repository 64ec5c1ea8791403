// Vocabulary shared by the event root finders.
//
// Every finder looks at one event function g over one Taylor step: g is the
// step polynomial g(s) = sum_k g_k s^k in the time offset s from the step
// start, s between 0 and h (h < 0 for a backward step).
//
// Directions are in *time*, whatever the direction of integration: an `up`
// crossing is one where g goes from negative to positive as t increases
// (dg/dt > 0), so a model's events are the same forward and backward.
#pragma once

namespace taylorc::events {

enum class Direction { any, up, down };

// Which algorithm locates the root (design.md §1: selectable per event).
enum class FinderKind {
  polynomial,  // root isolation on the step polynomial (finds every crossing)
  ratio,       // the paper's ratio test on 1/g with re-expansion (Sec. IV A)
  muller,      // the paper's Muller iteration (Eq. 62-65)
  newton,      // Newton with the analytic derivative (Eq. 66-67), bracketed
};

enum class RootStatus {
  ok,
  zero_polynomial,   // g == 0 over the whole step: no crossing is reported
  non_finite_input,  // NaN/inf coefficient or step (or overflow scaling them)
  iteration_limit,   // a bound was hit; the answer is the best one so far
};

// The earliest crossing a finder reports.
template <class T>
struct RootResult {
  bool found = false;
  T s = T(0);                           // time offset from the step start
  Direction crossing = Direction::any;  // up or down when found
  int iterations = 0;                   // finder-specific work count
  RootStatus status = RootStatus::ok;
};

// Tolerances of the iterative finders (the paper's eps_abs criterion).
template <class T>
struct RootOptions {
  T eps_abs = T(0);          // converged when |g| <= eps_abs; 0: to rounding level
  int max_iterations = 100;  // per finder call
  T safety_distance = T(0);  // ratio finder: aim where g is this far past zero
};

// The crossing whose sign of g just after it (in time) is `sign_after`.
inline Direction crossing_with_sign_after(int sign_after) { return sign_after > 0 ? Direction::up : Direction::down; }

inline bool accepts(Direction wanted, Direction crossing) { return wanted == Direction::any || wanted == crossing; }

inline const char* to_string(FinderKind kind) {
  switch (kind) {
    case FinderKind::polynomial: return "polynomial";
    case FinderKind::ratio: return "ratio";
    case FinderKind::muller: return "muller";
    case FinderKind::newton: return "newton";
  }
  return "?";
}

inline const char* to_string(RootStatus s) {
  switch (s) {
    case RootStatus::ok: return "ok";
    case RootStatus::zero_polynomial: return "zero polynomial";
    case RootStatus::non_finite_input: return "non-finite input";
    case RootStatus::iteration_limit: return "iteration limit";
  }
  return "?";
}

}  // namespace taylorc::events
