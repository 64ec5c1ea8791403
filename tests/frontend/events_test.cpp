// Piecewise, tables, modes and events: their Model structures.
#include <gtest/gtest.h>

#include "compiler/check/load.hpp"
#include "tests/frontend/expr_text.hpp"

namespace taylorc {
namespace {

using Kind = model::Expr::Kind;
using test::expr_text;

const char* kBall = R"(model ball
param g = 9.81
param c = 0.9
state h = 10
state v = 0
mode phase = 0                       # discrete state, an integer or real constant per run
table wind(h)                        # runtime piecewise-cubic table in one variable
let k = piecewise(h) {               # breakpoints are constants, increasing
    < 2.0 : 0.1
    < 5.0 : 0.1 + 0.01 * (h - 2.0)
    else  : 0.13
}
der h = v
der v = -g - k * v + wind(h)
event bounce: h down -> v = -c * v, phase = phase + 1
event apex: v down -> record
event timeout: t - 30 up -> stop
)";

TEST(Ball, Structure) {
  const auto m = load_model_string(kBall, "ball.ode");
  EXPECT_EQ(m.name, "ball");
  ASSERT_EQ(m.states.size(), 2u);
  ASSERT_EQ(m.modes.size(), 1u);
  EXPECT_EQ(m.modes[0].name, "phase");
  EXPECT_EQ(m.modes[0].initial, 0.0);
  ASSERT_EQ(m.tables.size(), 1u);
  EXPECT_EQ(m.tables[0].name, "wind");
  EXPECT_EQ(expr_text(m, m.states[1].der), "(add (sub (neg p0) (mul pw0 v)) (wind h))");
}

TEST(Ball, Piecewise) {
  const auto m = load_model_string(kBall);
  ASSERT_EQ(m.piecewise.size(), 1u);
  const auto& pw = m.piecewise[0];
  EXPECT_EQ(expr_text(m, pw.argument), "h");
  EXPECT_EQ(pw.breakpoints, (std::vector<double>{2.0, 5.0}));
  ASSERT_EQ(pw.branches.size(), 3u);
  EXPECT_EQ(expr_text(m, pw.branches[0]), "0.1");
  EXPECT_EQ(expr_text(m, pw.branches[1]), "(add 0.1 (mul 0.01 (sub h 2)))");
  EXPECT_EQ(expr_text(m, pw.branches[2]), "0.13");
  EXPECT_EQ(pw.loc.file->line_col(pw.loc.offset).line, 8);
}

TEST(Ball, Events) {
  const auto m = load_model_string(kBall);
  ASSERT_EQ(m.events.size(), 3u);
  const auto& bounce = m.events[0];
  EXPECT_EQ(bounce.name, "bounce");
  EXPECT_EQ(expr_text(m, bounce.function), "h");
  EXPECT_EQ(bounce.direction, model::Direction::Down);
  EXPECT_EQ(bounce.finder, model::RootFinder::Default);
  ASSERT_EQ(bounce.actions.size(), 2u);
  EXPECT_EQ(bounce.actions[0].kind, model::Action::Kind::AssignState);
  EXPECT_EQ(bounce.actions[0].target, 1);
  EXPECT_EQ(expr_text(m, bounce.actions[0].value), "(mul (neg p1) v)");
  EXPECT_EQ(bounce.actions[1].kind, model::Action::Kind::AssignMode);
  EXPECT_EQ(bounce.actions[1].target, 0);
  EXPECT_EQ(expr_text(m, bounce.actions[1].value), "(add phase 1)");

  EXPECT_EQ(m.events[1].direction, model::Direction::Down);
  ASSERT_EQ(m.events[1].actions.size(), 1u);
  EXPECT_EQ(m.events[1].actions[0].kind, model::Action::Kind::Record);
  EXPECT_FALSE(m.events[1].actions[0].value);

  EXPECT_EQ(expr_text(m, m.events[2].function), "(sub t 30)");
  EXPECT_EQ(m.events[2].direction, model::Direction::Up);
  EXPECT_EQ(m.events[2].actions[0].kind, model::Action::Kind::Stop);
}

model::Model load(const std::string& body) { return load_model_string("model m\nstate x = 1\n" + body); }

TEST(Events, DirectionsAndRootFinders) {
  const auto m = load(
      "der x = 1\n"
      "event a: x -> stop\n"
      "event b: x any -> stop using poly\n"
      "event c: x up -> stop using ratio\n"
      "event d: x down -> stop using muller\n"
      "event e: x - 1 -> record using newton\n");
  const model::Direction dirs[] = {model::Direction::Any, model::Direction::Any, model::Direction::Up,
                                   model::Direction::Down, model::Direction::Any};
  const model::RootFinder finders[] = {model::RootFinder::Default, model::RootFinder::Poly, model::RootFinder::Ratio,
                                       model::RootFinder::Muller, model::RootFinder::Newton};
  ASSERT_EQ(m.events.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(m.events[i].direction, dirs[i]) << i;
    EXPECT_EQ(m.events[i].finder, finders[i]) << i;
  }
}

TEST(Events, ModeAssignmentsMayUseModesStatesAndParams) {
  const auto m = load(
      "param s = -1\nmode bank = 1\nder x = bank * x\n"
      "event flip: x - 2 up -> bank = -bank * s + x\n");
  const auto& a = m.events[0].actions[0];
  EXPECT_EQ(a.kind, model::Action::Kind::AssignMode);
  EXPECT_EQ(expr_text(m, a.value), "(add (mul (neg bank) p0) x)");
  EXPECT_EQ(expr_text(m, m.states[0].der), "(mul bank x)");
  EXPECT_EQ(m.states[0].der->args[0]->kind, Kind::Mode);
}

TEST(Modes, InitialValuesAreConstants) {
  const auto m = load("const two = 2\nmode a = -1\nmode b = two * 1.5\nder x = a + b");
  EXPECT_EQ(m.modes[0].initial, -1.0);
  EXPECT_EQ(m.modes[1].initial, 3.0);
}

TEST(Tables, CallTakesAnyExpression) {
  const auto m = load("table rho(altitude)\nder x = rho(2 * x + t)");
  ASSERT_EQ(m.states[0].der->kind, Kind::Table);
  EXPECT_EQ(m.states[0].der->index, 0);
  EXPECT_EQ(expr_text(m, m.states[0].der->args.at(0)), "(add (mul 2 x) t)");
}

TEST(Piecewise, ConstantArgumentSelectsItsBranch) {
  const auto m = load("const h0 = 3\nder x = piecewise(h0) { < 2 : 1 < 5 : 2 * x else : 3 }");
  EXPECT_EQ(expr_text(m, m.states[0].der), "(mul 2 x)");
  EXPECT_TRUE(m.piecewise.empty());
}

TEST(Piecewise, BreakpointsFold) {
  const auto m = load("const a = 1\nder x = piecewise(x) { < a : 1 < 2 * a : 2 < pi : 3 else : 4 }");
  ASSERT_EQ(m.piecewise.size(), 1u);
  EXPECT_EQ(m.piecewise[0].breakpoints, (std::vector<double>{1.0, 2.0, 3.141592653589793}));
}

TEST(Piecewise, SharedThroughALet) {
  const auto m = load("let k = piecewise(x) { < 1 : x else : 2 }\nder x = k * k");
  ASSERT_EQ(m.piecewise.size(), 1u);
  EXPECT_EQ(m.states[0].der->args[0].get(), m.states[0].der->args[1].get());
}

TEST(Piecewise, UnusedOnesLeaveNoEntry) {
  const auto m = load(
      "let unused = piecewise(x) { < 1 : 0 else : 1 }\n"
      "let used = piecewise(x) { < 2 : 0 else : 1 }\n"
      "der x = used");
  ASSERT_EQ(m.piecewise.size(), 1u);
  EXPECT_EQ(m.piecewise[0].breakpoints, std::vector<double>{2.0});
  EXPECT_EQ(m.states[0].der->index, 0);
}

TEST(Piecewise, Nested) {
  const auto m = load("der x = piecewise(x) { < 0 : piecewise(t) { < 1 : 1 else : 2 } else : 3 }");
  ASSERT_EQ(m.piecewise.size(), 2u);
  EXPECT_EQ(m.states[0].der->kind, Kind::Piecewise);
  const auto& outer = m.piecewise[m.states[0].der->index];
  EXPECT_EQ(outer.branches[0]->kind, Kind::Piecewise);
  EXPECT_EQ(expr_text(m, m.piecewise[outer.branches[0]->index].argument), "t");
}

}  // namespace
}  // namespace taylorc
