#include "compiler/check/fold.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "compiler/check/functions.hpp"

namespace taylorc::check {

namespace {

using Kind = model::Expr::Kind;

Built make(model::Expr expr, unsigned deps, int depth) {
  return node(std::make_shared<const model::Expr>(std::move(expr)), deps, depth);
}

}  // namespace

Built node(std::shared_ptr<const model::Expr> expr, unsigned deps, int depth) {
  if (depth > kMaxDepth)
    throw CompileError(expr->loc,
                       "expression is too deep (more than " + std::to_string(kMaxDepth) + " nested operations)");
  return Built{std::move(expr), deps, depth};
}

Built constant(double value, const SourceLoc& loc) {
  if (!std::isfinite(value)) throw CompileError(loc, "constant expression is not finite");
  model::Expr e;
  e.kind = Kind::Const;
  e.value = value;
  e.loc = loc;
  return make(std::move(e), 0, 1);
}

Built leaf(Kind kind, int index, unsigned deps, const SourceLoc& loc) {
  model::Expr e;
  e.kind = kind;
  e.index = index;
  e.loc = loc;
  return make(std::move(e), deps, 1);
}

Built apply(model::Func func, const std::vector<Built>& args, const SourceLoc& loc) {
  if (std::all_of(args.begin(), args.end(), [](const Built& a) { return a.is_const(); }))
    return constant(evaluate(func, args.at(0).value(), args.size() > 1 ? args[1].value() : 0.0), loc);
  model::Expr e;
  e.kind = Kind::Call;
  e.func = func;
  e.loc = loc;
  std::vector<const Built*> children;
  for (const auto& a : args) children.push_back(&a);
  return compound(std::move(e), children, 0);
}

Built power(const Built& base, double exponent, const SourceLoc& loc) {
  if (base.is_const()) return constant(evaluate(model::Func::Pow, base.value(), exponent), loc);
  model::Expr e;
  e.kind = Kind::Call;
  e.func = model::Func::Pow;
  e.value = exponent;
  e.loc = loc;
  return compound(std::move(e), {&base}, 0);
}

Built compound(model::Expr expr, const std::vector<const Built*>& children, unsigned deps) {
  int depth = 0;
  for (const Built* c : children) {
    expr.args.push_back(c->expr);
    deps |= c->deps;
    depth = std::max(depth, c->depth);
  }
  return make(std::move(expr), deps, depth + 1);
}

std::string format_number(double value) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::to_string(value);
}

}  // namespace taylorc::check
