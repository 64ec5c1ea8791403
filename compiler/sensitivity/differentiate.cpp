#include "compiler/sensitivity/differentiate.hpp"

#include <stdexcept>

namespace taylorc::sensitivity {

using model::Expr;
using model::ExprPtr;
using model::Func;

namespace build {

namespace {
bool is_const(const ExprPtr& e) { return e && e->kind == Expr::Kind::Const; }
bool is_const(const ExprPtr& e, double v) { return is_const(e) && e->value == v; }
}  // namespace

ExprPtr constant(double v) {
  auto e = std::make_shared<Expr>();
  e->kind = Expr::Kind::Const;
  e->value = v;
  return e;
}

ExprPtr state(int i) {
  auto e = std::make_shared<Expr>();
  e->kind = Expr::Kind::State;
  e->index = i;
  return e;
}

ExprPtr call(Func f, std::vector<ExprPtr> args, double exponent) {
  auto e = std::make_shared<Expr>();
  e->kind = Expr::Kind::Call;
  e->func = f;
  e->value = exponent;
  e->args = std::move(args);
  return e;
}

ExprPtr add(const ExprPtr& a, const ExprPtr& b) {
  if (!a || is_const(a, 0.0)) return b;
  if (!b || is_const(b, 0.0)) return a;
  if (is_const(a) && is_const(b)) return constant(a->value + b->value);
  return call(Func::Add, {a, b});
}

ExprPtr neg(const ExprPtr& a) {
  if (!a || is_const(a, 0.0)) return nullptr;
  if (is_const(a)) return constant(-a->value);
  if (a->kind == Expr::Kind::Call && a->func == Func::Neg) return a->args[0];
  return call(Func::Neg, {a});
}

ExprPtr sub(const ExprPtr& a, const ExprPtr& b) {
  if (!b || is_const(b, 0.0)) return a;
  if (!a || is_const(a, 0.0)) return neg(b);
  if (is_const(a) && is_const(b)) return constant(a->value - b->value);
  return call(Func::Sub, {a, b});
}

ExprPtr mul(const ExprPtr& a, const ExprPtr& b) {
  if (!a || !b || is_const(a, 0.0) || is_const(b, 0.0)) return nullptr;
  if (is_const(a, 1.0)) return b;
  if (is_const(b, 1.0)) return a;
  if (is_const(a, -1.0)) return neg(b);
  if (is_const(b, -1.0)) return neg(a);
  if (is_const(a) && is_const(b)) return constant(a->value * b->value);
  return call(Func::Mul, {a, b});
}

ExprPtr div(const ExprPtr& a, const ExprPtr& b) {
  if (!a || is_const(a, 0.0)) return nullptr;
  if (is_const(b, 1.0)) return a;
  return call(Func::Div, {a, b});
}

}  // namespace build

namespace {

using namespace build;

ExprPtr one_minus_square(const ExprPtr& u) { return sub(constant(1.0), call(Func::Pow, {u}, 2.0)); }
ExprPtr one_plus_square(const ExprPtr& u) { return add(constant(1.0), call(Func::Pow, {u}, 2.0)); }

}  // namespace

ExprPtr Differentiator::derivative(const ExprPtr& e) {
  if (auto it = memo_.find(e.get()); it != memo_.end()) return it->second;
  ExprPtr d = uncached(*e, e);
  memo_.emplace(e.get(), d);
  return d;
}

ExprPtr Differentiator::derivative_or_zero(const ExprPtr& e) {
  ExprPtr d = derivative(e);
  return d ? d : constant(0.0);
}

ExprPtr Differentiator::uncached(const Expr& e, const ExprPtr& self) {
  switch (e.kind) {
    case Expr::Kind::Const:
    case Expr::Kind::Mode: return nullptr;  // modes change only at events: the jump handles them
    case Expr::Kind::Time: return seed_.time;
    case Expr::Kind::State: return seed_.states.at(static_cast<std::size_t>(e.index));
    case Expr::Kind::Param: return seed_.params.at(static_cast<std::size_t>(e.index));
    case Expr::Kind::Piecewise: {
      const auto& branches = e.args.empty() ? model_.piecewise.at(static_cast<std::size_t>(e.index)).branches : e.args;
      auto pw = std::make_shared<Expr>();
      pw->kind = Expr::Kind::Piecewise;
      pw->index = e.index;
      pw->loc = e.loc;
      bool any = false;
      for (const auto& b : branches) {
        ExprPtr d = derivative(b);
        any = any || d;
        pw->args.push_back(d ? d : constant(0.0));
      }
      return any ? pw : nullptr;
    }
    case Expr::Kind::Table: {
      if (e.value != 0.0) throw CompileError(e.loc, "sensitivities: a table's second derivative is not supported");
      // D T(u) = T'(u) D u + T_y(u): the knot-value table on the same knots
      // and argument (its own segment record), for a direction y of T's.
      ExprPtr node;
      const auto t = static_cast<std::size_t>(e.index);
      if (t < seed_.table_nodes.size() && seed_.table_nodes[t] >= 0) {
        auto ty = std::make_shared<Expr>(e);
        ty->index = seed_.table_nodes[t];
        node = ty;
      }
      ExprPtr du = derivative(e.args.at(0));
      if (!du) return node;
      auto slope = std::make_shared<Expr>(e);
      slope->value = 1.0;
      return add(mul(slope, du), node);
    }
    case Expr::Kind::Call: break;
  }
  const ExprPtr u = e.args.at(0);
  const ExprPtr du = derivative(u);
  switch (e.func) {
    case Func::Add: return add(du, derivative(e.args.at(1)));
    case Func::Sub: return sub(du, derivative(e.args.at(1)));
    case Func::Mul: {
      const ExprPtr& v = e.args.at(1);
      return add(mul(du, v), mul(u, derivative(v)));
    }
    case Func::Div: {  // (du - (u/v) dv) / v
      const ExprPtr& v = e.args.at(1);
      const ExprPtr num = sub(du, mul(self, derivative(v)));
      return num ? div(num, v) : nullptr;
    }
    case Func::Neg: return neg(du);
    case Func::Pow: {
      if (!du) return nullptr;
      const double c = e.value;
      const ExprPtr base = c - 1.0 == 1.0 ? u : c - 1.0 == 0.0 ? constant(1.0) : call(Func::Pow, {u}, c - 1.0);
      return mul(mul(constant(c), base), du);
    }
    default: break;
  }
  if (!du && e.func != Func::Atan2) return nullptr;
  switch (e.func) {
    case Func::Sqrt: return div(du, mul(constant(2.0), self));
    case Func::Exp: return mul(self, du);
    case Func::Log: return div(du, u);
    case Func::Sin: return mul(call(Func::Cos, {u}), du);
    case Func::Cos: return neg(mul(call(Func::Sin, {u}), du));
    case Func::Tan: return mul(one_plus_square(self), du);
    case Func::Asin: return div(du, call(Func::Sqrt, {one_minus_square(u)}));
    case Func::Acos: return neg(div(du, call(Func::Sqrt, {one_minus_square(u)})));
    case Func::Atan: return div(du, one_plus_square(u));
    case Func::Atan2: {  // atan2(y, x): (x dy - y dx) / (x^2 + y^2)
      const ExprPtr& x = e.args.at(1);
      const ExprPtr num = sub(mul(x, du), mul(u, derivative(x)));
      if (!num) return nullptr;
      return div(num, add(call(Func::Pow, {x}, 2.0), call(Func::Pow, {u}, 2.0)));
    }
    case Func::Sinh: return mul(call(Func::Cosh, {u}), du);
    case Func::Cosh: return mul(call(Func::Sinh, {u}), du);
    case Func::Tanh: return mul(one_minus_square(self), du);
    default: break;
  }
  throw std::logic_error("sensitivities: unknown function");
}

}  // namespace taylorc::sensitivity
