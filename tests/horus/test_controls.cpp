// The control profiles: alpha_G(E) and |sigma_G|(E) as runtime tables of the
// specific energy E, built as pchip interpolants (runtime/tables) through the
// model's default nodes, against an independent pchip written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/horus/horus_eval.hpp"

namespace taylorc::horus_test {
namespace {

// MATLAB pchip (Fritsch-Carlson / Brodlie slopes, shape-preserving ends).
double pchip_eval(const std::vector<double>& x, const std::vector<double>& y, double t) {
  const std::size_t n = x.size();
  if (t <= x.front()) return y.front();
  if (t >= x.back()) return y.back();
  std::vector<double> h(n - 1), del(n - 1), d(n);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    del[k] = (y[k + 1] - y[k]) / h[k];
  }
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (del[k - 1] * del[k] <= 0) {
      d[k] = 0;
    } else {
      const double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
      d[k] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
    }
  }
  const auto end = [](double h0, double h1, double d0, double d1) {
    double s = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (s * d0 <= 0) s = 0;
    else if (d0 * d1 < 0 && std::abs(s) > 3 * std::abs(d0)) s = 3 * d0;
    return s;
  };
  d[0] = end(h[0], h[1], del[0], del[1]);
  d[n - 1] = end(h[n - 2], h[n - 3], del[n - 2], del[n - 3]);
  std::size_t k = 0;
  while (t >= x[k + 1]) ++k;
  const double s = (t - x[k]) / h[k];
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s), h01 = s * s * (3 - 2 * s),
               h11 = s * s * (s - 1);
  return h00 * y[k] + h10 * h[k] * d[k] + h01 * y[k + 1] + h11 * h[k] * d[k + 1];
}

class Controls : public ::testing::Test {
 protected:
  Controls() : ev("horus.ode") {
    E = ev.param_array("E_nodes");
    alpha = ev.param_array("alpha_nodes");
    sigma = ev.param_array("sigma_nodes");
    // The nodes are listed from entry to the TAEM interface (E decreasing);
    // the table builders want increasing knots.
    std::reverse(E.begin(), E.end());
    std::reverse(alpha.begin(), alpha.end());
    std::reverse(sigma.begin(), sigma.end());
    ev.set_table("alpha_profile", tables::pchip_table(vec(E), vec(alpha)));
    ev.set_table("sigma_profile", tables::pchip_table(vec(E), vec(sigma)));
  }
  static Eigen::VectorXd vec(const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  // A state of specific energy e.
  void at_energy(double e) {
    const double H = std::min(40000.0, 0.4 * e / kG0);
    State x = State::at_altitude(H, -70 * kDeg, -5 * kDeg, 1000, -0.01, 1.0);
    ev.evaluate(x);
    const double h_model = ev.output("H");
    x.V = std::sqrt(2 * (e - kG0 * h_model));
    ev.evaluate(x);
    ASSERT_NEAR(ev.output("E"), e, 1e-8 * e);
  }
  Evaluator ev;
  std::vector<double> E, alpha, sigma;
};

TEST_F(Controls, NodesAreThoseOfTheSpec) {
  const std::vector<double> want = {5.219e5, 1.20e7, 2.20e7, 2.70e7, 2.86e7, 2.884e7};
  EXPECT_EQ(E, want);
  for (double a : alpha) EXPECT_TRUE(a >= 15 * kDeg && a <= 40 * kDeg);
  for (double s : sigma) EXPECT_TRUE(s >= 0 && s <= 90 * kDeg);
  // The tables switch on E: every node is a G-stop.
  for (const auto& t : ev.info().tables) EXPECT_EQ(t.arg_var, ev.output_var("E"));
}

TEST_F(Controls, NodeValuesReproducedAtTheNodes) {
  for (std::size_t i = 0; i < E.size(); ++i) {
    at_energy(E[i]);
    EXPECT_NEAR(ev.output("alpha"), alpha[i], 1e-6 * kDeg) << i;
    EXPECT_NEAR(ev.output("sigma"), sigma[i], 1e-6 * kDeg) << i;
  }
}

TEST_F(Controls, EqualsAnIndependentPchipAndHoldsTheEndValues) {
  std::vector<double> probes = {1e5, 4e5, 5.219e5, 2.9e7, 3.0e7};
  for (std::size_t k = 0; k + 1 < E.size(); ++k)
    for (double f : {0.1, 0.37, 0.5, 0.81, 0.99}) probes.push_back(E[k] + f * (E[k + 1] - E[k]));
  for (double e : probes) {
    at_energy(e);
    EXPECT_NEAR(ev.output("alpha"), pchip_eval(E, alpha, ev.output("E")), 1e-12) << e;
    EXPECT_NEAR(ev.output("sigma"), pchip_eval(E, sigma, ev.output("E")), 1e-12) << e;
  }
  // Entry energy 2.884015e7 is just above E_1: the end node value holds.
  at_energy(2.884015e7);
  EXPECT_NEAR(ev.output("alpha"), alpha.back(), 1e-15);
  at_energy(3e5);
  EXPECT_NEAR(ev.output("sigma"), sigma.front(), 1e-15);
}

TEST_F(Controls, MonotoneBetweenMonotoneNodes) {
  for (const auto* y : {&alpha, &sigma})
    for (std::size_t k = 0; k + 1 < E.size(); ++k) {
      const double lo = std::min((*y)[k], (*y)[k + 1]), hi = std::max((*y)[k], (*y)[k + 1]);
      const double sign = (*y)[k + 1] >= (*y)[k] ? 1 : -1;
      double prev = (*y)[k];
      for (int j = 1; j <= 20; ++j) {
        at_energy(E[k] + j / 20.0 * (E[k + 1] - E[k]));
        const double v = y == &alpha ? ev.output("alpha") : ev.output("sigma");
        EXPECT_GE(v, lo - 1e-12);
        EXPECT_LE(v, hi + 1e-12);
        EXPECT_GE(sign * (v - prev), -1e-12) << k << " " << j;
        prev = v;
      }
    }
}

}  // namespace
}  // namespace taylorc::horus_test
