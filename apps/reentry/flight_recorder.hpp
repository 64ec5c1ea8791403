// What a flight records the same way whatever the integrator (flight.hpp):
// the maxima of q_c, n_g, q_bar, samples on the time grid, bank reversals,
// and at the end the state, the model events and the constraint violations.
// Internal to the flight drivers (flight_taylor.cpp, flight_rk.cpp).
#pragma once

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
  // The maxima with the outputs at (t, x) under `modes`.
  void update_maxima(double t, const double* x, const double* modes);

  // Samples: spec.csv_dt > 0; the next grid time not yet sampled.
  bool sampling() const { return csv_dt_ > 0.0; }
  double next_sample() const { return next_sample_; }
  // The sample at next_sample() (t), then the next grid time.
  void sample(double t, const double* x, const double* modes);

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
      else out_->gstops.push_back({static_cast<double>(e.t), describe_gstop(e.kind, e.index, e.from, e.to)});
    }
    finish_at(t, x, modes);
  }

 private:
  std::string describe_gstop(EventKind kind, int index, int from, int to) const;
  void finish_at(double t, const double* x, const double* modes);

  const Simulator* sim_;
  const FlightStart* start_;
  FlightResult* out_;
  OutputEvaluator ev_;
  double csv_dt_ = 0.0, next_sample_ = 0.0;
  double start_value_[3] = {0, 0, 0};
  int o_H_, o_mach_, o_d_, o_alpha_, o_sigma_;
};

// The drivers: fly `spec` from `start` into `out` (whose outcome, status,
// terminal flag and counts they set).
void fly_taylor(const Simulator& sim, const FlightSpec& spec, const FlightStart& start, FlightResult& out);
void fly_runge_kutta(const Simulator& sim, const FlightSpec& spec, const FlightStart& start, FlightResult& out);

}  // namespace taylorc::reentry::detail
