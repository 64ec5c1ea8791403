// Options, statuses and results of the adaptive Taylor integrator.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "runtime/events/event_options.hpp"
#include "runtime/kernel/eigen_float128.hpp"
#include "runtime/kernel/scalar_math.hpp"

namespace taylorc {

template <class T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// One row per output time, one column per state; row-major so that a row
// (one state vector) is contiguous.
template <class T>
using StateMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Step-size controllers (see step_control.hpp for the formulas).
enum class StepControl {
  JorbaZou,  // Jorba & Zou 2005, tolerance-weighted norms, heyoka's safety factor
  Paper,     // Bergsma & Mooij 2016, Eq. 22-27
};

enum class IntegratorStatus {
  Success,
  MaxSteps,       // options.max_steps reached before the target time
  NonFinite,      // a state or Taylor coefficient became inf/NaN
  StepTooSmall,   // the controller's step no longer advances the time
  InvalidInput,   // a target time or grid that cannot be integrated to
  Stopped,        // a terminal event (`stop`) fired; the result names it
  TooManyEvents,  // options.events.max_events reached in one call
  Zeno,           // events accumulate: options.events.zeno_steps tiny event steps in a row
};

const char* to_string(IntegratorStatus status);
const char* to_string(StepControl control);

struct KernelInfo;
// The outcome of a run, as every integrator names it: "t_end" on Success,
// the terminal event's name (info.events[stop_event]) on Stopped, else the
// status (to_string).
std::string event_outcome(const KernelInfo& info, IntegratorStatus status, int stop_event);

template <class T>
struct TaylorOptions {
  // Taylor order K >= 2, or 0 for automatic: K = max(2, ceil(-ln(eps)/2 + 1))
  // with eps the smallest positive tolerance (Jorba & Zou 2005).
  int order = 0;
  StepControl controller = StepControl::JorbaZou;

  // Per-component tolerance eps_i = max(rel_i |x_i|, abs_i) (Eq. 22). The
  // vectors, when non-empty, override the scalars and must have one entry per
  // state. Absolute tolerances must be > 0, relative ones >= 0.
  T tol_abs = math::epsilon<T>();
  T tol_rel = math::epsilon<T>();
  Vector<T> abs_tol;
  Vector<T> rel_tol;

  // Steps per propagate_until/propagate_grid call; 0 = unlimited.
  std::int64_t max_steps = 10'000'000;
  // Upper bound on |h|; 0 = none.
  T max_step = T(0);
  // A controller step with |h| below this is StepTooSmall (besides the
  // steps that no longer change the time); 0 = no such bound.
  T min_step = T(0);
  // Keep every step's polynomial (see dense_history()).
  bool dense_output = false;

  // G-stop: events, breakpoints and knots (runtime/events/event_options.hpp).
  EventOptions<T> events;
};

template <class T>
struct StepResult {
  IntegratorStatus status = IntegratorStatus::Success;
  T h = T(0);           // signed step taken; 0 when no step was taken
  T t = T(0);           // time after the step
  int n_events = 0;     // G-stops and events fired at the step's end
  int stop_event = -1;  // Stopped: the terminal event's index
};

template <class T>
struct PropagateResult {
  IntegratorStatus status = IntegratorStatus::Success;
  T t = T(0);                // time reached
  std::int64_t n_steps = 0;  // steps taken by this call
  T min_h = T(0);            // smallest and largest |h| of those steps
  T max_h = T(0);
  std::int64_t n_events = 0;  // G-stops and events fired by this call
  int stop_event = -1;        // Stopped: the terminal event's index
};

template <class T>
struct GridResult {
  IntegratorStatus status = IntegratorStatus::Success;
  T t = T(0);
  std::int64_t n_steps = 0;
  std::int64_t n_events = 0;
  int stop_event = -1;
  // Row j is the state at grid[j]; only the points reached are present, so
  // states.rows() < grid.size() unless status is Success.
  StateMatrix<T> states;
};

}  // namespace taylorc
