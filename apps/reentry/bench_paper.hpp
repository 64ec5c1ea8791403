// The paper's RKF5(6)/TSI time ratios per tolerance (Bergsma & Mooij 2016
// Tables 5 and 6 as /work/shared/spec/experiments.md E2-E3 quotes them:
// 5,000 trajectories on an Intel Core i7 at 1.60 GHz), for `reentry bench`
// to print next to the ratios measured here.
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

// The paper's ratio at `tol` (within 1 %), if it has one.
inline std::optional<double> paper_ratio(double tol, bool gstop, bool wind) {
  for (const PaperRatio& r : kPaperRatios)
    if (tol > 0.99 * r.tol && tol < 1.01 * r.tol)
      return gstop ? (wind ? r.gstop_wind : r.gstop_no_wind) : (wind ? r.no_gstop_wind : r.no_gstop_no_wind);
  return std::nullopt;
}

}  // namespace taylorc::reentry
