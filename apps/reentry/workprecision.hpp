// Work-precision (reentry workprecision): for n random trajectories (the
// campaign's draws), the final-state error of each method against the
// independent high-precision reference (reference.hpp: long double TSI at
// 1e-18 on the generated kernel) versus the CPU time per trajectory, over
// the tolerances -- the DiffEqBenchmarks work-precision diagram.
// The error of one flight: max over H, tau, delta, V_G, Q of |(x - ref) / ref|
// at the terminal event (compare.hpp's values); a flight that ends on
// another event than the reference's counts as `mismatched` (and its error
// is what it is: typically large).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/reentry/campaign.hpp"

namespace taylorc::reentry {

struct WorkPrecisionOptions {
  CampaignOptions draw;  // n, seed, wind, controls, spreads, models_dir
  std::vector<double> tols{1e-5, 1e-6, 1e-7, 1e-8, 1e-10, 1e-12, 1e-14};
  // tsi-cpp, tsi-jit, rkf56, rkf56-gstop, dopri5, rkf78
  std::vector<std::string> methods{"tsi-cpp", "tsi-jit", "rkf56", "rkf56-gstop", "dopri5", "rkf78"};
  int threads = 0;
};

struct WorkPrecisionPoint {
  std::string method;
  double tol = 0;
  double cpu_us = 0;  // mean CPU time per trajectory
  double error_median = 0, error_max = 0;
  std::int64_t mismatched = 0;
};

struct WorkPrecisionResult {
  std::int64_t n = 0;
  double reference_tol = 0, reference_cpu_s = 0;
  std::vector<WorkPrecisionPoint> points;
};

// Throws std::invalid_argument for an unknown method.
WorkPrecisionResult compute_workprecision(const WorkPrecisionOptions& o);
nlohmann::ordered_json workprecision_json(const WorkPrecisionOptions& o, const WorkPrecisionResult& r);

}  // namespace taylorc::reentry
