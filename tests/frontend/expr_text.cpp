#include "tests/frontend/expr_text.hpp"

#include <charconv>

namespace taylorc::test {

namespace {

const char* func_name(model::Func f) {
  using model::Func;
  switch (f) {
    case Func::Add: return "add";
    case Func::Sub: return "sub";
    case Func::Mul: return "mul";
    case Func::Div: return "div";
    case Func::Neg: return "neg";
    case Func::Pow: return "pow";
    case Func::Sqrt: return "sqrt";
    case Func::Exp: return "exp";
    case Func::Log: return "log";
    case Func::Sin: return "sin";
    case Func::Cos: return "cos";
    case Func::Tan: return "tan";
    case Func::Asin: return "asin";
    case Func::Acos: return "acos";
    case Func::Atan: return "atan";
    case Func::Atan2: return "atan2";
    case Func::Sinh: return "sinh";
    case Func::Cosh: return "cosh";
    case Func::Tanh: return "tanh";
  }
  return "?";
}

std::string number(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

}  // namespace

// Built with append only: GCC 12 warns falsely (-Wrestrict) on
// "literal" + std::string temporaries.
std::string expr_text(const model::Model& m, const model::ExprPtr& e) {
  using Kind = model::Expr::Kind;
  std::string s;
  if (!e) return "null";
  switch (e->kind) {
    case Kind::Const: return number(e->value);
    case Kind::Time: return "t";
    case Kind::State: return m.states.at(e->index).name;
    case Kind::Param: return s.append("p").append(std::to_string(e->index));
    case Kind::Mode: return m.modes.at(e->index).name;
    case Kind::Piecewise: return s.append("pw").append(std::to_string(e->index));
    case Kind::Table: s.append("(").append(m.tables.at(e->index).name); break;
    case Kind::Call: s.append("(").append(func_name(e->func)); break;
  }
  for (const auto& a : e->args) s.append(" ").append(expr_text(m, a));
  if (e->kind == Kind::Call && e->func == model::Func::Pow) s.append(" ").append(number(e->value));
  return s.append(")");
}

}  // namespace taylorc::test
