// A cheap bracket of log(x), for choosing between two step estimates
// without computing both logarithms (step_control.hpp).
//
// x = 2^e m with m in [1, 2): log x = e ln 2 + log(m), and log(m) =
// log(1 + t) is a degree-5 polynomial in t = m - 1 to within 1.2e-5 (least
// squares on Chebyshev points, checked on 2e6 points of [0, 1)). The bracket
// adds 3e-5 plus a relative 1e-12 for the rounding of e ln 2, far more than
// the 1-ulp error of any libm log, so the computed log(x) lies inside it.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace taylorc {

// lo <= log(x) <= hi (as libm computes it) for a positive, normal, finite x;
// false (lo, hi untouched) otherwise.
inline bool log_bracket(double x, double& lo, double& hi) {
  if (!(x >= 0x1p-1022 && x <= 0x1.fffffffffffffp+1023)) return false;
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int e = static_cast<int>(bits >> 52) - 1023;
  const double m = std::bit_cast<double>((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
  const double t = m - 1.0;
  const double log_m =
      t * (0.9994349429193855 + t * (-0.49134746154201064 +
                                     t * (0.2878246933305276 + t * (-0.13413330529758125 + t * 0.03137662205782843))));
  const double centre = static_cast<double>(e) * 0.6931471805599453 + log_m;
  const double err = 3e-5 + 1e-12 * std::fabs(centre);
  lo = centre - err;
  hi = centre + err;
  return true;
}

}  // namespace taylorc
