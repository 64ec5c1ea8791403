#include "compiler/check/checker.hpp"

#include <optional>

#include "compiler/check/definitions.hpp"
#include "compiler/check/expr_builder.hpp"
#include "compiler/check/scope.hpp"

namespace taylorc::check {

namespace {

// Limits that keep indices and the flattened parameter vector within int.
constexpr unsigned kMaxArraySize = 1u << 20;
constexpr int kMaxParams = 1 << 24;

model::Direction to_model(ast::Direction d) {
  switch (d) {
    case ast::Direction::Up: return model::Direction::Up;
    case ast::Direction::Down: return model::Direction::Down;
    case ast::Direction::Any: break;
  }
  return model::Direction::Any;
}

model::RootFinder to_model(const boost::optional<ast::Finder>& f) {
  if (!f) return model::RootFinder::Default;
  switch (*f) {
    case ast::Finder::Poly: return model::RootFinder::Poly;
    case ast::Finder::Ratio: return model::RootFinder::Ratio;
    case ast::Finder::Muller: return model::RootFinder::Muller;
    case ast::Finder::Newton: break;
  }
  return model::RootFinder::Newton;
}

// Declarations are checked in phases: declare every name, build consts, lets
// and outputs in dependency order, then everything that uses them.
class Checker {
 public:
  explicit Checker(const Program& program) : program_(program), builder_(scope_, defs_, model_, piecewise_) {}

  model::Model run() {
    name_model();
    for (const auto& decl : program_.declarations) declare(decl);
    if (model_.states.empty()) {
      const auto& m = program_.model;
      throw CompileError(m.loc(m.decl->name), "model '" + model_.name + "' has no states");
    }
    for (int i : dependency_order(defs_, scope_)) build_definition(defs_[i]);
    for (std::size_t i = 0; i < params_.size(); ++i) build_param(params_[i], model_.params[i]);
    for (std::size_t i = 0; i < modes_.size(); ++i) build_mode(modes_[i], model_.modes[i]);
    for (std::size_t i = 0; i < states_.size(); ++i)
      model_.states[i].initial = build(states_[i], states_[i].decl->value, kInitialUsage).expr;
    for (const auto& der : ders_) build_der(der);
    for (const auto& def : defs_)
      if (def.kind == SymbolKind::Output)
        model_.outputs.push_back({def.source.decl->name.text, def.value->expr, def.source.loc(def.source.decl->name)});
    for (const auto& event : events_) build_event(event);
    for (std::size_t i = 0; i < states_.size(); ++i)
      if (!model_.states[i].der)
        throw CompileError(model_.states[i].loc, "missing 'der' for state '" + model_.states[i].name + "'");
    piecewise_.finish(model_);
    return std::move(model_);
  }

 private:
  template <typename Decl>
  Built build(const Located<Decl>& where, const ast::Expr& expr, const Usage& usage) {
    return builder_.build(expr, where.file, usage);
  }

  void name_model() {
    const auto& m = program_.model;
    if (!m.decl) throw CompileError(SourceLoc{program_.main, 0}, "missing 'model NAME' declaration");
    check_declarable(m.decl->name.text, m.loc(m.decl->name));
    model_.name = m.decl->name.text;
  }

  // --- phase 1: names --------------------------------------------------------

  void declare(const Located<ast::Declaration>& located) {
    const ast::Declaration& decl = *located.decl;
    if (const auto* d = boost::get<ast::Definition>(&decl)) {
      declare_definition({d, located.file});
    } else if (const auto* p = boost::get<ast::ParamDecl>(&decl)) {
      declare_param({p, located.file});
    } else if (const auto* t = boost::get<ast::TableDecl>(&decl)) {
      const SourceLoc loc = located.loc(t->name);
      scope_.declare(t->name.text, SymbolKind::Table, static_cast<int>(model_.tables.size()), loc);
      model_.tables.push_back({t->name.text, loc});
    } else if (const auto* e = boost::get<ast::EventDecl>(&decl)) {
      scope_.declare(e->name.text, SymbolKind::Event, static_cast<int>(events_.size()), located.loc(e->name));
      events_.push_back({e, located.file});
    }
    // model and import declarations were consumed by load_program.
  }

  void declare_definition(const Located<ast::Definition>& def) {
    const std::string& name = def.decl->name.text;
    const SourceLoc loc = def.loc(def.decl->name);
    const auto named = [&](SymbolKind kind) {
      scope_.declare(name, kind, static_cast<int>(defs_.size()), loc);
      defs_.push_back({kind, def, std::nullopt});
    };
    switch (def.decl->kind) {
      case ast::DefKind::Const: model_.folded_names.push_back({name, "a const"}); return named(SymbolKind::Const);
      case ast::DefKind::Let: model_.folded_names.push_back({name, "a let"}); return named(SymbolKind::Let);
      case ast::DefKind::Output: return named(SymbolKind::Output);
      case ast::DefKind::State:
        scope_.declare(name, SymbolKind::State, static_cast<int>(states_.size()), loc);
        states_.push_back(def);
        model_.states.push_back({name, nullptr, nullptr, loc});
        der_at_.emplace_back();
        return;
      case ast::DefKind::Mode:
        scope_.declare(name, SymbolKind::Mode, static_cast<int>(modes_.size()), loc);
        modes_.push_back(def);
        model_.modes.push_back({name, 0.0, loc});
        return;
      case ast::DefKind::Der:
        ders_.push_back(def);  // resolved once every state is known
        return;
    }
  }

  void declare_param(const Located<ast::ParamDecl>& p) {
    const std::string& name = p.decl->name.text;
    const SourceLoc loc = p.loc(p.decl->name);
    scope_.declare(name, SymbolKind::Param, static_cast<int>(params_.size()), loc);
    model::Param param;
    param.name = name;
    param.loc = loc;
    param.is_array = p.decl->size.has_value();
    param.size = 1;
    if (param.is_array) {
      const unsigned size = *p.decl->size;
      if (size == 0) throw CompileError(loc, "array '" + name + "' must have at least 1 element");
      if (size > kMaxArraySize)
        throw CompileError(
            loc, "array '" + name + "' is too large (the limit is " + std::to_string(kMaxArraySize) + " elements)");
      param.size = static_cast<int>(size);
    }
    param.offset = model_.n_params();
    if (param.offset > kMaxParams - param.size)
      throw CompileError(loc, "too many params (the limit is " + std::to_string(kMaxParams) + " values)");
    model_.params.push_back(std::move(param));
    params_.push_back(p);
  }

  // --- phase 2: consts, lets, outputs ----------------------------------------

  void build_definition(NamedExpr& def) {
    const bool is_const = def.kind == SymbolKind::Const;
    Built value = build(def.source, def.source.decl->value, is_const ? kConstantUsage : kDynamicUsage);
    if (is_const && !value.is_const())  // the usage check makes this unreachable
      throw CompileError(def.source.loc(def.source.decl->value), "expecting a constant expression");
    def.value = std::move(value);
  }

  // --- phase 3: everything else ---------------------------------------------

  void build_param(const Located<ast::ParamDecl>& p, model::Param& param) {
    const auto& value = p.decl->value.get();
    if (const auto* list = boost::get<ast::ArrayLiteral>(&value)) {
      const SourceLoc loc = p.loc(*list);
      if (!param.is_array)
        throw CompileError(loc, "'" + param.name + "' is a scalar param: its default is one value, not a list");
      if (static_cast<int>(list->elements.size()) != param.size)
        throw CompileError(loc, "array '" + param.name + "' has " + std::to_string(param.size) + " elements but " +
                                    std::to_string(list->elements.size()) + " default values are given");
      for (const auto& e : list->elements) param.defaults.push_back(build(p, e, kConstantUsage).value());
      return;
    }
    const auto& expr = boost::get<ast::Expr>(value);
    if (param.is_array)
      throw CompileError(p.loc(expr), "array '" + param.name + "' needs a list of " + std::to_string(param.size) +
                                          " default values [v0, v1, ...]");
    param.defaults.push_back(build(p, expr, kConstantUsage).value());
  }

  void build_mode(const Located<ast::Definition>& m, model::Mode& mode) {
    mode.initial = build(m, m.decl->value, kConstantUsage).value();
  }

  void build_der(const Located<ast::Definition>& der) {
    const std::string& name = der.decl->name.text;
    const SourceLoc loc = der.loc(der.decl->name);
    const Symbol* symbol = scope_.find(name);
    if (!symbol) throw CompileError(loc, "'der' of unknown name '" + name + "'");
    if (symbol->kind != SymbolKind::State) throw CompileError(loc, "'der' of '" + name + "', which is not a state");
    auto& first = der_at_[symbol->index];
    if (first)
      throw CompileError(loc, "duplicate 'der' for state '" + name + "' (first at " + position_text(*first) + ")");
    first = loc;
    model_.states[symbol->index].der = build(der, der.decl->value, kDynamicUsage).expr;
  }

  void build_event(const Located<ast::EventDecl>& e) {
    model::Event event;
    event.name = e.decl->name.text;
    event.loc = e.loc(e.decl->name);
    const Built function = build(e, e.decl->function, kDynamicUsage);
    if (!(function.deps & (kOnTime | kOnState)))
      throw CompileError(e.loc(e.decl->function),
                         "event function must depend on 't' or a state (otherwise it cannot "
                         "cross zero)");
    event.function = function.expr;
    event.direction = to_model(e.decl->direction);
    for (const auto& a : e.decl->actions) event.actions.push_back(build_action(e, a));
    event.finder = to_model(e.decl->finder);
    model_.events.push_back(std::move(event));
  }

  model::Action build_action(const Located<ast::EventDecl>& e, const ast::Action& a) {
    model::Action action;
    action.loc = e.loc(a);
    const std::string& target = a.target.text;
    if (!a.value) {  // the grammar gives a value to everything but these two
      action.kind = target == "stop" ? model::Action::Kind::Stop : model::Action::Kind::Record;
      return action;
    }
    const SourceLoc loc = e.loc(a.target);
    const Symbol* symbol = scope_.find(target);
    if (!symbol) throw CompileError(loc, "unknown name '" + target + "'");
    if (symbol->kind == SymbolKind::State) action.kind = model::Action::Kind::AssignState;
    else if (symbol->kind == SymbolKind::Mode) action.kind = model::Action::Kind::AssignMode;
    else
      throw CompileError(loc, "cannot assign to " + std::string(kind_name(symbol->kind)) + " '" + target +
                                  "': an event can assign only states and modes");
    action.target = symbol->index;
    action.value = build(e, *a.value, kDynamicUsage).expr;
    return action;
  }

  const Program& program_;
  model::Model model_;
  Scope scope_;
  NamedExprs defs_;
  std::vector<Located<ast::ParamDecl>> params_;   // parallel to model_.params
  std::vector<Located<ast::Definition>> states_;  // parallel to model_.states
  std::vector<Located<ast::Definition>> modes_;   // parallel to model_.modes
  std::vector<Located<ast::Definition>> ders_;
  std::vector<Located<ast::EventDecl>> events_;
  std::vector<std::optional<SourceLoc>> der_at_;  // per state: its 'der', once seen
  PiecewiseList piecewise_;
  ExprBuilder builder_;
};

}  // namespace

model::Model check_program(const Program& program) { return Checker(program).run(); }

}  // namespace taylorc::check
