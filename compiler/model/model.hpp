// The checked model: what the checker produces and lowering consumes.
//
// Every name is resolved to an index, `const`s are folded into numbers and
// `let`s are inlined (shared subtrees are shared pointers, so lowering can
// hash-cons them back into one node). Nothing here refers to the AST.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "compiler/source/diagnostic.hpp"
#include "runtime/kernel/sensitivity_info.hpp"

namespace taylorc::model {

// Elementary functions of the language. Pow carries its (constant) exponent
// in Expr::value.
enum class Func {
  Add,
  Sub,
  Mul,
  Div,
  Neg,
  Pow,
  Sqrt,
  Exp,
  Log,
  Sin,
  Cos,
  Tan,
  Asin,
  Acos,
  Atan,
  Atan2,
  Sinh,
  Cosh,
  Tanh,
};

struct Expr;
using ExprPtr = std::shared_ptr<const Expr>;

struct Expr {
  enum class Kind {
    Const,      // value
    Time,       // the independent variable t
    State,      // index into Model::states
    Param,      // index into the flattened parameter vector (Model::n_params())
    Mode,       // index into Model::modes
    Call,       // func(args...); Pow: args[0] ^ value
    Piecewise,  // index into Model::piecewise; non-empty args: its own branches (same regions)
    Table,      // index into Model::tables, args[0] is the table's argument; value 1: its derivative
  };
  Kind kind = Kind::Const;
  double value = 0.0;
  int index = -1;
  Func func = Func::Add;
  std::vector<ExprPtr> args;
  SourceLoc loc;
};

struct State {
  std::string name;
  ExprPtr initial;  // depends on consts and params only
  ExprPtr der;
  SourceLoc loc;
};

// A runtime parameter: a scalar (size 1) or an array. Arrays are flattened
// into one parameter vector; `offset` is the first element's position.
struct Param {
  std::string name;
  int size = 1;
  bool is_array = false;
  int offset = 0;
  std::vector<double> defaults;  // size() elements
  SourceLoc loc;
};

// A discrete state, readable in expressions, changed only by events.
struct Mode {
  std::string name;
  double initial = 0.0;
  SourceLoc loc;
};

// A runtime piecewise-cubic table in one variable; knots and per-segment
// coefficients are supplied at run time.
struct Table {
  std::string name;
  SourceLoc loc;
};

// piecewise(x) { < b1 : e1  < b2 : e2 ... else : eN }: branch i holds for
// b_{i-1} <= x < b_i. breakpoints.size() + 1 == branches.size().
struct Piecewise {
  ExprPtr argument;
  std::vector<double> breakpoints;
  std::vector<ExprPtr> branches;
  SourceLoc loc;
};

struct Output {
  std::string name;
  ExprPtr expr;
  SourceLoc loc;
};

enum class Direction { Any, Up, Down };
enum class RootFinder { Default, Poly, Ratio, Muller, Newton };

struct Action {
  enum class Kind { Stop, Record, AssignState, AssignMode };
  Kind kind = Kind::Record;
  int target = -1;  // state or mode index for the assignments
  ExprPtr value;    // for the assignments
  SourceLoc loc;
};

struct Event {
  std::string name;
  ExprPtr function;  // g(t, x); the event fires where g crosses zero
  Direction direction = Direction::Any;
  std::vector<Action> actions;
  RootFinder finder = RootFinder::Default;
  SourceLoc loc;
};

struct Model {
  std::string name;
  std::vector<State> states;
  std::vector<Param> params;
  std::vector<Mode> modes;
  std::vector<Table> tables;
  std::vector<Piecewise> piecewise;
  std::vector<Output> outputs;
  std::vector<Event> events;
  // Set by compiler/sensitivity (the augmented model): the layout of S = dx/dw.
  SensitivityInfo sensitivity;
  // Names that were folded or inlined ("a const", "a let"), for messages.
  std::vector<std::pair<std::string, std::string>> folded_names;

  int n_params() const { return params.empty() ? 0 : params.back().offset + params.back().size; }
  std::vector<double> default_params() const {
    std::vector<double> p;
    for (const auto& d : params) p.insert(p.end(), d.defaults.begin(), d.defaults.end());
    return p;
  }
};

}  // namespace taylorc::model
