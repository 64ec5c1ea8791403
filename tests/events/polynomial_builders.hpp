// Test polynomials with known roots or known functions.
#pragma once

#include <cmath>
#include <initializer_list>
#include <vector>

namespace taylorc::events::testing {

// Coefficients (lowest order first) of scale * prod_i (s - r_i).
template <class T = double>
std::vector<T> from_roots(std::initializer_list<T> roots, T scale = T(1)) {
  std::vector<T> c{scale};
  for (T r : roots) {
    std::vector<T> next(c.size() + 1, T(0));
    for (std::size_t k = 0; k < c.size(); ++k) {
      next[k + 1] += c[k];
      next[k] -= r * c[k];
    }
    c = next;
  }
  return c;
}

// Taylor polynomial of sin(omega s + phase) up to order K.
inline std::vector<double> sin_series(double omega, double phase, int K) {
  std::vector<double> c(K + 1);
  double factor = 1;  // omega^k / k!
  for (int k = 0; k <= K; ++k) {
    // k-th derivative of sin(x) is sin(x + k pi/2)
    c[k] = factor * std::sin(phase + k * M_PI / 2);
    factor *= omega / (k + 1);
  }
  return c;
}

// Taylor polynomial of a e^(b s) + c up to order K.
inline std::vector<double> exp_series(double a, double b, double c0, int K) {
  std::vector<double> c(K + 1);
  double term = a;
  for (int k = 0; k <= K; ++k) {
    c[k] = term;
    term *= b / (k + 1);
  }
  c[0] += c0;
  return c;
}

}  // namespace taylorc::events::testing
