// The decomposition's structure: CSE, specialisations, pairs, dead nodes,
// and the verifier.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "compiler/check/load.hpp"
#include "compiler/decompose/decomposition.hpp"

namespace taylorc {
namespace {

Decomposition dynamics(const std::string& text) { return decompose(load_model_string(text, "test.ode")).dynamics; }

int count(const Decomposition& d, AuxOp op) {
  return static_cast<int>(std::count_if(d.aux.begin(), d.aux.end(), [&](const AuxVar& a) { return a.op == op; }));
}

// The scalar multiples of rows: MulScalar rows and the scaled terms of
// LinComb rows (a multiple used only in a sum is a term of it).
std::vector<Scalar> scalar_multiples(const Decomposition& d) {
  std::vector<Scalar> out;
  for (const AuxVar& a : d.aux) {
    if (a.op == AuxOp::MulScalar) out.push_back(a.scalar);
    for (const LinTerm& t : a.terms)
      if (t.scaled) out.push_back(t.scalar);
  }
  return out;
}

TEST(Decomposition, RepeatedSubexpressionIsOneVariable) {
  const auto d = dynamics(
      "model cse\nstate x = 1\nstate y = 2\n"
      "der x = sin(x + y) * (x + y)\n"
      "der y = (y + x) / sin(x + y) + exp(x + y)\n");
  // x + y and y + x are one node; the other Add sums the two terms of y.
  EXPECT_EQ(count(d, AuxOp::Add), 2) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Sin), 1) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Exp), 1);
  // Exactly: add, sin, cos, mul, div, exp, add(div, exp).
  EXPECT_EQ(d.aux.size(), 7u) << to_string(d);
}

TEST(Decomposition, LetsSharedNotCopied) {
  const auto d = dynamics(
      "model lets\nstate x = 1\nlet r = sqrt(x^2 + 1)\nlet r3 = r^3\n"
      "der x = r3 + r + 1 / r3\n");
  EXPECT_EQ(count(d, AuxOp::Sqrt), 1) << to_string(d);
  // x^2 only: r^3 = r^2 * r and r^2 = sqrt(x^2 + 1)^2 is x^2 + 1 itself.
  EXPECT_EQ(count(d, AuxOp::Square), 1) << to_string(d);
}

TEST(Decomposition, DivisionByAnOddPowerOfARootIsAPower) {
  // Kepler's x / r^3 with r = sqrt(x^2 + y^2) is x (x^2 + y^2)^-1.5, and
  // r^-3 is the same row: one Pow, no root, no division.
  const auto d = dynamics(
      "model kepler\nstate x = 1\nstate y = 0.5\nlet r = sqrt(x^2 + y^2)\n"
      "der x = -x / r^3\nder y = y * r^-3 + 2 / r^5\n");
  EXPECT_EQ(count(d, AuxOp::Pow), 2) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Sqrt), 0) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Div) + count(d, AuxOp::ScalarDiv), 0) << to_string(d);
  std::vector<double> exponents;
  for (const AuxVar& a : d.aux)
    if (a.op == AuxOp::Pow) exponents.push_back(a.exponent);
  std::sort(exponents.begin(), exponents.end());
  EXPECT_EQ(exponents, (std::vector<double>{-2.5, -1.5})) << to_string(d);
  // A root used as such stays; a power not divided by stays a product.
  const auto q = dynamics("model root\nstate x = 1\nlet r = sqrt(x^2 + 1)\nder x = r^3 + r\n");
  EXPECT_EQ(count(q, AuxOp::Pow), 0) << to_string(q);
  EXPECT_EQ(count(q, AuxOp::Sqrt), 1) << to_string(q);
}

TEST(Decomposition, ProductsReadTheirLatestOperandLast) {
  // The convolution's last term is a_k b_0: the operand computed after more
  // recurrence rows is a. Kepler: (x^2 + y^2)^-1.5 first, -x second.
  const auto d = dynamics(
      "model kepler\nstate x = 1\nstate y = 0.5\nstate vx = 0\nstate vy = 1\n"
      "let r = sqrt(x^2 + y^2)\nder x = vx\nder y = vy\nder vx = -x / r^3\nder vy = -y / r^3\n");
  int products = 0;
  for (const AuxVar& a : d.aux) {
    if (a.op != AuxOp::Mul) continue;
    ++products;
    EXPECT_EQ(d.var(a.args[0]).op, AuxOp::Pow) << to_string(d);
  }
  EXPECT_EQ(products, 2) << to_string(d);
}

TEST(Decomposition, ProductsShareTheirCommonPairs) {
  // As HORUS's V sin(chi) cos(gamma), V cos(chi) cos(gamma), V cos(gamma):
  // V cos(gamma) once, then one product each (left to right: two each).
  const auto d = dynamics(
      "model pairs\nparam p = 2\nstate v = 1\nstate g = 0.1\nstate c = 0.2\n"
      "der v = v * sin(c) * cos(g)\nder g = v * cos(c) * cos(g) * p\nder c = v * cos(g) / (1 + c)\n");
  EXPECT_EQ(count(d, AuxOp::Mul), 3) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::MulScalar), 1) << to_string(d);
  // A repeated factor stays a square: x * y * x * y * x -> (x^2 y^2) x, two squares.
  const auto q = dynamics("model powers\nstate x = 1\nstate y = 2\nder x = x * y * x * y * x\nder y = x\n");
  EXPECT_EQ(count(q, AuxOp::Square), 2) << to_string(q);
  EXPECT_EQ(count(q, AuxOp::Mul), 2) << to_string(q);
}

TEST(Decomposition, ReciprocalsShared) {
  // Gravity's mu / r^2 and (R / r)^2, and a / r, use one 1 / r and one square.
  const auto d = dynamics(
      "model grav\nstate r = 2\nstate v = 1\n"
      "der r = v / r\nder v = 4 / r^2 + (3 / r)^2 * v\n");
  EXPECT_EQ(count(d, AuxOp::ScalarDiv), 1) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Div), 0) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Square), 1) << to_string(d);
}

TEST(Decomposition, SpecialisedOperations) {
  const auto d = dynamics(
      "model spec\nparam p = 2\nstate x = 1\n"
      "der x = x / 4 + x^2 + x / p + 3 - x + 2 / x + x^1.5 + x^0.5 + x^-1 + x / 3\n");
  EXPECT_EQ(count(d, AuxOp::Div), 0) << to_string(d);
  // x / 4 -> 0.25 * x, x / 3 -> (1/3) * x (terms of the sum's LinComb row)
  const auto multiples = scalar_multiples(d);
  bool quarter = std::any_of(multiples.begin(), multiples.end(), [](const Scalar& s) {
    return s.kind == Scalar::Kind::Const && !s.reciprocal && s.value == 0.25;
  });
  EXPECT_TRUE(quarter) << to_string(d);
  bool third =
      std::any_of(multiples.begin(), multiples.end(), [](const Scalar& s) { return s.reciprocal && s.value == 3.0; });
  EXPECT_TRUE(third) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::LinComb), 1) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Square), 1);
  EXPECT_EQ(count(d, AuxOp::DivScalar), 1);  // x / p, p a runtime parameter
  EXPECT_EQ(count(d, AuxOp::ScalarDiv), 2);  // 2 / x and x^-1 = 1 / x differ in the scalar
  EXPECT_EQ(count(d, AuxOp::Pow), 1);        // x^1.5
  EXPECT_EQ(count(d, AuxOp::Sqrt), 1);       // x^0.5
}

TEST(Decomposition, SinAndCosArePaired) {
  const auto d = dynamics("model pair\nstate x = 1\nder x = cos(x) + cosh(x)\n");
  EXPECT_EQ(count(d, AuxOp::Sin), 1);
  EXPECT_EQ(count(d, AuxOp::Cos), 1);
  EXPECT_EQ(count(d, AuxOp::Sinh), 1);
  EXPECT_EQ(count(d, AuxOp::Cosh), 1);
  for (int v = d.n_states; v < d.n_vars(); ++v) {
    if (d.var(v).op == AuxOp::Sin) {
      EXPECT_EQ(d.var(v).partner, v + 1);
      EXPECT_EQ(d.var(v + 1).op, AuxOp::Cos);
    }
  }
}

TEST(Decomposition, RowsAHandDerivationWouldNotWrite) {
  const auto d = dynamics(
      "model lean\nparam p = 2\nstate x = 0.5\n"
      "der x = atan2(sin(3 * x), cos(3 * x)) + sin(acos(0.5 * x)) * cos(acos(0.5 * x)) + x * sin(p) + x * p\n");
  // atan2(sin u, cos u): u wrapped, no pair, no atan2 recurrence.
  EXPECT_EQ(count(d, AuxOp::AngleWrap), 1) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Atan2), 0) << to_string(d);
  // sin and cos of acos(y): sqrt(1 - y^2) and y, the rows acos's recurrence
  // reads; acos itself is then dead. The only pair left is sin(p), cos(p).
  EXPECT_EQ(count(d, AuxOp::Acos), 0) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Sqrt), 1) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Sin), 1) << to_string(d);
  // x * sin(p): sin(p) is constant over a step, one term per order; x * p is a scalar product.
  EXPECT_EQ(count(d, AuxOp::Scale), 1) << to_string(d);
  // 3 * x, 0.5 * x (rows: sin's and acos's operands), p * x (a term of the sum)
  EXPECT_EQ(count(d, AuxOp::MulScalar), 2) << to_string(d);
  EXPECT_EQ(scalar_multiples(d).size(), 3u) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Mul), 1) << to_string(d);  // sqrt(1 - y^2) * y
  for (const AuxVar& a : d.aux)
    if (a.op == AuxOp::Scale) {
      EXPECT_EQ(a.args[0], 0);  // the series operand first, the constant row second
      EXPECT_EQ(d.var(a.args[1]).op, AuxOp::Sin);
    }
}

TEST(Decomposition, DeadNodesRemoved) {
  const auto d = dynamics("model dead\nstate x = 1\nlet unused = exp(x) + log(x)\nder x = -x\n");
  EXPECT_EQ(d.aux.size(), 1u) << to_string(d);
  EXPECT_EQ(d.aux[0].op, AuxOp::Neg);
}

TEST(Decomposition, Example13MatchesThePaper) {
  // x' = (x^2 + 1) / cos x: f1 = x^2 + 1, f2 = cos x with f3 = sin x, x' = f1 / f2.
  const auto d = dynamics("model ex13\nstate x = 0.1\nder x = (x^2 + 1) / cos(x)\n");
  ASSERT_EQ(d.aux.size(), 5u) << to_string(d);
  EXPECT_EQ(count(d, AuxOp::Square), 1);
  EXPECT_EQ(count(d, AuxOp::AddScalar), 1);
  EXPECT_EQ(count(d, AuxOp::Sin), 1);
  EXPECT_EQ(count(d, AuxOp::Cos), 1);
  EXPECT_EQ(d.var(d.der_var[0]).op, AuxOp::Div);
}

TEST(Decomposition, ConstantDerivativeGetsARow) {
  const auto d = dynamics("model c\nparam p = 3\nstate x = 0\nstate y = 0\nder x = 2\nder y = p\n");
  EXPECT_EQ(d.var(d.der_var[0]).op, AuxOp::FromScalar);
  EXPECT_EQ(d.var(d.der_var[1]).scalar.kind, Scalar::Kind::Param);
}

TEST(Decomposition, VerifierRejectsBrokenInvariants) {
  auto d = dynamics("model v\nstate x = 1\nder x = sin(x) * x\n");
  EXPECT_NO_THROW(verify(d));
  auto forward = d;
  forward.aux.back().args[0] = forward.n_vars() - 1;  // uses itself
  EXPECT_THROW(verify(forward), std::logic_error);
  auto unpaired = d;
  for (auto& a : unpaired.aux)
    if (a.op == AuxOp::Sin) a.partner = -1;
  EXPECT_THROW(verify(unpaired), std::logic_error);
  auto bad_root = d;
  bad_root.der_var[0] = 99;
  EXPECT_THROW(verify(bad_root), std::logic_error);
}

TEST(Decomposition, PrintsOneLinePerVariable) {
  const auto d = dynamics("model p\nstate x = 1\nder x = sqrt(x^2 + 1)\n");
  const std::string s = to_string(d);
  EXPECT_NE(s.find("u1 = x^2"), std::string::npos) << s;
  EXPECT_NE(s.find("u2 = u1 + 1"), std::string::npos) << s;
  EXPECT_NE(s.find("u3 = sqrt(u2)"), std::string::npos) << s;
  EXPECT_NE(s.find("x' = u3"), std::string::npos) << s;
}

}  // namespace
}  // namespace taylorc

namespace taylorc {
namespace {

TEST(Decomposition, SwitchingFunctionsAndActions) {
  const auto lowered = decompose(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/ball.ode"));
  const Decomposition& d = lowered.dynamics;
  // Events: bounce on h (row 0), apex on v (row 1), timeout on t - 30.
  ASSERT_EQ(d.event_var.size(), 3u);
  EXPECT_EQ(d.event_var[0], 0);
  EXPECT_EQ(d.event_var[1], 1);
  EXPECT_EQ(d.var(d.event_var[2]).op, AuxOp::SubScalar);
  // The piecewise drag and the wind table both switch on h.
  EXPECT_EQ(d.piecewise_arg_var, std::vector<int>{0});
  EXPECT_EQ(d.table_arg_var, std::vector<int>{0});
  // bounce: v = -c * v, phase = phase + 1 -> two assignment values.
  EXPECT_EQ(lowered.actions.output_var.size(), 2u);
  EXPECT_EQ(lowered.actions.n_states, 2);
}

TEST(Decomposition, TableUsedWithTwoArgumentsIsAnError) {
  try {
    (void)decompose(load_model_string("model t2\ntable s(x)\nstate x = 1\nder x = s(x) + s(2 * x)\n", "t2.ode"));
    FAIL() << "expected a CompileError";
  } catch (const CompileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("t2.ode:4:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("table 's' is used with a different argument"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace taylorc

namespace taylorc {
namespace {

const AuxVar* row_with_text(const Decomposition& d, const std::string& text) {
  for (const auto& a : d.aux)
    if (a.text == text) return &a;
  return nullptr;
}

TEST(Decomposition, RowsOfOneBranchAreGuarded) {
  const auto d = dynamics(
      "model g\nstate x = 1\n"
      "let shared = exp(x)\n"
      "let p = piecewise(x) {\n  < 1 : sin(x) * 3\n  < 2 : shared + x^2\n  else : shared * 2\n}\n"
      "der x = p + x^2\n");
  // sin(x) (and its cos partner) feed only branch 0.
  const AuxVar* s = row_with_text(d, "sin(x)");
  ASSERT_NE(s, nullptr) << to_string(d);
  EXPECT_EQ(s->guard, 0);
  EXPECT_EQ(s->guard_branch, 0);
  EXPECT_EQ(row_with_text(d, "cos(x)")->guard_branch, 0);
  // exp(x) feeds branches 1 and 2: always computed; x^2 also feeds der x.
  EXPECT_EQ(row_with_text(d, "exp(x)")->guard, -1) << to_string(d);
  EXPECT_EQ(row_with_text(d, "x^2")->guard, -1);
  // The Select itself and what uses it are unconditional.
  for (const auto& a : d.aux) {
    if (a.op == AuxOp::Select) {
      EXPECT_EQ(a.guard, -1);
    }
  }
}

}  // namespace
}  // namespace taylorc
