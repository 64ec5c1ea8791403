#include "compiler/check/expr_builder.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

#include "compiler/ast/keywords.hpp"
#include "compiler/check/functions.hpp"

namespace taylorc::check {

namespace {

using Kind = model::Expr::Kind;

// "a state", "an output": kinds named with their article.
std::string a_kind(SymbolKind kind) {
  const std::string_view name = kind_name(kind);
  const bool vowel = name.front() == 'o' || name.front() == 'e';
  return std::string(vowel ? "an " : "a ") + std::string(name);
}

// The first of the dependencies in `deps`, for messages.
const char* dependency_text(unsigned deps) {
  if (deps & kOnTime) return "'t'";
  if (deps & kOnState) return "a state";
  if (deps & kOnMode) return "a mode";
  if (deps & kOnTable) return "a table";
  if (deps & kOnPiecewise) return "a piecewise of a non-constant argument";
  return "a param";
}

std::string arguments(int n) { return std::to_string(n) + (n == 1 ? " argument" : " arguments"); }

}  // namespace

Built ExprBuilder::build(const ast::Expr& expr, const SourceFilePtr& file, const Usage& usage) {
  file_ = file;
  usage_ = usage;
  return sum(expr);
}

void ExprBuilder::require(unsigned dep, const std::string& what, const SourceLoc& loc) const {
  if (usage_.allowed & dep) return;
  const char* hint = dep == kOnParam ? " (params are set at run time)" : "";
  throw CompileError(loc, what + " cannot be used in " + usage_.where + hint);
}

// --- operator chains -----------------------------------------------------------

Built ExprBuilder::sum(const ast::Expr& expr) {
  Built acc = product(expr.first);
  for (const auto& op : expr.rest) {
    const Built rhs = product(op.operand);
    acc = apply(op.op == '+' ? model::Func::Add : model::Func::Sub, {acc, rhs}, at(op));
  }
  return acc;
}

Built ExprBuilder::product(const ast::Product& product) {
  Built acc = power(product.first);
  for (const auto& op : product.rest) {
    const Built rhs = power(op.operand);
    acc = apply(op.op == '*' ? model::Func::Mul : model::Func::Div, {acc, rhs}, at(op));
  }
  return acc;
}

// f0 ^ f1 ^ ... ^ fn is folded from the right; each factor's signs apply to
// its power: -x^2 = -(x^2), 2^3^2 = 2^9.
Built ExprBuilder::power(const ast::Power& power) {
  const std::size_t n = power.rest.size();
  const auto factor = [&](std::size_t k) -> const ast::Factor& {
    return k == 0 ? power.first : power.rest[k - 1].operand;
  };
  Built acc = signs(factor(n), operand(factor(n).operand));
  for (std::size_t k = n; k-- > 0;) {
    // acc is the exponent of factor k, written from power.rest[k].operand on.
    if (!acc.is_const()) throw CompileError(at(power.rest[k].operand), "exponent must be a constant");
    const Built base = operand(factor(k).operand);
    acc = signs(factor(k), check::power(base, acc.value(), at(power.rest[k])));
  }
  return acc;
}

Built ExprBuilder::signs(const ast::Factor& factor, Built value) {
  std::size_t minus = 0;
  for (char c : factor.signs) minus += c == '-';
  if (minus % 2 == 1) value = apply(model::Func::Neg, {value}, at(factor));
  return value;
}

Built ExprBuilder::operand(const ast::Operand& operand) { return boost::apply_visitor(*this, operand); }

Built ExprBuilder::operator()(const x3::forward_ast<ast::Expr>& parenthesised) { return sum(parenthesised.get()); }

// --- leaves --------------------------------------------------------------------

Built ExprBuilder::operator()(const ast::Number& number) {
  const std::string& text = number.text;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    throw CompileError(at(number), "number '" + text + "' is out of range");
  return constant(value, at(number));
}

Built ExprBuilder::operator()(const ast::Name& name) {
  const SourceLoc loc = at(name);
  const std::string& text = name.text;
  if (text == ast::kTime) {
    require(kOnTime, "'t'", loc);
    return leaf(Kind::Time, -1, kOnTime, loc);
  }
  if (text == ast::kPi) return constant(std::numbers::pi, loc);

  const Symbol* symbol = scope_.find(text);
  if (!symbol) {
    if (find_function(text)) throw CompileError(loc, "'" + text + "' is a function: call it as " + text + "(...)");
    throw CompileError(loc, "unknown name '" + text + "'");
  }
  const std::string what = std::string(kind_name(symbol->kind)) + " '" + text + "'";
  switch (symbol->kind) {
    case SymbolKind::Const:
    case SymbolKind::Let:
    case SymbolKind::Output: {
      const auto& value = defs_[symbol->index].value;
      if (!value) throw CompileError(loc, "internal error: '" + text + "' used before it was checked");
      if (symbol->kind == SymbolKind::Const) return constant(value->value(), loc);
      if (const unsigned bad = value->deps & ~usage_.allowed)
        throw CompileError(loc,
                           what + " depends on " + dependency_text(bad) + " and cannot be used in " + usage_.where);
      return *value;  // shared, not copied
    }
    case SymbolKind::State: require(kOnState, what, loc); return leaf(Kind::State, symbol->index, kOnState, loc);
    case SymbolKind::Param: {
      const model::Param& param = model_.params[symbol->index];
      if (param.is_array) throw CompileError(loc, "'" + text + "' is an array: index it as " + text + "[i]");
      require(kOnParam, what, loc);
      return leaf(Kind::Param, param.offset, kOnParam, loc);
    }
    case SymbolKind::Mode: require(kOnMode, what, loc); return leaf(Kind::Mode, symbol->index, kOnMode, loc);
    case SymbolKind::Table: throw CompileError(loc, "'" + text + "' is a table: call it as " + text + "(x)");
    case SymbolKind::Event: break;
  }
  throw CompileError(loc, "'" + text + "' is an event, not a value");
}

// --- calls and indexing --------------------------------------------------------

Built ExprBuilder::operator()(const x3::forward_ast<ast::Call>& call) { return this->call(call.get()); }

Built ExprBuilder::call(const ast::Call& call) {
  const SourceLoc loc = at(call.function);
  const std::string& name = call.function.text;
  const int given = static_cast<int>(call.args.size());

  if (const Function* f = find_function(name)) {
    if (given != f->arity)
      throw CompileError(loc, "'" + name + "' takes " + arguments(f->arity) + ", got " + std::to_string(given));
    std::vector<Built> args;
    for (const auto& a : call.args) args.push_back(sum(a));
    return apply(f->func, args, loc);
  }

  const Symbol* symbol = scope_.find(name);
  if (!symbol) {
    if (name == ast::kTime || name == ast::kPi) throw CompileError(loc, "'" + name + "' is not a function");
    throw CompileError(loc, "unknown function '" + name + "'");
  }
  if (symbol->kind != SymbolKind::Table)
    throw CompileError(loc, "'" + name + "' is " + a_kind(symbol->kind) + ", not a function");
  if (given != 1) throw CompileError(loc, "table '" + name + "' takes 1 argument, got " + std::to_string(given));
  require(kOnTable, "table '" + name + "'", loc);
  const Built argument = sum(call.args.front());
  model::Expr e;
  e.kind = Kind::Table;
  e.index = symbol->index;
  e.loc = loc;
  return compound(std::move(e), {&argument}, kOnTable);
}

Built ExprBuilder::operator()(const x3::forward_ast<ast::Index>& index) { return element(index.get()); }

Built ExprBuilder::element(const ast::Index& index) {
  const SourceLoc loc = at(index.array);
  const std::string& name = index.array.text;
  const Symbol* symbol = scope_.find(name);
  if (!symbol) throw CompileError(loc, "unknown name '" + name + "'");
  if (symbol->kind != SymbolKind::Param)
    throw CompileError(loc, "'" + name + "' is " + a_kind(symbol->kind) + ", not an array");
  const model::Param& param = model_.params[symbol->index];
  if (!param.is_array) throw CompileError(loc, "'" + name + "' is a scalar param, not an array");
  require(kOnParam, "param '" + name + "'", loc);

  const Built i = sum(index.index);
  const SourceLoc index_loc = at(index.index);
  if (!i.is_const() || i.value() != std::floor(i.value()))
    throw CompileError(index_loc, "index must be a constant integer");
  if (i.value() < 0 || i.value() >= param.size)
    throw CompileError(index_loc, "index " + format_number(i.value()) + " out of range for '" + name + "' (size " +
                                      std::to_string(param.size) + ")");
  return leaf(Kind::Param, param.offset + static_cast<int>(i.value()), kOnParam, loc);
}

// --- piecewise -----------------------------------------------------------------

Built ExprBuilder::operator()(const x3::forward_ast<ast::Piecewise>& piecewise) {
  return this->piecewise(piecewise.get());
}

Built ExprBuilder::piecewise(const ast::Piecewise& pw) {
  const Built argument = sum(pw.argument);
  std::vector<double> breakpoints;
  std::vector<Built> branches;
  for (const auto& branch : pw.branches) {
    const Built bound = sum(branch.bound);
    const SourceLoc bound_loc = at(branch.bound);
    if (!bound.is_const()) throw CompileError(bound_loc, "breakpoint must be a constant");
    if (!breakpoints.empty() && !(bound.value() > breakpoints.back()))
      throw CompileError(bound_loc, "breakpoints must be strictly increasing: " + format_number(bound.value()) +
                                        " after " + format_number(breakpoints.back()));
    breakpoints.push_back(bound.value());
    branches.push_back(sum(branch.value));
  }
  branches.push_back(sum(pw.otherwise));

  // A constant argument selects its branch now: it never crosses a breakpoint.
  if (argument.is_const()) {
    std::size_t i = 0;
    while (i < breakpoints.size() && !(argument.value() < breakpoints[i])) ++i;
    return branches[i];
  }

  const SourceLoc loc = at(pw);
  require(kOnPiecewise, "a piecewise of a non-constant argument", loc);
  model::Piecewise entry;
  entry.argument = argument.expr;
  entry.breakpoints = std::move(breakpoints);
  entry.loc = loc;
  unsigned deps = argument.deps | kOnPiecewise;
  int depth = argument.depth;
  for (const auto& b : branches) {
    entry.branches.push_back(b.expr);
    deps |= b.deps;
    depth = std::max(depth, b.depth);
  }
  return node(piecewise_.add(std::move(entry)), deps, depth + 1);
}

}  // namespace taylorc::check
