// Model expression nodes, built bottom-up with constant folding: an
// operation whose operands are all constants becomes a constant.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "compiler/model/model.hpp"

namespace taylorc::check {

// What an expression depends on, as bits: enough to check where it may be
// used without walking it again (lets are shared, walking could be costly).
enum Dependency : unsigned {
  kOnTime = 1u << 0,
  kOnState = 1u << 1,
  kOnParam = 1u << 2,
  kOnMode = 1u << 3,
  kOnTable = 1u << 4,
  kOnPiecewise = 1u << 5,  // a piecewise of a non-constant argument
  kOnAnything = (1u << 6) - 1,
};

// Deepest expression tree accepted (after inlining lets), so that recursive
// walks in later stages and the trees' destructors cannot overflow the stack.
inline constexpr int kMaxDepth = 5000;

// A built expression with its dependencies and tree depth.
struct Built {
  model::ExprPtr expr;
  unsigned deps = 0;
  int depth = 1;

  bool is_const() const { return expr->kind == model::Expr::Kind::Const; }
  double value() const { return expr->value; }
};

// A constant; throws "constant expression is not finite" for inf and nan.
Built constant(double value, const SourceLoc& loc);

// A leaf: time, state, param, mode (index as in model::Expr).
Built leaf(model::Expr::Kind kind, int index, unsigned deps, const SourceLoc& loc);

// func(args...), folded when every argument is a constant.
Built apply(model::Func func, const std::vector<Built>& args, const SourceLoc& loc);

// base ^ exponent (the exponent is a constant), folded for a constant base.
Built power(const Built& base, double exponent, const SourceLoc& loc);

// `expr` with `children` as its arguments, their dependencies and `deps`.
Built compound(model::Expr expr, const std::vector<const Built*>& children, unsigned deps);

// Wraps a finished node; throws if `depth` exceeds kMaxDepth.
Built node(std::shared_ptr<const model::Expr> expr, unsigned deps, int depth);

// Shortest text that reads back as `value` ("2", "0.1", "1e+300").
std::string format_number(double value);

}  // namespace taylorc::check
