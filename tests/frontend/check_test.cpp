// The checker: resolution, folding, precedence, lets, params.
#include <gtest/gtest.h>

#include <numbers>

#include "compiler/check/load.hpp"
#include "tests/frontend/expr_text.hpp"

namespace taylorc {
namespace {

using Kind = model::Expr::Kind;
using test::expr_text;

model::Model load(const std::string& body) { return load_model_string("model m\n" + body); }

// The right-hand side of the first state, as text.
std::string der_text(const std::string& body) {
  const auto m = load("state x = 1\n" + body);
  return expr_text(m, m.states.at(0).der);
}

const char* kKepler = R"(# Kepler problem (comments start with #)
model kepler
const mu = 1.0
param e = 0.5                      # runtime parameter with default
param w[3] = [1.0, 2.0, 3.0]       # runtime array parameter, indexed w[0]
state x = 1 - e
state y = 0
state vx = 0
state vy = sqrt((1 + e) / (1 - e))
let r = sqrt(x^2 + y^2)
der x = vx
der y = vy
der vx = -mu * x / r^3
der vy = -mu * y / r^3
output energy = (vx^2 + vy^2) / 2 - mu / r
)";

TEST(Check, Kepler) {
  const auto m = load_model_string(kKepler, "kepler.ode");
  EXPECT_EQ(m.name, "kepler");
  ASSERT_EQ(m.states.size(), 4u);
  EXPECT_EQ(m.states[0].name, "x");
  EXPECT_EQ(expr_text(m, m.states[0].initial), "(sub 1 p0)");
  EXPECT_EQ(expr_text(m, m.states[1].initial), "0");
  EXPECT_EQ(expr_text(m, m.states[3].initial), "(sqrt (div (add 1 p0) (sub 1 p0)))");
  EXPECT_EQ(expr_text(m, m.states[0].der), "vx");
  EXPECT_EQ(expr_text(m, m.states[2].der), "(div (mul -1 x) (pow (sqrt (add (pow x 2) (pow y 2))) 3))");
  ASSERT_EQ(m.outputs.size(), 1u);
  EXPECT_EQ(m.outputs[0].name, "energy");
  EXPECT_EQ(expr_text(m, m.outputs[0].expr),
            "(sub (div (add (pow vx 2) (pow vy 2)) 2) (div 1 (sqrt (add (pow x 2) (pow y 2)))))");
  EXPECT_TRUE(m.events.empty());
  EXPECT_TRUE(m.piecewise.empty());
}

TEST(Check, LetsAreSharedNotCopied) {
  const auto m = load_model_string(kKepler);
  // r = sqrt(x^2 + y^2) is used by both accelerations and the energy.
  const auto& r_in_vx = m.states[2].der->args[1]->args[0];
  const auto& r_in_vy = m.states[3].der->args[1]->args[0];
  const auto& r_in_energy = m.outputs[0].expr->args[1]->args[1];
  EXPECT_EQ(r_in_vx.get(), r_in_vy.get());
  EXPECT_EQ(r_in_vx.get(), r_in_energy.get());
  EXPECT_EQ(r_in_vx->func, model::Func::Sqrt);
}

TEST(Check, ArrayParamsAreFlattened) {
  const auto m = load_model_string(kKepler);
  ASSERT_EQ(m.params.size(), 2u);
  EXPECT_EQ(m.params[0].offset, 0);
  EXPECT_EQ(m.params[0].size, 1);
  EXPECT_FALSE(m.params[0].is_array);
  EXPECT_EQ(m.params[1].offset, 1);
  EXPECT_EQ(m.params[1].size, 3);
  EXPECT_TRUE(m.params[1].is_array);
  EXPECT_EQ(m.n_params(), 4);
  EXPECT_EQ(m.default_params(), (std::vector<double>{0.5, 1.0, 2.0, 3.0}));
}

TEST(Check, ArrayElementsAreParamsAtTheirOffset) {
  const auto m = load(
      "param a = 1\nparam w[3] = [4, 5, 6]\nparam b = 2\nstate x = w[2]\n"
      "der x = w[0] + w[1] * b");
  EXPECT_EQ(m.params[2].offset, 4);
  EXPECT_EQ(expr_text(m, m.states[0].initial), "p3");
  EXPECT_EQ(expr_text(m, m.states[0].der), "(add p1 (mul p2 p4))");
}

TEST(Check, IndexMayBeAConstantExpression) {
  EXPECT_EQ(der_text("const n = 1\nparam w[3] = [1, 2, 3]\nder x = w[n + 1]"), "p2");
}

TEST(Check, Precedence) {
  EXPECT_EQ(der_text("der x = -x^2"), "(neg (pow x 2))");
  EXPECT_EQ(der_text("der x = 2^3^2 * x"), "(mul 512 x)");
  EXPECT_EQ(der_text("state a = 1 state b = 1 state c = 1 der a = 0 der b = 0 der c = 0\n"
                     "der x = a - b - c"),
            "(sub (sub a b) c)");
  EXPECT_EQ(der_text("state a = 1 state b = 1 state c = 1 der a = 0 der b = 0 der c = 0\n"
                     "der x = a / b / c"),
            "(div (div a b) c)");
  EXPECT_EQ(der_text("der x = 1 + 2 * x"), "(add 1 (mul 2 x))");
  EXPECT_EQ(der_text("der x = (1 + 2) * x"), "(mul 3 x)");
  EXPECT_EQ(der_text("der x = -2 * x"), "(mul -2 x)");
  EXPECT_EQ(der_text("der x = - -x"), "x");
  EXPECT_EQ(der_text("der x = +x"), "x");
  EXPECT_EQ(der_text("der x = x^-1"), "(pow x -1)");
  EXPECT_EQ(der_text("der x = x^-2^2"), "(pow x -4)");  // x^(-(2^2))
  EXPECT_EQ(der_text("der x = (-x)^2"), "(pow (neg x) 2)");
  EXPECT_EQ(der_text("der x = x - -x"), "(sub x (neg x))");
  EXPECT_EQ(der_text("der x = x * x^0.5"), "(mul x (pow x 0.5))");
}

TEST(Check, ConstantsFold) {
  const auto m = load("const c = 2 * pi\nstate x = c\nder x = sin(pi / 2) * x + atan2(1, 1) + c");
  EXPECT_EQ(m.states[0].initial->kind, Kind::Const);
  EXPECT_DOUBLE_EQ(m.states[0].initial->value, 2 * std::numbers::pi);
  const auto& der = m.states[0].der;
  ASSERT_EQ(der->kind, Kind::Call);
  EXPECT_EQ(der->func, model::Func::Add);
  EXPECT_EQ(expr_text(m, der->args[0]), "(add (mul 1 x) 0.7853981633974483)");
  EXPECT_DOUBLE_EQ(der->args[1]->value, 2 * std::numbers::pi);
}

TEST(Check, NumberFormats) {
  EXPECT_EQ(der_text("der x = 1 + 1.5 + .5 + 1e-3 + 2.5E+10 + 0 * x"), "(add 25000000003.001 (mul 0 x))");
}

TEST(Check, LetsMayBeUsedBeforeTheyAreDefined) {
  const auto m = load("der x = -a\nlet a = b * x\nstate x = 1\nlet b = c + 1\nconst c = 2");
  EXPECT_EQ(expr_text(m, m.states[0].der), "(neg (mul 3 x))");
}

TEST(Check, ConstantLetsFoldAndMayBeUsedInConsts) {
  const auto m = load("state x = 1\nlet two = 1 + 1\nconst four = two * 2\nder x = four * x");
  EXPECT_EQ(expr_text(m, m.states[0].der), "(mul 4 x)");
}

TEST(Check, KindOfEveryNode) {
  const auto m = load(
      "state x = 1\nparam p = 1\nparam w[2] = [1, 2]\nmode q = 3\ntable tb(s)\n"
      "der x = t + x + p + w[1] + q + tb(x) + sin(x) + x^3 + 7 +"
      " piecewise(x) { < 0 : 1 else : 2 }");
  // ((((((((( t + x) + p) + w1) + q) + tb(x)) + sin x) + x^3) + 7) + pw0)
  std::vector<model::ExprPtr> terms;
  model::ExprPtr e = m.states[0].der;
  while (e->kind == Kind::Call && e->func == model::Func::Add && terms.size() < 9) {
    terms.insert(terms.begin(), e->args[1]);
    e = e->args[0];
  }
  terms.insert(terms.begin(), e);
  ASSERT_EQ(terms.size(), 10u);
  const Kind kinds[] = {Kind::Time,  Kind::State, Kind::Param, Kind::Param, Kind::Mode,
                        Kind::Table, Kind::Call,  Kind::Call,  Kind::Const, Kind::Piecewise};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(terms[i]->kind, kinds[i]) << i;
  EXPECT_EQ(terms[3]->index, 2);  // w[1]: offset 1 + 1
  EXPECT_EQ(terms[5]->index, 0);
  EXPECT_EQ(terms[5]->args.at(0)->kind, Kind::State);
  EXPECT_EQ(terms[6]->func, model::Func::Sin);
  EXPECT_EQ(terms[7]->func, model::Func::Pow);
  EXPECT_EQ(terms[7]->value, 3.0);
  EXPECT_EQ(terms[9]->index, 0);
}

TEST(Check, LocationsPointAtTheSource) {
  const auto m = load_model_string("model m\nstate x = 1\nder x = 2 * x", "f.ode");
  const auto& der = m.states[0].der;
  ASSERT_TRUE(der->loc.file);
  EXPECT_EQ(der->loc.file->path(), "f.ode");
  EXPECT_EQ(der->loc.file->line_col(der->loc.offset).line, 3);
  EXPECT_EQ(der->loc.file->line_col(der->loc.offset).col, 11);  // the '*'
  EXPECT_EQ(der->args[1]->loc.file->line_col(der->args[1]->loc.offset).col, 13);
  EXPECT_EQ(m.states[0].loc.file->line_col(m.states[0].loc.offset).line, 2);
}

TEST(Check, InitialValuesStayUnevaluated) {
  const auto m = load("state x = 1\nparam e = 0.5\nconst k = 2\nstate y = k * e + 1\nder y = 0\nder x = 0");
  EXPECT_EQ(expr_text(m, m.states[1].initial), "(add (mul 2 p0) 1)");
}

TEST(Check, ParamDefaultsAreConstantExpressions) {
  const auto m = load("state x = 1\nconst g0 = 9.8\nparam g = g0 * 2\nparam w[2] = [g0, -1]\nder x = g");
  EXPECT_EQ(m.default_params(), (std::vector<double>{19.6, 9.8, -1.0}));
}

TEST(Check, OutputsMayBeUsedLikeLets) {
  const auto m = load("state x = 1\noutput speed = 2 * x\nder x = -speed\nevent e: speed - 1 -> stop");
  EXPECT_EQ(m.states[0].der->args[0].get(), m.outputs[0].expr.get());
  EXPECT_EQ(m.events[0].function->args[0].get(), m.outputs[0].expr.get());
}

TEST(Check, DeepLetChainsDoNotRecurse) {
  // 20000 lets, each the previous one plus nothing: a chain of shared nodes.
  std::string body = "state x = 1\nlet l0 = x\n";
  for (int i = 1; i < 20000; ++i) body += "let l" + std::to_string(i) + " = l" + std::to_string(i - 1) + "\n";
  body += "der x = -l19999";
  const auto m = load(body);
  EXPECT_EQ(expr_text(m, m.states[0].der), "(neg x)");
}

}  // namespace
}  // namespace taylorc
