// What a flight records the same way whatever the integrator (flight.hpp):
// the maxima of q_c, n_g, q_bar, samples on the time grid, bank reversals,
// and at the end the state, the model events and the constraint violations.
// Internal to the flight drivers (flight_taylor.cpp, flight_rk.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "apps/reentry/flight.hpp"
#include "runtime/integrator/taylor_options.hpp"

namespace taylorc::reentry::detail {

class FlightRecorder {
 public:
  // `start` and `out` must outlive the recorder.
  FlightRecorder(const Simulator& sim, const FlightSpec& spec, const FlightStart& start, FlightResult& out);

  OutputEvaluator& evaluator() { return ev_; }
  const double* params() const { return start_->params.data(); }

  // The start point (t = 0, x0, initial modes): maxima and the first sample.
  void begin();
  // The maxima with one value of constraint c (0 q_c, 1 n_g, 2 q_bar).
  void update_maximum(int c, double value, double t);
  // The maximum of constraint c so far.
  double maximum(int c) const;
  // The maxima with the outputs at (t, x) under `modes`.
  void update_maxima(double t, const double* x, const double* modes);

  // Samples: spec.csv_dt > 0; the next grid time not yet sampled.
  bool sampling() const { return csv_dt_ > 0.0; }
  double next_sample() const { return next_sample_; }
  // The sample at next_sample() (t), then the next grid time.
  void sample(double t, const double* x, const double* modes);

  // The step loop's bookkeeping, the same for every integrator (the Taylor
  // integrator's interface): before_step() is false when the loop must end
  // (t_max reached, the step limit); after_step() records a bank reversal
  // (the modes changed) and is false when the step ended the flight (a
  // terminal event or an integrator failure).
  template <class Integrator>
  bool before_step(const Integrator& integ) {
    if (integ.time() >= spec_->t_max) {
      out_->outcome = "t_max";
      return false;
    }
    if (out_->steps >= spec_->max_steps) {
      status_ = IntegratorStatus::MaxSteps;
      return false;
    }
    modes_before_.assign(integ.modes().data(), integ.modes().data() + integ.modes().size());
    return true;
  }
  // Whether step result r moved the integrator (a step to count).
  static bool moved(const StepResult<double>& r) {
    return r.h != 0.0 && (r.status == IntegratorStatus::Success || r.status == IntegratorStatus::Stopped ||
                          r.status == IntegratorStatus::Zeno);
  }
  template <class Integrator>
  bool after_step(const Integrator& integ, const StepResult<double>& r) {
    status_ = r.status;
    if (moved(r)) ++out_->steps;
    for (Eigen::Index i = 0; i < integ.modes().size(); ++i)
      if (integ.modes()[i] != modes_before_[static_cast<std::size_t>(i)]) {
        out_->reversals.push_back(integ.time());
        break;
      }
    if (r.status == IntegratorStatus::Stopped) stop_event_ = r.stop_event;
    return r.status == IntegratorStatus::Success;
  }
  // The modes that held over the last step.
  const double* modes_before() const { return modes_before_.data(); }
  // The end of a flight that did not go through the step loop.
  void set_end(IntegratorStatus status, int stop_event, std::int64_t steps) {
    status_ = status;
    stop_event_ = stop_event;
    out_->steps = steps;
    if (status == IntegratorStatus::Success) out_->outcome = "t_max";
  }
  // The flight's end: outcome, status, then finish() at the final state x.
  template <class Integrator>
  void end(const Integrator& integ, const double* x) {
    if (out_->outcome.empty()) out_->outcome = integ.outcome(status_, stop_event_);
    out_->status = to_string(status_);
    out_->terminal = status_ == IntegratorStatus::Stopped;
    finish(integ, integ.time(), x, integ.modes().data());
  }

  // Model events and G-stop counts from any integrator with the Taylor
  // integrator's event log interface; then the end (state, outputs,
  // maxima and sample there, violation intervals).
  template <class Integrator>
  void finish(const Integrator& integ, double t, const double* x, const double* modes) {
    out_->gstops_piecewise = integ.gstop_count(EventKind::piecewise);
    out_->gstops_table = integ.gstop_count(EventKind::table);
    for (const auto& e : integ.event_log()) {
      if (e.kind == EventKind::user)
        out_->events.push_back({integ.event_name(e), static_cast<double>(e.t), e.crossing});
      else if (spec_->log_gstops)
        out_->gstops.push_back({static_cast<double>(e.t), describe_gstop(e.kind, e.index, e.from, e.to)});
    }
    finish_at(t, x, modes);
  }

 private:
  std::string describe_gstop(EventKind kind, int index, int from, int to) const;
  void finish_at(double t, const double* x, const double* modes);

  const Simulator* sim_;
  const FlightSpec* spec_;
  const FlightStart* start_;
  FlightResult* out_;
  OutputEvaluator ev_;
  double csv_dt_ = 0.0, next_sample_ = 0.0;
  double start_value_[3] = {0, 0, 0};
  int o_H_, o_mach_, o_d_, o_alpha_, o_sigma_;
  std::vector<double> modes_before_;
  IntegratorStatus status_ = IntegratorStatus::Success;
  int stop_event_ = -1;
};

// The drivers: fly `spec` from `start` into `out` (whose outcome, status,
// terminal flag and counts they set).
void fly_taylor(const Simulator& sim, const FlightSpec& spec, const FlightStart& start, FlightResult& out);
void fly_runge_kutta(const Simulator& sim, const FlightSpec& spec, const FlightStart& start, FlightResult& out);

}  // namespace taylorc::reentry::detail
