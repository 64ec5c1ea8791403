// Reference control profile by trajectory optimisation (horus-model.md §5):
// the 12 node values (alpha in [15, 40] deg, |sigma| in [0, 90] deg), the
// objective the heat load Q at the end, subject to reaching `taem` and to
// the path constraints with a margin m:
//     max q_c <= 5.3e5 (1 - m),  max n_g <= 2.5 (1 - m),  max q_bar <= 1e4 (1 - m),
// and, for the outcome, a continuous measure c_reach <= 0:
//     taem:      (M_min - Mach_end) / 2.5, M_min = 2.5 (1 + m) unless given
//                (arrive with a Mach margin)
//     low_mach:  m + (d_end - 0.75 deg) / 0.75 deg (how far from the target)
//     miss:      m + (d_min - 0.75 deg) / 0.75 deg
//     otherwise: 10
// (taem at Mach 2.5 and low_mach at d = 0.75 deg are the same flight, both
// give m: c_reach is continuous there); and the altitude at the end in a
// window around the TAEM interface (~25 km; default 22.5-27.5 km):
//     c_H = max(H_end - H_hi, H_lo - H_end) / 25 km.
// (Without it, least Q flies high: alpha = 40 deg throughout, ending at
// 37 km.) Derivative-free NLopt algorithms:
// COBYLA with the four inequality constraints (default), or Sbplx /
// Nelder-Mead on the objective plus a quadratic penalty. Variables scaled to
// [0, 1] by their bounds. Deterministic: the same start gives the same result.
//
// Gradient-based (optimize_profile_gradient): SLSQP (default) or MMA on the
// exact derivatives of Q and of the five constraints with respect to the
// nodes from one augmented flight per evaluation (flight_gradient.hpp): the
// maxima by the envelope theorem, c_reach and c_H by the derivatives of
// Mach, d and H at the end (c_reach's branch is the flight's outcome; the
// constant 10 of a flight that ends elsewhere has gradient 0).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "apps/reentry/flight.hpp"
#include "apps/reentry/flight_gradient.hpp"

namespace taylorc::reentry {

struct OptimizeOptions {
  double tol = 1e-8;                 // integration tolerance of the evaluations
  double margin = 0.02;              // relative margin on every constraint
  std::string algorithm = "cobyla";  // cobyla | sbplx | neldermead; with gradients slsqp | mma
  int max_evals = 3000;
  // Gradient runs: derivative-free (COBYLA) flights before the gradient
  // method, which starts from their best point (0: none). From 1 of 6
  // starts near the model's nodes SLSQP with restarts alone ends in another
  // point (Q +0.3 %, t 1200 s); after 150 COBYLA flights all 6 reach the
  // optimum (docs/sensitivities.md).
  int prephase_evals = 150;
  // Gradient runs: at most this many restarts from the best point met
  // (fresh quasi-Newton matrix), until a run lowers Q by less than
  // restart_gain (relative) with a feasible best. From the model's nodes
  // SLSQP stalls infeasible at Q +0.3 % and its restart reaches the optimum
  // (docs/sensitivities.md).
  int restarts = 4;
  double restart_gain = 1e-6;
  double xtol_rel = 1e-7;
  double initial_step = 0.05;                       // in the scaled variables
  double penalty = 1e3;                             // sbplx / neldermead
  double h_end_min = 22500.0, h_end_max = 27500.0;  // altitude window at the end [m]
  // Least Mach at taem (0: 2.5 (1 + margin)); 2.65 keeps 15 of 20 wind
  // profiles (seeds 1-20) reaching taem, against 10 with 2.55, for +0.2 % Q.
  double mach_end_min = 2.65;
  std::optional<WindSamples> wind;
  // Called after every evaluation (progress); may be empty.
  std::function<void(int evals, const Profile&, const FlightResult&, bool feasible)> progress;
};

struct OptimizeResult {
  Profile best;            // the best feasible profile met (else the last one)
  FlightResult flight;     // its flight
  bool feasible = false;   // every constraint <= 0 with the margin
  int evals = 0;           // flights in all
  int prephase_evals = 0;  // of which the derivative-free pre-phase's (gradient runs)
  int gradient_runs = 0;   // the gradient method's runs (restarts + 1)
  std::string stop_reason;
};

// The constraint values (<= 0 feasible): q_c, n_g, q_bar, reach, altitude.
inline constexpr int kConstraints = 5;
// mach_min: the least Mach number at taem (0: 2.5 (1 + margin)).
std::array<double, kConstraints> constraint_values(const FlightResult& r, double margin, double h_lo = 22500.0,
                                                   double h_hi = 27500.0, double mach_min = 0.0);

// Their derivatives with respect to the nodes (per degree), as constraint_values.
std::array<NodeGradient, kConstraints> constraint_gradients(const FlightGradient& g, double margin,
                                                            double h_lo = 22500.0, double h_hi = 27500.0,
                                                            double mach_min = 0.0);

// The constraints of the peaks of q_c, n_g, q_bar after their largest
// (FlightGradient::peaks; the largest is constraint_values'): `slots` per
// quantity, q_c's first, each as constraint_values writes the maximum's
// (value <= 0 feasible) with its gradient per degree; -1 where there are
// fewer peaks.
std::vector<Peak> secondary_peak_constraints(const FlightGradient& g, double margin, int slots);

bool nlopt_available();
// Throws std::runtime_error if NLopt is not available or fails to start.
OptimizeResult optimize_profile(const Simulator& sim, const Profile& start, const OptimizeOptions& opts);
// The same with gradients (opts.algorithm slsqp or mma; "cobyla", the
// default, means slsqp here) after opts.prephase_evals COBYLA flights on
// `plain` (the kernel without sensitivities).
OptimizeResult optimize_profile_gradient(const Simulator& plain, const GradientSimulator& sim, const Profile& start,
                                         const OptimizeOptions& opts);

}  // namespace taylorc::reentry
