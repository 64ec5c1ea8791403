// Lowering: the checked model's expression trees -> DAG nodes.
//
// This is where each language function is rewritten into elementary ops with
// recurrences (taylor-method.md §1): divisions by constants become
// multiplications, integer powers become squarings and products, tan and tanh
// become quotients of the sin/cos and sinh/cosh pairs, the inverse functions
// get the auxiliary they need (sqrt(1 - a^2), 1 + a^2, x^2 + y^2).
#include <cmath>
#include <stdexcept>

#include "compiler/lower/dag.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc::lower {

using model::Expr;
using model::Func;

namespace {

Scalar constant(double v) { return Scalar{Scalar::Kind::Const, v, -1}; }
Value scalar_value(const Scalar& s) { return Value{true, s, -1}; }
bool is_const(const Value& v) { return v.is_scalar && v.scalar.kind == Scalar::Kind::Const; }
bool is_const(const Value& v, double c) { return is_const(v) && v.scalar.value == c; }

double fold(Func f, const std::vector<double>& a, double exponent) {
  switch (f) {
    case Func::Add: return a[0] + a[1];
    case Func::Sub: return a[0] - a[1];
    case Func::Mul: return a[0] * a[1];
    case Func::Div: return a[0] / a[1];
    case Func::Neg: return -a[0];
    case Func::Pow: return std::pow(a[0], exponent);
    case Func::Sqrt: return std::sqrt(a[0]);
    case Func::Exp: return std::exp(a[0]);
    case Func::Log: return std::log(a[0]);
    case Func::Sin: return std::sin(a[0]);
    case Func::Cos: return std::cos(a[0]);
    case Func::Tan: return std::tan(a[0]);
    case Func::Asin: return std::asin(a[0]);
    case Func::Acos: return std::acos(a[0]);
    case Func::Atan: return std::atan(a[0]);
    case Func::Atan2: return std::atan2(a[0], a[1]);
    case Func::Sinh: return std::sinh(a[0]);
    case Func::Cosh: return std::cosh(a[0]);
    case Func::Tanh: return std::tanh(a[0]);
  }
  return 0.0;
}

}  // namespace

Value Lowering::lower(const model::ExprPtr& e) {
  if (auto it = memo_.find(e.get()); it != memo_.end()) return it->second;
  Value v = lower_uncached(*e);
  memo_.emplace(e.get(), v);
  return v;
}

int Lowering::as_node(const Value& v) {
  if (!v.is_scalar) return v.node;
  Node n;
  n.op = AuxOp::FromScalar;
  n.scalar = v.scalar;
  return dag_.intern(std::move(n));
}

Value Lowering::unary(AuxOp op, int a) {
  // sqrt(a)^2 = a: r^3 with r = sqrt(x^2 + y^2) costs one product, not two.
  if (op == AuxOp::Square && !dag_.node(a).is_state && dag_.node(a).op == AuxOp::Sqrt)
    return Value{false, {}, dag_.node(a).args[0]};
  // sin and cos of acos(x) and asin(x) are x and sqrt(1 - x^2), which the
  // inverse function's recurrence has as rows already (principal values:
  // the sine of acos and the cosine of asin are >= 0).
  const Node& arg = dag_.node(a);
  if ((op == AuxOp::Sin || op == AuxOp::Cos) && !arg.is_state && (arg.op == AuxOp::Acos || arg.op == AuxOp::Asin)) {
    const bool is_x = (op == AuxOp::Cos) == (arg.op == AuxOp::Acos);
    return Value{false, {}, arg.args[is_x ? 0 : 1]};
  }
  Node n;
  n.op = op;
  n.args = {a};
  return Value{false, {}, dag_.intern(std::move(n))};
}

Value Lowering::binary(AuxOp op, int a, int b) {
  Node n;
  n.op = op;
  n.args = {a, b};
  return Value{false, {}, dag_.intern(std::move(n))};
}

Value Lowering::with_scalar(AuxOp op, int a, const Scalar& s) {
  if (op == AuxOp::MulScalar && s.kind == Scalar::Kind::Const && s.value == -1.0) return unary(AuxOp::Neg, a);
  Node n;
  n.op = op;
  n.args = {a};
  n.scalar = s;
  return Value{false, {}, dag_.intern(std::move(n))};
}

// The node of 1 / x, when x is a series and c / x or c / x^2 is being lowered.
int Lowering::reciprocal(int x) { return with_scalar(AuxOp::ScalarDiv, x, constant(1.0)).node; }

// a^n by binary powering with squares; a^-n as 1 / a^n.
Value Lowering::integer_power(int base, long n) {
  // (c / x)^2 = c^2 (1 / x)^2 when c^2 is exact: the reciprocal of x is then
  // shared with c' / x^2 (gravity's mu / r^2 and (R / r)^2 are one series).
  const Node& b = dag_.node(base);
  if (n == 2 && !b.is_state && b.op == AuxOp::ScalarDiv && b.scalar.kind == Scalar::Kind::Const &&
      !b.scalar.reciprocal) {
    const double c = b.scalar.value;
    if (std::fma(c, c, -(c * c)) == 0.0 && std::isfinite(c * c)) {
      const int sq = unary(AuxOp::Square, reciprocal(b.args[0])).node;
      return c * c == 1.0 ? Value{false, {}, sq} : with_scalar(AuxOp::MulScalar, sq, constant(c * c));
    }
  }
  if (n < 0) return integer_power(reciprocal(base), -n);  // (1/a)^n: the same cost as 1/a^n, 1/a shared
  if (n == 1) return Value{false, {}, base};
  if (n == 2) return unary(AuxOp::Square, base);
  Value half = integer_power(base, n / 2);
  Value sq = unary(AuxOp::Square, half.node);
  return n % 2 == 0 ? sq : binary(AuxOp::Mul, sq.node, base);
}

Value Lowering::power_row(int base, double exponent) {
  Node n;
  n.op = AuxOp::Pow;
  n.args = {base};
  n.exponent = exponent;
  return Value{false, {}, dag_.intern(std::move(n))};
}

// The node of 1 / d as one Pow row when d is a power s^p (written as such,
// or an odd power of sqrt(s)), else -1. a / r^3 with r = sqrt(s) is then
// a * s^-1.5: the power's recurrence and a product instead of a square root,
// a product and a division, and a shorter dependent chain per order.
int Lowering::inverse_power(int denominator) {
  const Node& d = dag_.node(denominator);
  if (!d.is_state && d.op == AuxOp::Pow) {
    const int base = d.args[0];
    return power_row(base, -d.exponent).node;
  }
  if (auto it = root_powers_.find(denominator); it != root_powers_.end()) {
    const auto [base, exponent] = it->second;
    return power_row(base, -exponent).node;
  }
  return -1;
}

Value Lowering::table(int table, const Value& arg, const SourceLoc& loc, bool derivative) {
  // The runtime tracks one active segment per table, so every use of a
  // table must have the same argument (after CSE).
  const int x = as_node(arg);
  if (table_args_.size() <= static_cast<std::size_t>(table))
    table_args_.resize(static_cast<std::size_t>(table) + 1, -1);
  int& known = table_args_[static_cast<std::size_t>(table)];
  if (known >= 0 && known != x)
    throw CompileError(loc, "table '" + model_.tables.at(static_cast<std::size_t>(table)).name +
                                "' is used with a different argument here; every use of a table must have the same "
                                "argument (define it once with a let)");
  known = x;
  const int base = table * kTableSegmentStride;
  auto seg = [&](int j) { return Scalar{Scalar::Kind::TableSegment, 0.0, base + j}; };
  // c0 + c1 d + c2 d^2 + c3 d^3 in d = x - x_i, by Horner.
  int d = with_scalar(AuxOp::SubScalar, x, seg(0)).node;
  int acc = with_scalar(AuxOp::MulScalar, d, seg(4)).node;
  if (derivative) {
    // The derivative (sensitivities): c1 + 2 (c2 + 1.5 c3 d) d.
    acc = with_scalar(AuxOp::MulScalar, acc, constant(1.5)).node;
    acc = with_scalar(AuxOp::AddScalar, acc, seg(3)).node;
    acc = binary(AuxOp::Mul, acc, d).node;
    acc = with_scalar(AuxOp::MulScalar, acc, constant(2.0)).node;
    return with_scalar(AuxOp::AddScalar, acc, seg(2));
  }
  acc = with_scalar(AuxOp::AddScalar, acc, seg(3)).node;
  acc = binary(AuxOp::Mul, acc, d).node;
  acc = with_scalar(AuxOp::AddScalar, acc, seg(2)).node;
  acc = binary(AuxOp::Mul, acc, d).node;
  return with_scalar(AuxOp::AddScalar, acc, seg(1));
}

Value Lowering::lower_uncached(const Expr& e) {
  switch (e.kind) {
    case Expr::Kind::Const: return scalar_value(constant(e.value));
    case Expr::Kind::Param: return scalar_value(Scalar{Scalar::Kind::Param, 0.0, e.index});
    case Expr::Kind::Mode: return scalar_value(Scalar{Scalar::Kind::Mode, 0.0, e.index});
    case Expr::Kind::State: return Value{false, {}, dag_.state(e.index)};
    case Expr::Kind::Time: {
      Node n;
      n.op = AuxOp::Time;
      return Value{false, {}, dag_.intern(std::move(n))};
    }
    case Expr::Kind::Table: return table(e.index, lower(e.args.at(0)), e.loc, e.value == 1.0);
    case Expr::Kind::Piecewise: {
      const auto& pw = model_.piecewise.at(static_cast<std::size_t>(e.index));
      Node n;
      n.op = AuxOp::Select;
      n.index = e.index;
      // Own branches (a derivative's) switch with the definition's regions.
      for (const auto& b : e.args.empty() ? pw.branches : e.args) n.args.push_back(as_node(lower(b)));
      return Value{false, {}, dag_.intern(std::move(n))};
    }
    case Expr::Kind::Call: {
      std::vector<Value> args;
      args.reserve(e.args.size());
      for (const auto& a : e.args) args.push_back(lower(a));
      return call(e.func, args, e.value);
    }
  }
  throw std::logic_error("lowering: unknown expression kind");
}

Value Lowering::call(Func f, const std::vector<Value>& a, double exponent) {
  bool all_const = true;
  for (const auto& v : a) all_const = all_const && is_const(v);
  if (all_const) {
    std::vector<double> c;
    for (const auto& v : a) c.push_back(v.scalar.value);
    return scalar_value(constant(fold(f, c, exponent)));
  }
  switch (f) {
    case Func::Add:
      if (is_const(a[1], 0.0)) return a[0];
      if (is_const(a[0], 0.0)) return a[1];
      if (a[1].is_scalar) return with_scalar(AuxOp::AddScalar, as_node(a[0]), a[1].scalar);
      if (a[0].is_scalar) return with_scalar(AuxOp::AddScalar, a[1].node, a[0].scalar);
      return binary(AuxOp::Add, a[0].node, a[1].node);
    case Func::Sub:
      if (is_const(a[1], 0.0)) return a[0];
      if (a[1].is_scalar) return with_scalar(AuxOp::SubScalar, as_node(a[0]), a[1].scalar);
      if (a[0].is_scalar) return with_scalar(AuxOp::ScalarSub, a[1].node, a[0].scalar);
      return binary(AuxOp::Sub, a[0].node, a[1].node);
    case Func::Mul:
      if (is_const(a[1], 1.0)) return a[0];
      if (is_const(a[0], 1.0)) return a[1];
      if (a[1].is_scalar) return with_scalar(AuxOp::MulScalar, as_node(a[0]), a[1].scalar);
      if (a[0].is_scalar) return with_scalar(AuxOp::MulScalar, a[1].node, a[0].scalar);
      return binary(AuxOp::Mul, a[0].node, a[1].node);
    case Func::Div:
      if (is_const(a[1])) {
        if (a[1].scalar.value == 1.0) return a[0];
        // x / c -> x * (1/c); 1/c is rounded in the kernel's type unless exact.
        const double c = a[1].scalar.value;
        int exponent = 0;
        const bool power_of_two = std::fabs(std::frexp(c, &exponent)) == 0.5;
        return with_scalar(AuxOp::MulScalar, as_node(a[0]),
                           power_of_two ? constant(1.0 / c) : Scalar{Scalar::Kind::Const, c, -1, true});
      }
      if (a[1].is_scalar) return with_scalar(AuxOp::DivScalar, as_node(a[0]), a[1].scalar);
      if (a[0].is_scalar) {
        // c / x^2 = c (1 / x)^2, sharing 1 / x (see integer_power).
        const Node& den = dag_.node(a[1].node);
        if (is_const(a[0]) && !den.is_state && den.op == AuxOp::Square) {
          const int sq = unary(AuxOp::Square, reciprocal(den.args[0])).node;
          return is_const(a[0], 1.0) ? Value{false, {}, sq} : with_scalar(AuxOp::MulScalar, sq, a[0].scalar);
        }
        if (const int inv = inverse_power(a[1].node); inv >= 0)
          return is_const(a[0], 1.0) ? Value{false, {}, inv} : with_scalar(AuxOp::MulScalar, inv, a[0].scalar);
        return with_scalar(AuxOp::ScalarDiv, a[1].node, a[0].scalar);
      }
      if (const int inv = inverse_power(a[1].node); inv >= 0) return binary(AuxOp::Mul, a[0].node, inv);
      return binary(AuxOp::Div, a[0].node, a[1].node);
    case Func::Neg: return unary(AuxOp::Neg, as_node(a[0]));
    case Func::Pow: {
      if (exponent == 0.0) return scalar_value(constant(1.0));
      if (exponent == 1.0) return a[0];
      if (exponent == 0.5) return unary(AuxOp::Sqrt, as_node(a[0]));
      const int base = as_node(a[0]);
      if (exponent == std::trunc(exponent) && std::fabs(exponent) <= 64.0) {
        const long n = static_cast<long>(exponent);
        const Node& b = dag_.node(base);
        if (b.is_state || b.op != AuxOp::Sqrt || n % 2 == 0 || (n > -3 && n < 3)) return integer_power(base, n);
        // sqrt(s)^n, n odd: s^(n/2) as one row when negative, else the
        // product of powers, remembered for a division by it.
        const int s = b.args[0];
        if (n < 0) return power_row(s, 0.5 * static_cast<double>(n));
        const Value v = integer_power(base, n);
        root_powers_.emplace(v.node, std::pair<int, double>{s, 0.5 * static_cast<double>(n)});
        return v;
      }
      return power_row(base, exponent);
    }
    case Func::Sqrt: return unary(AuxOp::Sqrt, as_node(a[0]));
    case Func::Exp: return unary(AuxOp::Exp, as_node(a[0]));
    case Func::Log: return unary(AuxOp::Log, as_node(a[0]));
    case Func::Sin: return unary(AuxOp::Sin, as_node(a[0]));
    case Func::Cos: return unary(AuxOp::Cos, as_node(a[0]));
    case Func::Sinh: return unary(AuxOp::Sinh, as_node(a[0]));
    case Func::Cosh: return unary(AuxOp::Cosh, as_node(a[0]));
    case Func::Tan: {
      int x = as_node(a[0]);
      return binary(AuxOp::Div, unary(AuxOp::Sin, x).node, unary(AuxOp::Cos, x).node);
    }
    case Func::Tanh: {
      int x = as_node(a[0]);
      return binary(AuxOp::Div, unary(AuxOp::Sinh, x).node, unary(AuxOp::Cosh, x).node);
    }
    case Func::Asin:
    case Func::Acos: {
      int x = as_node(a[0]);
      int one_minus_sq = with_scalar(AuxOp::ScalarSub, unary(AuxOp::Square, x).node, constant(1.0)).node;
      int root = unary(AuxOp::Sqrt, one_minus_sq).node;
      return binary(f == Func::Asin ? AuxOp::Asin : AuxOp::Acos, x, root);
    }
    case Func::Atan: {
      int x = as_node(a[0]);
      int one_plus_sq = with_scalar(AuxOp::AddScalar, unary(AuxOp::Square, x).node, constant(1.0)).node;
      return binary(AuxOp::Atan, x, one_plus_sq);
    }
    case Func::Atan2: {
      int y = as_node(a[0]);
      int x = as_node(a[1]);
      // atan2(sin u, cos u) is u wrapped into (-pi, pi]: u's series from order 1.
      const Node& ny = dag_.node(y);
      const Node& nx = dag_.node(x);
      if (!ny.is_state && !nx.is_state && ny.op == AuxOp::Sin && nx.op == AuxOp::Cos && ny.args == nx.args)
        return unary(AuxOp::AngleWrap, ny.args[0]);
      int r2 = binary(AuxOp::Add, unary(AuxOp::Square, y).node, unary(AuxOp::Square, x).node).node;
      Node n;
      n.op = AuxOp::Atan2;
      n.args = {y, x, r2};
      return Value{false, {}, dag_.intern(std::move(n))};
    }
  }
  throw std::logic_error("lowering: unknown function");
}

}  // namespace taylorc::lower
