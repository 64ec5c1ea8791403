// The inputs the shipped models do not exercise: piecewise branches, table
// segments, modes, array parameters, time and events, in a model built by
// hand (independent of the front end), checked against the interpreter for
// several values of each runtime input; also the events' assignments.
#include <gtest/gtest.h>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

using model::Expr;
using model::ExprPtr;
using model::Func;

ExprPtr leaf(Expr::Kind kind, int index = -1, double value = 0.0) {
  auto e = std::make_shared<Expr>();
  e->kind = kind;
  e->index = index;
  e->value = value;
  return e;
}
ExprPtr num(double v) { return leaf(Expr::Kind::Const, -1, v); }
ExprPtr call(Func f, std::vector<ExprPtr> args, double exponent = 0.0) {
  auto e = std::make_shared<Expr>();
  e->kind = Expr::Kind::Call;
  e->func = f;
  e->args = std::move(args);
  e->value = exponent;
  return e;
}
ExprPtr add(ExprPtr a, ExprPtr b) { return call(Func::Add, {std::move(a), std::move(b)}); }
ExprPtr mul(ExprPtr a, ExprPtr b) { return call(Func::Mul, {std::move(a), std::move(b)}); }

// der x = piecewise(x) { < 0.5: p sin(x)  else: cos(y) + q[1] } + 0.1 wind(x)
// der y = bank x / (1 + t^2) - q[1] exp(-y) + (2 + x^2)^1.5 + atan2(y, x)
model::Model handwritten() {
  model::Model m;
  m.name = "runtime_inputs";
  const ExprPtr x = leaf(Expr::Kind::State, 0), y = leaf(Expr::Kind::State, 1), t = leaf(Expr::Kind::Time);
  const ExprPtr p = leaf(Expr::Kind::Param, 0), q0 = leaf(Expr::Kind::Param, 1), q1 = leaf(Expr::Kind::Param, 2);
  m.params = {{"p", 1, false, 0, {0.7}, {}}, {"q", 2, true, 1, {0.2, -0.4}, {}}};
  m.modes = {{"bank", -1.0, {}}};
  m.tables = {{"wind", {}}};

  model::Piecewise pw;
  pw.argument = x;
  pw.breakpoints = {0.5};
  pw.branches = {mul(p, call(Func::Sin, {x})), add(call(Func::Cos, {y}), q1)};
  m.piecewise = {pw};
  auto wind = std::make_shared<Expr>();
  wind->kind = Expr::Kind::Table;
  wind->index = 0;
  wind->args = {x};

  const ExprPtr der_x = add(leaf(Expr::Kind::Piecewise, 0), mul(num(0.1), wind));
  const ExprPtr der_y =
      add(add(call(Func::Div, {mul(leaf(Expr::Kind::Mode, 0), x), add(num(1.0), call(Func::Pow, {t}, 2.0))}),
              call(Func::Neg, {mul(q1, call(Func::Exp, {call(Func::Neg, {y})}))})),
          add(call(Func::Pow, {add(num(2.0), call(Func::Pow, {x}, 2.0))}, 1.5), call(Func::Atan2, {y, x})));
  m.states = {{"x", mul(p, num(0.5)), der_x, {}}, {"y", add(q0, num(1.0)), der_y, {}}};
  m.outputs = {{"xy", mul(x, y), {}}};
  model::Event e;
  e.name = "x_high";
  e.function = add(x, num(-0.9));
  model::Action set_y;
  set_y.kind = model::Action::Kind::AssignState;
  set_y.target = 1;
  set_y.value = add(mul(x, y), mul(leaf(Expr::Kind::Mode, 0), call(Func::Sqrt, {add(num(1.0), mul(t, t))})));
  model::Action flip;
  flip.kind = model::Action::Kind::AssignMode;
  flip.target = 0;
  flip.value = call(Func::Neg, {leaf(Expr::Kind::Mode, 0)});
  e.actions = {set_y, flip};
  m.events = {e};
  return m;
}

class RuntimeInputs : public ::testing::TestWithParam<JitShape> {};

TEST_P(RuntimeInputs, AgreeWithTheInterpreterForEveryInput) {
  const model::Model m = handwritten();
  const int order = 15;
  const auto jit = jit_compile(m, test::memory_only(GetParam(), order));
  const auto ref = make_interpreter<double>(m);
  test::Inputs<double> in(jit->info());
  in.tables = {0.1, 1.0, 2.0, -0.5, 0.25};
  for (int branch : {0, 1}) {
    for (double bank : {-1.0, 1.0}) {
      in.branches[0] = branch;
      in.modes[0] = bank;
      in.params[2] = bank * 0.3;
      const auto a = test::tape_of<double>(*jit, order, 0.25, in);
      const auto b = test::tape_of<double>(*ref, order, 0.25, in);
      const auto c = test::compare_tapes(a, b, ref->info().n_vars, order);
      EXPECT_EQ(c.bitwise_equal, c.coefficients) << "branch " << branch << " bank " << bank;

      const std::vector<double> x = {0.45, -1.25};
      const auto n = static_cast<std::size_t>(ref->info().n_action_values);
      ASSERT_EQ(n, 2u);
      std::vector<double> va(n), vb(n);
      jit->action_values(x.data(), in.step(0.25), va.data());
      ref->action_values(x.data(), in.step(0.25), vb.data());
      EXPECT_EQ(va, vb);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, RuntimeInputs, ::testing::Values(JitShape::Unrolled, JitShape::Compact),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace taylorc
