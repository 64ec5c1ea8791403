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
// Instantiated for double, long double and __float128. The kernel must
// outlive the integrator; one integrator per thread (the kernel may be
// shared). Programmer errors (sizes, invalid options) throw
// std::invalid_argument; everything that depends on the numbers is a status.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/integrator/dense_output.hpp"
#include "runtime/integrator/extended_time.hpp"
#include "runtime/integrator/step_control.hpp"
#include "runtime/integrator/taylor_options.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc {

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

  // The state at each grid time, from the steps' polynomials; the grid must
  // be finite, monotone in the direction of integration and start at or
  // after the current time (else InvalidInput). Ends at grid.back().
  GridResult<T> propagate_grid(const std::vector<T>& grid);

  // The last successful step's polynomials (invalid before the first step,
  // after set_time/set_state and after a failed step).
  StepPolynomial<T> dense() const;
  // The last step's polynomials at t (throws std::logic_error if none).
  Vector<T> evaluate_dense(T t) const;
  // The tape of the last jet, all rows (outputs and event functions too) at
  // the start of the last step: tape()[v * (order() + 1) + k].
  const T* tape() const { return tape_.data(); }
  // Every step since the last set_time/set_state or change of direction,
  // when options.dense_output is set.
  const DenseHistory<T>& dense_history() const { return history_; }

 private:
  // Outcome of the controller stage: a step magnitude, or why there is none.
  struct Proposal {
    IntegratorStatus status;
    T h_abs;
  };

  // The stages of a step. An event engine fits between choose_step() and
  // advance(): the jet is known, so it can shorten h to a root of g.
  void compute_jet();
  Proposal choose_step(int direction, T bound) const;
  IntegratorStatus advance(T h);

  // compute_jet + choose_step + advance, |h| <= bound; `lands` when the step
  // was clipped to exactly `bound` (the caller's target).
  StepResult<T> do_step(int direction, T bound, bool& lands);
  // propagate_until and propagate_grid share this loop.
  template <class AfterStep>
  PropagateResult<T> propagate(T t_end, AfterStep&& after_step);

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
  // Active table segments and piecewise branches: switched by the event
  // engine (later); empty until then, passed as null pointers.
  std::vector<T> table_segments_;
  std::vector<std::int32_t> branches_;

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
