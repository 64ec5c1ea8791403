// The paper's batch results (Bergsma & Mooij 2016 Tables 2, 5 and 6 as
// /work/shared/spec/experiments.md E1-E3 quotes them: 5,000 trajectories on
// an Intel Core i7 at 1.60 GHz, one thread), for `reentry bench` and
// `reentry tables` to print next to what is measured here.
#pragma once

#include <optional>

namespace taylorc::reentry {

struct PaperRatio {
  double tol;
  double no_gstop_no_wind, no_gstop_wind;  // Table 5: RKF without G-stop / TSI
  double gstop_no_wind, gstop_wind;        // Table 6: RKF with G-stop / TSI
};

inline constexpr PaperRatio kPaperRatios[] = {
    {1e-5, 2.20, 0.67, 4.13, 10.46},  {1e-6, 2.37, 0.81, 3.99, 9.99},  {1e-7, 2.66, 0.96, 3.79, 9.23},
    {1e-8, 3.09, 1.18, 3.82, 8.75},   {1e-10, 4.68, 1.89, 4.46, 7.64}, {1e-12, 7.27, 3.00, 6.28, 7.98},
    {1e-14, 11.98, 4.79, 9.77, 8.80},
};

// Table 2: the optimal fixed TSI order and its batch time [s] per tolerance;
// Tables 5 and 6: the RKF5(6) batch times [s] (without, with G-stop).
struct PaperBatch {
  double tol;
  int order_no_wind;
  double tsi_s_no_wind;
  int order_wind;
  double tsi_s_wind;
  double rkf_s_no_wind, rkf_s_wind;              // Table 5
  double rkf_gstop_s_no_wind, rkf_gstop_s_wind;  // Table 6
};

inline constexpr PaperBatch kPaperBatches[] = {
    {1e-5, 8, 1.491, 6, 5.358, 3.276, 3.603, 6.162, 56.03},
    {1e-6, 8, 1.785, 6, 5.976, 4.228, 4.817, 7.119, 59.72},
    {1e-7, 10, 2.187, 8, 6.656, 5.819, 6.374, 8.299, 61.42},
    {1e-8, 10, 2.596, 8, 7.309, 8.034, 8.596, 9.927, 63.94},
    {1e-10, 12, 3.463, 10, 9.157, 16.21, 17.33, 15.46, 69.96},
    {1e-12, 16, 4.527, 11, 12.010, 32.93, 35.97, 28.41, 95.89},
    {1e-14, 18, 5.891, 13, 15.821, 70.57, 75.72, 57.54, 139.2},
};
inline constexpr int kPaperBatchSize = 5000;

inline bool same_tol(double a, double b) { return a > 0.99 * b && a < 1.01 * b; }

// The paper's ratio at `tol` (within 1 %), if it has one.
inline std::optional<double> paper_ratio(double tol, bool gstop, bool wind) {
  for (const PaperRatio& r : kPaperRatios)
    if (same_tol(tol, r.tol))
      return gstop ? (wind ? r.gstop_wind : r.gstop_no_wind) : (wind ? r.no_gstop_wind : r.no_gstop_no_wind);
  return std::nullopt;
}

// The paper's batch row at `tol`, if it has one.
inline const PaperBatch* paper_batch(double tol) {
  for (const PaperBatch& b : kPaperBatches)
    if (same_tol(tol, b.tol)) return &b;
  return nullptr;
}

}  // namespace taylorc::reentry
