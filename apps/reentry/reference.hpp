// An independent high-precision reference for a flight (issue: "TSI vs
// truth, not only RKF vs TSI"): the Taylor integrator in long double or
// __float128 on the C++ kernel generated at build time from the same model
// file (the recurrences are templates on the number type), at a tolerance
// far below double's rounding, from the same start (FlightStart: parameters
// and tables in double, converted exactly). Only the end is kept.
//
//   ReferenceResult ref = reference_flight(sim, spec, Precision::long_double);
//   // ref.state: r, tau, delta, V, gamma, chi, Q at the terminal event
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "apps/reentry/flight.hpp"

namespace taylorc::reentry {

enum class Precision { long_double, float128 };
Precision parse_precision(const std::string& name);  // "long-double", "float128"
const char* to_string(Precision p);
// The tolerance the reference runs at unless told: 1e-18 (long double,
// epsilon 1.1e-19), 1e-28 (__float128, epsilon 1.9e-34; far below what a
// double run can be compared against, the cost of its software arithmetic
// kept to seconds).
double default_reference_tol(Precision p);
// Throws std::invalid_argument for a tolerance below 10x the type's rounding
// unit or not positive (0: the default, accepted).
void check_reference_tol(Precision p, double tol);

struct ReferenceResult {
  std::string outcome;  // as FlightResult::outcome
  bool terminal = false;
  long double t = 0;
  std::array<long double, 7> state{};  // r, tau, delta, V, gamma, chi, Q
  long double H = 0, mach = 0;
  std::int64_t steps = 0;
  int order = 0;
  double tol = 0;
  double seconds = 0;  // wall time of the flight
};

// The flight `spec` describes (its profile, wind, t_max; its tolerance,
// order and integrator are ignored) on the generated kernel of the model
// `sim` flies (KernelInfo::model_name: horus, horus_wind, horus_cartesian),
// with the Taylor integrator in `precision` at `tol` (0: the default).
// Throws std::invalid_argument for a model without a generated kernel and
// std::runtime_error for a __float128 request where the build has none.
ReferenceResult reference_flight(const Simulator& sim, const FlightSpec& spec, Precision precision, double tol = 0);

}  // namespace taylorc::reentry
