// Options and results of the Runge-Kutta integrators (rkf_integrator.hpp).
// Statuses, step and grid results are the Taylor integrator's
// (runtime/integrator/taylor_options.hpp), extended with the counts a
// comparison of integrators needs (rejected steps, RHS evaluations).
#pragma once

#include <cstdint>

#include "runtime/integrator/taylor_options.hpp"

namespace taylorc::rk {

// How propagate_grid obtains the states at the grid times.
enum class GridMode {
  // Every grid time is a step end: steps are clipped to land on it (the
  // controller's step survives the clipping). Full RKF5(6) accuracy; costs
  // the extra steps when the grid is finer than the steps.
  step_to_points,
  // Cubic Hermite interpolation inside the steps from the step ends' states
  // and derivatives (no extra evaluation; O(h^4) local error, so coarser
  // than the tolerance when the steps are long).
  hermite,
};

template <class T>
struct RkOptions {
  // Per-component tolerance eps_i = max(rel_i |x_i|, abs_i) (paper Eq. 22,
  // x at the step start); a step is accepted when
  //     max_i |err_i| / eps_i <= 1,
  // err the embedded estimate of the local error. The vectors, when
  // non-empty, override the scalars (one entry per state). Absolute
  // tolerances must be > 0, relative ones >= 0.
  T tol_abs = T(1e-10);
  T tol_rel = T(1e-10);
  Vector<T> abs_tol;
  Vector<T> rel_tol;

  // Step factor after a step with error norm E (local error ~ h^6):
  //     f = safety * E^(-1/6), clamped to [max_shrink, max_growth];
  // no growth on the step after a rejection; a non-finite stage or error
  // rejects with max_shrink. The safety factor 0.9 is the usual choice
  // (Hairer-Norsett-Wanner; odeint's too): the next step aims at 0.9^6 ~ 0.53
  // of the tolerance, so that the error's variation from step to step
  // rarely causes a rejection (which costs 7 evaluations), for ~11% more
  // steps than aiming at the tolerance itself.
  T safety = T(0.9);
  T max_growth = T(5);
  T max_shrink = T(0.2);

  // First step: 0 = automatic (Hairer-Norsett-Wanner's starting-step
  // estimate, one extra evaluation), else its magnitude.
  T initial_step = T(0);
  // Bounds on |h|: 0 = none. A step below min_step, or one that no longer
  // changes t, is StepTooSmall (NonFinite if non-finite values forced it).
  T max_step = T(0);
  T min_step = T(0);
  // Fixed steps of |h| = initial_step (> 0), no error control (the
  // embedded estimate is still computed: last_error()); for order studies.
  bool fixed_step = false;
  // Accepted steps per propagate call; 0 = unlimited.
  std::int64_t max_steps = 10'000'000;

  // G-stop (see rkf_integrator.hpp). true: branches and table segments are
  // held over a step and the step is cut at every breakpoint/knot crossing
  // and model event (Muller's method on the step), where they switch and
  // the events' actions run. false: each stage evaluates the model with the
  // branch/segment its own state selects (the method steps over the
  // discontinuities); model events are detected at the step ends and fire
  // there, except terminal ones if locate_stop_events.
  bool gstop = true;
  bool locate_stop_events = true;
  // Without G-stop: locate every model event anyway (then only the
  // breakpoints and knots are stepped over).
  bool locate_events = false;
  // Without G-stop: an event whose actions only assign modes (a bank
  // reversal) applies them at every stage whose state has crossed its root
  // -- the mode that holds at each stage, as guidance logic evaluated inside
  // a right-hand side behaves -- and fires at the end of the step. false:
  // the modes change only at the step end. (StageModes, stage_modes.hpp;
  // OdeintOptions::stage_modes is the same.)
  bool stage_modes = true;
  // Muller's iteration ends when the sample is within rounding of the
  // root (|g| within 16 eps of the argument's magnitude -- of g at the
  // step start for events --, or the sign-change bracket below the time
  // resolution), the default: event times to rounding, 1-2 iterations more
  // per root. false:
  // the paper's criterion |g| <= max(rel |p|, abs) (p the switching point;
  // for events, rel times the larger |g| at the bracket's ends), event times
  // to the tolerance only -- and with them the landing on a root, which
  // near a Zeno point (a ball coming to rest) can leave the function on the
  // wrong side of its root.
  bool polish_roots = true;
  // Muller iterations per root.
  int max_iterations = 50;
  // Events (G-stops and model events) per propagate call, 0 = unlimited
  // (then IntegratorStatus::TooManyEvents).
  std::int64_t max_events = 0;
  // Zeno guard: this many consecutive event steps each shorter than
  // zeno_step end the call (IntegratorStatus::Zeno); 0 = off. zeno_step 0:
  // 1024 eps max(1, |t|).
  int zeno_steps = 100;
  T zeno_step = T(0);
  // Keep the event log.
  bool log = true;

  GridMode grid = GridMode::step_to_points;
  // Add the increments to the state as a compensated (two-sum) sum, as the
  // Taylor integrator does: long runs at tight tolerances are then limited
  // by truncation, not by rounding.
  bool compensated = true;
};

template <class T>
struct RkResult : PropagateResult<T> {
  std::int64_t n_rejected = 0;    // rejected step attempts
  std::int64_t n_rhs = 0;         // kernel calls (every RHS evaluation) of this call
  std::int64_t n_locate_rhs = 0;  // of them, spent locating G-stops and events
};

// Adds the result of one propagate call (`part`, which came after those
// already in `total`) to `total`: counts summed, step bounds over both, the
// status, time and stop event the last one's.
template <class T>
void accumulate(RkResult<T>& total, const RkResult<T>& part) {
  total.status = part.status;
  total.t = part.t;
  if (part.n_steps > 0) {
    total.min_h = total.n_steps == 0 || part.min_h < total.min_h ? part.min_h : total.min_h;
    total.max_h = part.max_h > total.max_h ? part.max_h : total.max_h;
  }
  total.n_steps += part.n_steps;
  total.n_events += part.n_events;
  total.stop_event = part.stop_event;
  total.n_rejected += part.n_rejected;
  total.n_rhs += part.n_rhs;
  total.n_locate_rhs += part.n_locate_rhs;
}

template <class T>
struct RkGridResult : RkResult<T> {
  // Row j: the state at grid[j]; only the points reached.
  StateMatrix<T> states;
};

}  // namespace taylorc::rk
