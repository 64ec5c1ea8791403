// What `reentry simulate` prints and writes: the JSON report, the readable
// summary, the trajectory CSV.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/reentry/flight.hpp"

namespace taylorc::reentry {

// Where the flight's inputs came from (echoed in the report).
struct RunContext {
  std::string model;    // horus, horus_wind or horus_cartesian
  std::string backend;  // cpp, jit, interp
  std::string integrator = "tsi";
  double tol = 0.0;
  std::optional<std::uint64_t> wind_seed;
  std::string wind_file;
  Profile profile;
  std::array<double, 6> energy_nodes{};
};

// Keys (SI, radians unless _deg): model, backend, integrator, tol, order, wind, outcome,
// status, t, state {r,tau,delta,V,gamma,chi,Q}, H, mach, d, d_deg,
// E_nodes, alpha_nodes_deg, sigma_nodes_deg, bank_sign0, bank_reversals,
// max {q_c, n_g, q_bar: [value, time]}, max_method, limits, violations
// [{constraint, t_start, t_end}], steps (and for the Runge-Kutta
// integrators rejected_steps, rhs_calls), gstops {piecewise, table}, events
// [{name, t, direction}]. Deterministic: no timing (add it yourself).
nlohmann::ordered_json json_report(const FlightResult& r, const RunContext& ctx);

// One number through a printf format ("%.3f"), for the text and Markdown reports.
std::string format_number(const char* format, double v);

// The readable summary (several lines, ends with '\n').
std::string text_summary(const FlightResult& r, const RunContext& ctx);

// t, H, tau, delta, V, gamma, chi, Mach, alpha, sigma, q_c, n_g, q_bar, d, Q
// (SI, radians), one row per sample, 17 significant digits.
void write_trajectory_csv(const FlightResult& r, const std::string& path);

}  // namespace taylorc::reentry
