// The Taylor flight (flight_taylor.cpp) one step at a time, on an
// integrator made elsewhere: fly_taylor runs it on a TaylorIntegrator of
// the simulator's kernel, a batch campaign (campaign_batch.cpp) on the
// lanes of a BatchTaylorIntegrator. The same calls in the same order, so
// both fly the same flight.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "apps/reentry/flight_recorder.hpp"
#include "runtime/integrator/taylor_integrator.hpp"

namespace taylorc::reentry::detail {

// The integrator options of a Taylor flight.
TaylorOptions<double> taylor_options(const FlightSpec& spec);

// Sets `ti` to the start `st`: parameters, state, modes and tables.
void apply_start(TaylorIntegrator<double>& ti, const FlightStart& st);

class TaylorFlight {
 public:
  // Sets `ti` (made with taylor_options(spec)) to the start `st`; sim, spec,
  // st, out and ti must outlive the flight.
  TaylorFlight(const Simulator& sim, const FlightSpec& spec, const FlightStart& st, FlightResult& out,
               TaylorIntegrator<double>& ti);
  // One step and its records; false when the flight has ended.
  bool step();
  // The end state, events and violations into `out`.
  void finish();
  // Called with (constraint, value, the step's start t0, the maximum's
  // offset s in the step, the step's modes) for every step's polynomial
  // maximum, right after the step (flight_gradient.cpp).
  using MaximumHook = std::function<void(int, double, double, double, const double*)>;
  void on_maximum(MaximumHook f) { on_maximum_ = std::move(f); }
  // The tape row of constraint c (q_c, n_g, q_bar).
  int row(int c) const { return rows_[static_cast<std::size_t>(c)]; }

 private:
  const FlightSpec* spec_;
  TaylorIntegrator<double>* ti_;
  FlightRecorder rec_;
  std::array<int, 3> rows_{};  // tape rows of q_c, n_g, q_bar
  bool rows_ok_ = true;
  std::vector<double> x_;
  MaximumHook on_maximum_;
};

}  // namespace taylorc::reentry::detail
