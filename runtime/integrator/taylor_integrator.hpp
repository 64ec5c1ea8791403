// Adaptive Taylor integrator over any Kernel<T> (taylor-method.md §2).
//
// Each step: write the state into the tape, one kernel jet call for all
// coefficients up to order K, a step size from the last two coefficients
// (step_control.hpp), the new state by Horner. No allocation and no virtual
// call other than the jet per step.
//
//     TaylorOptions<double> opts;
//     opts.tol_abs = opts.tol_rel = 1e-15;  // order 0: automatic (19 here)
//     TaylorIntegrator<double> ti(kernel, opts);
//     ti.set_state(x0);
//     auto r = ti.propagate_until(100.0);   // ends exactly at t = 100
//     if (r.status != IntegratorStatus::Success) ...
//
// Round-off: time is double-length (extended_time.hpp) and the state update
// x + d is a compensated sum (a hidden low part per component, reset by
// set_state), so long integrations are limited by the truncation error,
// not by the ~sqrt(steps) ulp of plain summation.
//
// When the last two coefficients give no bound (all zero: a polynomial
// solution) the step is 10x the last controller step, else the distance to
// the target (propagate_*) or |max_h| (step), else max(1, |t|).
//
// Events (G-stop, runtime/events/event_engine.hpp): every step is cut to
// end on the earliest root of a model event's function or on a piecewise
// breakpoint or table knot the step would cross; the branches and segments
// switch there and the events' actions run. The log (event_log()) has every
// G-stop and event in time order; a terminal event ends propagate_* with
// IntegratorStatus::Stopped and the event's index (outcome() names it).
// Tables must be given (set_table) before the first step.
//
//     ti.set_table("wind", tables::natural_spline_table(x, y));
//     auto r = ti.propagate_until(100.0);
//     std::cout << ti.outcome(r);              // "t_end", or e.g. "impact"
//
// Instantiated for double, long double and __float128. The kernel must
// outlive the integrator; one integrator per thread (the kernel may be
// shared). Programmer errors (sizes, invalid options) throw
// std::invalid_argument; everything that depends on the numbers is a status.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/events/event_engine.hpp"
#include "runtime/integrator/dense_output.hpp"
#include "runtime/integrator/extended_time.hpp"
#include "runtime/integrator/step_control.hpp"
#include "runtime/integrator/taylor_options.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc {

// A propagate_until in progress, one step at a time (the batch integrator
// interleaves the steps of its lanes' trajectories).
template <class T>
struct Propagation {
  T t_end = T(0);
  int direction = 1;
  PropagateResult<T> result;
  bool done = false;  // result is final
};

template <class T>
class TaylorIntegrator {
 public:
  // Time starts at 0, parameters and modes at the kernel's defaults, the
  // state at the kernel's initial state for those parameters.
  explicit TaylorIntegrator(const Kernel<T>& kernel, TaylorOptions<T> options = {});

  void set_time(T t);
  void set_state(const Vector<T>& x);
  void set_params(const Vector<T>& p);
  void set_params(const std::vector<T>& p);
  void set_modes(const Vector<T>& m);
  void set_modes(const std::vector<T>& m);
  // A table's data, by index or name (KernelInfo::tables); shared, so one
  // table may serve many integrators. Throws std::out_of_range for an
  // unknown table.
  void set_table(int i, std::shared_ptr<const tables::Table> table);
  void set_table(int i, tables::Table table);
  void set_table(const std::string& name, tables::Table table);

  T time() const { return time_.hi(); }
  // The time with its low part (time() is its high part).
  const ExtendedTime<T>& extended_time() const { return time_; }
  const Vector<T>& state() const { return state_; }
  const Vector<T>& params() const { return params_; }
  const Vector<T>& modes() const { return modes_; }
  int order() const { return order_; }
  const TaylorOptions<T>& options() const { return options_; }
  const KernelInfo& info() const { return kernel_->info(); }
  // The effective per-component tolerances (the scalars expanded).
  const Vector<T>& abs_tol() const { return abs_tol_; }
  const Vector<T>& rel_tol() const { return rel_tol_; }

  // One step in the direction of max_h's sign, with |h| <= |max_h|
  // (+/-inf: unbounded). max_h = 0 or NaN is InvalidInput.
  StepResult<T> step(T max_h = math::infinity<T>());

  // Steps until t_end (either direction); the last step is clipped so that
  // time() == t_end exactly on Success.
  PropagateResult<T> propagate_until(T t_end);

  // propagate_until(t_end) as begin_propagation(t_end) followed by
  // continue_propagation until it returns false (then p.result is what
  // propagate_until returns; the same steps, bit for bit).
  Propagation<T> begin_propagation(T t_end);
  bool continue_propagation(Propagation<T>& p);

  // The state at each grid time, from the steps' polynomials; the grid must
  // be finite, monotone in the direction of integration and start at or
  // after the current time (else InvalidInput). Ends at grid.back().
  GridResult<T> propagate_grid(const std::vector<T>& grid);

  // The last successful step's polynomials (invalid before the first step,
  // after set_time/set_state and after a failed step).
  StepPolynomial<T> dense() const;
  // The last step's polynomials at t (throws std::logic_error if none).
  Vector<T> evaluate_dense(T t) const;
  // The tape of the last jet at the start of the last step:
  // tape()[v * (order() + 1) + k], the rows a step needs (states, event and
  // switching functions; rows from KernelInfo::n_step_vars on, which only
  // outputs need, may be stale: the jet is called with skip_outputs).
  const T* tape() const { return tape_.data(); }
  // Every step since the last set_time/set_state or change of direction,
  // when options.dense_output is set.
  const DenseHistory<T>& dense_history() const { return history_; }

  // Every G-stop and event since construction or clear_event_log(), in
  // time order (options.events.log).
  const std::vector<EventRecord<T>>& event_log() const { return engine_.log(); }
  void clear_event_log() { engine_.clear_log(); }
  // G-stops of a kind (piecewise or table) since construction.
  std::int64_t gstop_count(EventKind kind) const { return engine_.gstop_count(kind); }
  // A log entry's name: the event's, the table's, or "piecewise N".
  std::string event_name(const EventRecord<T>& r) const;
  // "t_end" on Success, the terminal event's name on Stopped, else the
  // status (to_string).
  std::string outcome(IntegratorStatus status, int stop_event) const;
  template <class Result>
  std::string outcome(const Result& r) const {
    return outcome(r.status, r.stop_event);
  }
  // The active branch of a piecewise definition and segment of a table.
  int branch(int piecewise) const { return engine_.branch(piecewise); }
  int segment(int table) const { return engine_.segment(table); }
  // Inputs of a kernel call at the current time and state (for outputs):
  // pointers into this integrator, valid until it changes.
  StepInputs<T> step_inputs() const;
  const EventEngine<T>& events() const { return engine_; }

 private:
  // Outcome of the controller stage: a step magnitude, or why there is none.
  struct Proposal {
    IntegratorStatus status;
    T h_abs;
  };

  // The stages of a step. The event engine fits between choose_step() and
  // advance(): the jet is known, so it can shorten h to a root of g.
  void compute_jet();
  // compute_jet, then the branches/segments the engine must choose anew
  // (the jet recomputed when one changes).
  void compute_selected_jet(int direction);
  Proposal choose_step(int direction, T bound) const;
  IntegratorStatus advance(T h);

  // compute_jet + choose_step + advance, |h| <= bound; `lands` when the step
  // was clipped to exactly `bound` (the caller's target).
  StepResult<T> do_step(int direction, T bound, bool& lands);
  // propagate_until and propagate_grid share this loop.
  template <class AfterStep>
  PropagateResult<T> propagate(T t_end, AfterStep&& after_step);
  template <class AfterStep>
  bool continue_propagation(Propagation<T>& p, AfterStep&& after_step);

  void invalidate_steps();

  const Kernel<T>* kernel_;
  TaylorOptions<T> options_;
  int order_ = 0;
  int n_states_ = 0;
  StepController<T> controller_;
  Vector<T> abs_tol_, rel_tol_;

  ExtendedTime<T> time_;
  Vector<T> state_;
  Vector<T> state_lo_;    // low parts of a compensated sum of the increments
  Vector<T> next_state_;  // advance() writes here, swapped in when finite
  Vector<T> next_lo_;
  Vector<T> params_;
  Vector<T> modes_;
  // Events, and the active table segments and piecewise branches.
  EventEngine<T> engine_;

  std::vector<T> tape_;  // n_vars x (order + 1)
  T last_h_ = T(0);      // magnitude of the last controller step (0: none)
  int last_direction_ = 0;
  bool have_dense_ = false;
  ExtendedTime<T> dense_t0_;
  T dense_h_ = T(0);
  DenseHistory<T> history_;
};

extern template class TaylorIntegrator<double>;
extern template class TaylorIntegrator<long double>;
#ifdef TAYLORC_HAS_FLOAT128
extern template class TaylorIntegrator<__float128>;
#endif

}  // namespace taylorc
