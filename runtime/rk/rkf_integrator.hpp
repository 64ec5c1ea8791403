// Adaptive Runge-Kutta-Fehlberg 5(6) integrator over any Kernel<T>: the
// paper's comparison method (taylor-method.md §4), written as a
// hand-optimised implementation would be.
//
//     rk::RkOptions<double> o;
//     o.tol_abs = o.tol_rel = 1e-12;        // Eq. 22, as TaylorIntegrator
//     rk::RkfIntegrator<double> rkf(kernel, o);
//     auto r = rkf.propagate_until(100.0);  // ends exactly at t = 100
//     // r.status, r.n_steps, r.n_rejected, r.n_rhs
//
// The method (rkf56_tableau.hpp): 8 stages, the 5th-order solution is
// propagated, the 6th-order one only estimates its error,
// err = (5/66) h (k7 + k8 - k1 - k6). The pair is not FSAL, but f at the
// new point is stage 1 of the next step and is computed once; a rejected
// attempt reuses stage 1, so an accepted step costs 8 evaluations and a
// rejected one 7. Error norm max_i |err_i| / eps_i with
// eps_i = max(rel_i |x_i|, abs_i) (Eq. 22); step factor
// 0.9 E^(-1/6) within [0.2, 5], no growth right after a rejection
// (RkOptions). No allocation per step: stage buffers and everything else
// are sized at construction (the event log grows per event).
//
// Discontinuities (piecewise definitions, table knots, model events):
//
// Without G-stop (options.gstop = false), as the paper's RKF did: every
// stage evaluates the model with the branch / table segment its own state
// selects (KernelRhs::eval_selected), and -- stage_modes -- with the modes
// its own state implies: an event that only assigns modes (a bank reversal)
// whose function has crossed at that stage's state applies its assignment
// for that stage (StageModes, stage_modes.hpp, as OdeintIntegrator). So the
// method steps over breakpoints, knots and mode changes, and its error
// there is limited by the jumps, not by the tolerance (the embedded
// estimate is even blind to a jump inside a step: stages 1, 7 sit at its
// start and 6, 8 at its end, and the jump cancels in k7 + k8 - k1 - k6).
// Model events are detected by the sign of their function at the step ends
// and fire at the end of the step that crossed; terminal events (`stop`)
// are located like G-stops when locate_stop_events (default), so the
// integration ends on them (locate_events: all events).
//
// With G-stop: the branches, segments and modes are held over a step (the
// stages see a smooth model). After an accepted step, a switching point the
// argument crossed (its region at the step end differs) or a model event
// whose function changed sign (in its direction) is located on the step by
// Muller's method (paper Eq. 62-65; first interior point by false
// position) applied to g(s) = the function at the RKF solution of a step of
// size s from the step start -- each sample is a true RKF step (stages 2-6
// and the function's own call: 6 evaluations), so the cut lands on the
// integrator's own solution, not on an interpolant. The iteration keeps the
// sign-change bracket (a sample outside it, or a step that does not halve,
// is replaced by bisection; a one-sided convergence is confirmed by a sample
// just across) and stops when |g| is at its rounding level or the bracket
// is below the time resolution (polish_roots, default), or at the paper's
// |g| <= max(rel |p|, abs) (polish_roots = false). The step is cut there
// (its error is below the accepted full step's); the earliest of all roots
// wins (functions that cross before the cut are located in turn; roots
// within rounding of the cut fire with it), and then, at the cut: the
// crossed branches/segments switch (G-stop entries in the log), the model
// events fire -- assignment values all from Kernel::action_values at the
// event state, then actions in order (state/mode assignments, record,
// stop) -- and every other branch/segment is chosen afresh from the state
// there (an argument exactly on a point goes by its direction of motion,
// from an order-1 jet). The next step sees the new equations from stage 1.
//
// Not re-triggering a root just fired: a switch's region is set to the one
// it entered whatever side of the point rounding left the argument on, and
// held while the argument stays within rounding of the point (if an action
// turns the argument back, the region follows it); a fired event's
// function within rounding of zero takes the sign of its motion (order-1
// jet), held the same way. A function found across its root at a step
// start (it turned back there) fires with a zero-length step; a run of
// those is Zeno. A root exactly at a step end fires in that step; a
// crossing exactly at the start of the integration (g = 0, moving in the
// event's direction) fires with a zero-length step. Detection is by the
// step ends, as the paper's Muller: a function that crosses and crosses
// back within one step is not seen.
//
// Time is double-length (ExtendedTime) and, with options.compensated, the
// state update a two-sum compensated sum, as in TaylorIntegrator. The first
// step is Hairer-Norsett-Wanner's estimate (starting_step.hpp) unless
// options.initial_step is given; propagate_* keep the controller's step
// across calls and across a clipping to the target. propagate_grid: every
// grid time a step end (GridMode::step_to_points, default) or cubic Hermite
// interpolation inside the steps (GridMode::hermite).
//
// Instantiated for double, long double and __float128. The kernel must
// outlive the integrator; one integrator per thread. Programmer errors
// (sizes, invalid options) throw std::invalid_argument; everything that
// depends on the numbers is a status (never NaN with Success).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/events/event_options.hpp"
#include "runtime/integrator/extended_time.hpp"
#include "runtime/integrator/taylor_options.hpp"
#include "runtime/kernel/kernel.hpp"
#include "runtime/rk/kernel_rhs.hpp"
#include "runtime/rk/rk_options.hpp"
#include "runtime/rk/stage_modes.hpp"
#include "runtime/tables/table.hpp"

namespace taylorc::rk {

template <class T>
class RkfIntegrator {
 public:
  // Time 0, parameters and modes at the kernel's defaults, the state at the
  // kernel's initial state for them.
  explicit RkfIntegrator(const Kernel<T>& kernel, RkOptions<T> options = {});

  void set_time(T t);
  void set_state(const Vector<T>& x);
  void set_params(const Vector<T>& p);
  void set_params(const std::vector<T>& p);
  void set_modes(const Vector<T>& m);
  void set_modes(const std::vector<T>& m);
  // Table data by index or name (KernelInfo::tables); must be given before
  // the first step (std::logic_error otherwise).
  void set_table(int i, std::shared_ptr<const tables::Table> table);
  void set_table(int i, tables::Table table);
  void set_table(const std::string& name, tables::Table table);

  T time() const { return time_.hi(); }
  const ExtendedTime<T>& extended_time() const { return time_; }
  const Vector<T>& state() const { return state_; }
  const Vector<T>& params() const { return rhs_.params(); }
  const Vector<T>& modes() const { return rhs_.modes(); }
  const RkOptions<T>& options() const { return options_; }
  const KernelInfo& info() const { return rhs_.info(); }
  const Vector<T>& abs_tol() const { return abs_tol_; }
  const Vector<T>& rel_tol() const { return rel_tol_; }

  // One step in the direction of max_h's sign, |h| <= |max_h| (the
  // rejected attempts it needs included). max_h = 0 or NaN: InvalidInput.
  StepResult<T> step(T max_h = math::infinity<T>());
  // Steps until t_end (either direction); time() == t_end exactly on
  // Success.
  RkResult<T> propagate_until(T t_end);
  // The state at each grid time (options.grid says how); the grid must be
  // finite, monotone in the direction of integration and start at or after
  // the current time (else InvalidInput). Ends at grid.back().
  RkGridResult<T> propagate_grid(const std::vector<T>& grid);

  // The last attempt's embedded error estimate, per component (signed,
  // unweighted): err = (5/66) h (k7 + k8 - k1 - k6).
  const Vector<T>& last_error() const { return err_; }
  // The magnitude of the next step the controller proposes (0: none yet).
  T next_step() const { return h_next_; }
  // Since construction: kernel calls, accepted steps, rejected attempts.
  std::int64_t rhs_evaluations() const { return rhs_.calls(); }
  std::int64_t accepted_steps() const { return total_steps_; }
  std::int64_t rejected_steps() const { return total_rejected_; }

  // Every G-stop and event since construction or clear_event_log(), in
  // time order, in TaylorIntegrator's form (EventRecord).
  const std::vector<EventRecord<T>>& event_log() const { return rhs_.discrete().log; }
  void clear_event_log() { rhs_.discrete().log.clear(); }
  std::int64_t gstop_count(EventKind kind) const { return rhs_.discrete().counts[static_cast<std::size_t>(kind)]; }
  std::string event_name(const EventRecord<T>& r) const;
  std::string outcome(IntegratorStatus status, int stop_event) const;
  template <class Result>
  std::string outcome(const Result& r) const {
    return outcome(r.status, r.stop_event);
  }
  int branch(int piecewise) const { return rhs_.branch(piecewise); }
  int segment(int table) const { return rhs_.segment(table); }
  // Inputs of a kernel call at the current time and state (for outputs).
  StepInputs<T> step_inputs() const { return rhs_.inputs(time_.value()); }
  const KernelRhs<T>& rhs() const { return rhs_; }

 private:
  // The state at the end of a trial step of size s from the current point,
  // with the kernel's values there (f, and the functions' values g).
  struct Slot {
    T s = T(0);
    Vector<T> x, x_lo, f;
    std::vector<T> g;
  };
  struct Located {
    bool at_start = false;
    Slot* slot = nullptr;
  };

  int n_fn() const { return n_sw_ + n_ev_; }
  // Function fn: switch fn (its argument's value) for fn < n_sw_, else
  // model event fn - n_sw_ (its row's value).
  int fn_var(int fn) const;
  void invalidate();
  void eval(T t, const T* x, T* f, int order = 0);
  void read_values(std::vector<T>& g) const;
  // Stage 1 at the current point (an order-1 call): regions, k1, the
  // functions' values and signs. `after_event`: regions of switches that
  // just fired are kept. NonFinite for a non-finite k1.
  IntegratorStatus start_point(int direction, bool after_event);
  T initial_step(int direction, T bound);
  // Stages 2-8 of a step h, the new state into `slot`; the error norm
  // (inf when non-finite).
  T attempt(T h, Slot& slot);
  // Stages 2-6 and the new state (a cut of an accepted step), then f and g
  // there.
  void trial(T s, Slot& slot);
  void finish_slot(Slot& slot, const T* t_exact = nullptr);
  static int sign_of(T v) { return v > T(0) ? 1 : (v < T(0) ? -1 : 0); }
  bool locatable(int fn) const;
  // Does fn cross between the step start and `slot` in a way that counts:
  // a switch leaving its region, an event in its direction?
  bool crosses(int fn, const Slot& slot, int direction) const;
  bool event_crosses(int j, T v, int direction) const;
  int crossing_side(int fn, const Slot& slot) const;  // switches: +1 up, -1 down
  T crossed_point(int fn, int side) const;            // 0 for events
  int inside_sign(int fn, int side) const;            // sign of g - p before the root
  T estimate(int fn, const Slot& slot) const;         // |s| of the root, linearly
  T g_tolerance(int fn, T p, T g_lo, T g_hi) const;
  // Muller on the step for fn's root in (0, bound->s]; the cut's slot, or
  // at_start when the function is across its root at the step start.
  Located locate(int fn, Slot* bound);
  // Applies firing_ at the current point (already moved there) through the
  // discontinuity layer. Returns the first stopping event or -1.
  int fire(int direction);
  // fire(), then stage 1 at the new point; the status (Stopped, or Zeno
  // after a `cut` step of |out.h|).
  StepResult<T> after_firing(StepResult<T> out, int direction, bool cut);
  void commit(Slot& slot);

  // One step, |h| <= bound; `lands`: it was clipped to exactly bound, and
  // then the time is set to *target (if given) before any event fires.
  StepResult<T> do_step(int direction, T bound, bool& lands, const T* target);
  template <class AfterStep>
  RkResult<T> propagate(T t_end, AfterStep&& after_step);
  void store_hermite(const Slot& end);

  KernelRhs<T> rhs_;
  RkOptions<T> options_;
  int n_ = 0;
  int n_sw_ = 0;
  int n_ev_ = 0;
  Vector<T> abs_tol_, rel_tol_;
  T abs_min_ = T(0), rel_min_ = T(0);

  ExtendedTime<T> time_;
  Vector<T> state_, state_lo_;
  Vector<T> k1_;
  std::vector<T> k_;  // stages 2..8, n each
  Vector<T> y_;       // stage argument
  Vector<T> scale_;   // eps_i of the current step
  Vector<T> err_;     // the last error estimate
  Slot slots_[3];
  std::vector<T> g0_;                       // functions at the step start
  std::vector<int> sig_;                    // events: effective sign at the step start
  std::vector<char> hair_held_;             // events: sig_ from the motion, g still within hair_
  std::vector<T> hair_;                     // |g - p| within which a just-fired function is "on" its root
  std::vector<T> fired_point_;              // switches: the point of the last switch
  std::vector<char> sw_held_;               // switches: region set at fired_point_, argument still within hair_ of it
  std::vector<char> just_fired_;            // fired at the current point
  std::vector<char> at_bound_, candidate_;  // per step
  std::vector<int> cand_side_;
  // Without G-stop: mode-assigning events applied per stage (stage_modes),
  // and the crossings a stage of the current attempt saw (latched).
  StageModes<T> stage_modes_;
  Vector<T> f_end_;  // scratch: f at a step end, for the latched events' motion
  int direction_ = 1;

  // Firing list of the current cut (the layer's: function, crossing, a
  // switch's new region).
  std::vector<discontinuity::Firing> firing_;
  int n_firing_ = 0;

  bool have_k1_ = false;
  bool fresh_ = true;
  T h_next_ = T(0);
  int last_direction_ = 0;
  discontinuity::ZenoRule<T> zeno_;
  std::int64_t total_steps_ = 0, total_rejected_ = 0, locate_calls_ = 0;

  // Hermite data of the last step (grid mode hermite).
  bool keep_hermite_ = false;
  bool have_hermite_ = false;
  T her_t0_ = T(0), her_h_ = T(0);
  Vector<T> her_x0_, her_f0_, her_x1_, her_f1_;
};

extern template class RkfIntegrator<double>;
extern template class RkfIntegrator<long double>;
#ifdef TAYLORC_HAS_FLOAT128
extern template class RkfIntegrator<__float128>;
#endif

}  // namespace taylorc::rk
