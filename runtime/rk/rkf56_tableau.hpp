// Fehlberg's embedded Runge-Kutta pair RKF5(6), 8 stages.
//
// Source: E. Fehlberg, "Classical fifth-, sixth-, seventh-, and eighth-order
// Runge-Kutta formulas with stepsize control", NASA TR R-287, 1968 (a US
// Government work). The fractions below were transcribed into this project
// from the team's data file rkf56_fehlberg_coefficients.csv, itself
// transcribed from Tudat (github Tudat/tudat,
// Tudat/Mathematics/NumericalIntegrators/rungeKuttaCoefficients.cpp,
// initializeRungeKuttaFehlberg56Coefficients, commit 12ad3a768be9; BSD-3,
// TU Delft) and identical in other public codes. Only the numbers are taken
// (mathematical facts of the published method), no code. The order
// conditions are checked with exact rational arithmetic in
// tests/rk/test_tableau.cpp.
//
// Butcher tableau (stages 1-based in the comments, 0-based in the arrays):
//   c = (0, 1/6, 4/15, 2/3, 4/5, 1, 0, 1)
//   b    (5th order, propagated) = (31/384, 0, 1125/2816, 9/32, 125/768, 5/66, 0, 0)
//   bhat (6th order, error only) = (7/1408, 0, 1125/2816, 9/32, 125/768, 0, 5/66, 5/66)
//   bhat - b = 5/66 (-1, 0, 0, 0, 0, -1, 1, 1):  the estimate of the local
//   error of the propagated (5th-order) solution is
//       err = (5/66) h (k7 + k8 - k1 - k6).
//
// Properties used by the integrator (rkf_integrator.hpp):
//   - not FSAL: the last row of a differs from b, so f(x_{n+1}) is a new
//     evaluation (it is stage 1 of the next step, computed once);
//   - b7 = b8 = 0: stages 7 and 8 serve only the error estimate, so a step
//     whose size is already accepted (a G-stop cut) needs stages 2-6 only;
//   - c7 = 0: stage 7 is evaluated at the step's start time.
#pragma once

namespace taylorc::rk {

struct Fraction {
  long long num = 0;
  long long den = 1;
};

template <class T>
constexpr T value_of(Fraction f) {
  return T(f.num) / T(f.den);
}

struct Rkf56 {
  static constexpr int stages = 8;
  static constexpr int order = 5;            // of the propagated solution (b)
  static constexpr int estimator_order = 6;  // of the embedded solution (bhat)

  static constexpr Fraction c[stages] = {{0, 1}, {1, 6}, {4, 15}, {2, 3}, {4, 5}, {1, 1}, {0, 1}, {1, 1}};

  // a[i][j], j < i (strictly lower triangular; the rest is zero).
  static constexpr Fraction a[stages][stages] = {
      {},
      {{1, 6}},
      {{4, 75}, {16, 75}},
      {{5, 6}, {-8, 3}, {5, 2}},
      {{-8, 5}, {144, 25}, {-4, 1}, {16, 25}},
      {{361, 320}, {-18, 5}, {407, 128}, {-11, 80}, {55, 128}},
      {{-11, 640}, {0, 1}, {11, 256}, {-11, 160}, {11, 256}, {0, 1}},
      {{93, 640}, {-18, 5}, {803, 256}, {-11, 160}, {99, 256}, {0, 1}, {1, 1}},
  };

  static constexpr Fraction b[stages] = {{31, 384}, {0, 1}, {1125, 2816}, {9, 32}, {125, 768}, {5, 66}, {0, 1}, {0, 1}};
  static constexpr Fraction bhat[stages] = {{7, 1408},  {0, 1}, {1125, 2816}, {9, 32},
                                            {125, 768}, {0, 1}, {5, 66},      {5, 66}};
};

}  // namespace taylorc::rk
