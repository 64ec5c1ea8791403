// Step-size controllers against the formulas of step_control.hpp, computed
// here independently with std::pow on hand-made coefficient tapes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "runtime/integrator/step_control.hpp"

namespace taylorc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Two states, order 5: rows of 6 coefficients.
struct Tape {
  static constexpr int kOrder = 5;
  std::vector<double> c = std::vector<double>(2 * (kOrder + 1), 0.0);
  double& at(int i, int k) { return c[i * (kOrder + 1) + k]; }
};

Tape example_tape() {
  Tape t;
  t.at(0, 0) = 2.0;   // x_0 = 2: relative tolerance dominates for state 0
  t.at(1, 0) = 1e-3;  // small: absolute tolerance dominates for state 1
  for (int k = 1; k <= Tape::kOrder; ++k) {
    t.at(0, k) = std::pow(0.5, k);
    t.at(1, k) = -std::pow(0.8, k);
  }
  return t;
}

TEST(AutomaticOrder, JorbaZouFormula) {
  EXPECT_EQ(automatic_order(1e-15), 19);                  // ceil(34.54/2 + 1) = ceil(18.27)
  EXPECT_EQ(automatic_order(2.220446049250313e-16), 20);  // heyoka's order for double
  EXPECT_EQ(automatic_order(1e-3), 5);
  EXPECT_EQ(automatic_order(1.0), 2);  // clamped
  EXPECT_EQ(automatic_order(1e-18L), 22);
}

TEST(StepController, JorbaZouFixedOrderMatchesFormula) {
  Tape t = example_tape();
  const int K = Tape::kOrder;
  const double abs_tol[2] = {1e-10, 1e-10}, rel_tol[2] = {1e-8, 1e-8};
  const double eps_ref = 1e-10;
  StepController<double> c(StepControl::JorbaZou, K, eps_ref, false);
  const StepEstimate<double> est = c.estimate(t.c.data(), 2, abs_tol, rel_tol);
  ASSERT_TRUE(est.finite);

  const double eps0 = std::max(1e-8 * 2.0, 1e-10), eps1 = std::max(1e-8 * 1e-3, 1e-10);
  auto norm = [&](int k) { return std::max(std::abs(t.at(0, k)) / eps0, std::abs(t.at(1, k)) / eps1); };
  // h = safety * f * min(rho_{K-1}, rho_K) as in the header: rho_j = (1 / N'_j)^(1/j) with N'_j = N_j * eps_ref.
  auto rho = [&](int k) { return std::pow(1.0 / (norm(k) * eps_ref), 1.0 / k); };
  const double f = std::pow(eps_ref, 1.0 / (K - 1));
  const double safety = std::exp(-0.7 / (K - 1));
  const double expected = safety * f * std::min(rho(K - 1), rho(K));
  EXPECT_NEAR(est.h, expected, 1e-13 * expected);
}

TEST(StepController, JorbaZouAutomaticOrderUsesEMinus2) {
  Tape t = example_tape();
  const int K = Tape::kOrder;
  const double tol[2] = {1e-3, 1e-3};
  StepController<double> c(StepControl::JorbaZou, K, 1e-3, true);
  const StepEstimate<double> est = c.estimate(t.c.data(), 2, tol, tol);
  // Scales s_i = eps_i / eps_ref: max(|x_i|, 1) here.
  const double s0 = 2.0, s1 = 1.0;
  auto rho = [&](int k) {
    const double n = std::max(std::abs(t.at(0, k)) / s0, std::abs(t.at(1, k)) / s1);
    return std::pow(1.0 / n, 1.0 / k);
  };
  const double expected = std::exp(-0.7 / (K - 1)) * std::exp(-2.0) * std::min(rho(K - 1), rho(K));
  EXPECT_NEAR(est.h, expected, 1e-13 * expected);
}

TEST(StepController, PaperMatchesEq26And27) {
  Tape t = example_tape();
  const int K = Tape::kOrder;
  const double abs_tol[2] = {1e-10, 1e-12}, rel_tol[2] = {1e-9, 1e-9};
  StepController<double> c(StepControl::Paper, K, 1e-12, false);
  const StepEstimate<double> est = c.estimate(t.c.data(), 2, abs_tol, rel_tol);
  const double eps[2] = {std::max(1e-9 * 2.0, 1e-10), std::max(1e-9 * 1e-3, 1e-12)};
  double h0_arg = kInf;
  for (int i = 0; i < 2; ++i) h0_arg = std::min(h0_arg, eps[i] / std::abs(t.at(i, K - 1)));
  const double h0 = std::pow(h0_arg, 1.0 / (K - 1));
  double arg = kInf;
  for (int i = 0; i < 2; ++i) arg = std::min(arg, eps[i] / (std::abs(t.at(i, K - 1)) + K * std::abs(t.at(i, K)) * h0));
  const double expected = 0.95 * std::exp(std::log(arg) / (K - 1));
  EXPECT_NEAR(est.h, expected, 1e-13 * expected);
}

TEST(StepController, AllZeroHighCoefficientsGiveNoBound) {
  Tape t;  // x' = const: only order 0 and 1
  t.at(0, 0) = 1.0;
  t.at(0, 1) = 3.0;
  const double tol[2] = {1e-15, 1e-15};
  for (StepControl kind : {StepControl::JorbaZou, StepControl::Paper}) {
    StepController<double> c(kind, Tape::kOrder, 1e-15, false);
    const StepEstimate<double> est = c.estimate(t.c.data(), 2, tol, tol);
    EXPECT_TRUE(est.finite);
    EXPECT_EQ(est.h, kInf) << to_string(kind);
  }
}

TEST(StepController, FallsBackToTheOtherOrder) {
  const int K = Tape::kOrder;
  const double tol[2] = {1e-6, 1e-6};
  // Only the order-K coefficient: both controllers use rho_K.
  Tape t;
  t.at(0, K) = 2.0;
  StepController<double> jz(StepControl::JorbaZou, K, 1e-6, false);
  StepController<double> paper(StepControl::Paper, K, 1e-6, false);
  const double h_jz = jz.estimate(t.c.data(), 2, tol, tol).h;
  const double h_paper = paper.estimate(t.c.data(), 2, tol, tol).h;
  const double rho_k = std::pow(1e-6 / 2.0, 1.0 / K);
  EXPECT_NEAR(h_paper, 0.95 * rho_k, 1e-13);
  EXPECT_NEAR(h_jz, std::exp(-0.7 / (K - 1)) * std::pow(1e-6, 1.0 / (K - 1)) * std::pow(1.0 / 2.0, 1.0 / K), 1e-13);
  // Only the order K-1 coefficient: JorbaZou uses rho_{K-1}.
  Tape u;
  u.at(1, K - 1) = 4.0;
  EXPECT_NEAR(jz.estimate(u.c.data(), 2, tol, tol).h, std::exp(-0.7 / (K - 1)) * std::pow(1e-6 / 4.0, 1.0 / (K - 1)),
              1e-13);
}

TEST(StepController, NonFiniteCoefficientsAreReported) {
  const double tol[2] = {1e-10, 1e-10};
  for (double bad : {kInf, -kInf, std::nan("")}) {
    Tape t = example_tape();
    t.at(1, Tape::kOrder) = bad;
    for (StepControl kind : {StepControl::JorbaZou, StepControl::Paper}) {
      StepController<double> c(kind, Tape::kOrder, 1e-10, false);
      EXPECT_FALSE(c.estimate(t.c.data(), 2, tol, tol).finite);
    }
  }
  Tape s = example_tape();
  s.at(0, 0) = std::nan("");  // a non-finite state too
  StepController<double> c(StepControl::JorbaZou, Tape::kOrder, 1e-10, false);
  EXPECT_FALSE(c.estimate(s.c.data(), 2, tol, tol).finite);
}

TEST(StepController, TighterComponentToleranceShortensTheStep) {
  Tape t = example_tape();
  const double loose[2] = {1e-10, 1e-10};
  const double tight_on_0[2] = {1e-14, 1e-10};
  const double tight_on_1[2] = {1e-10, 1e-14};  // state 1 has the larger coefficients
  for (StepControl kind : {StepControl::JorbaZou, StepControl::Paper}) {
    StepController<double> c(kind, Tape::kOrder, 1e-10, false);
    const double h = c.estimate(t.c.data(), 2, loose, loose).h;
    const double h0 = c.estimate(t.c.data(), 2, tight_on_0, tight_on_0).h;
    const double h1 = c.estimate(t.c.data(), 2, tight_on_1, tight_on_1).h;
    EXPECT_LT(h0, h) << to_string(kind);
    EXPECT_LT(h1, h0) << to_string(kind);  // tightening the dominant component costs most
  }
}

}  // namespace
}  // namespace taylorc
