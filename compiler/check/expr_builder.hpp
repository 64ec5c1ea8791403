// AST expressions -> model expressions: names resolved, lets shared, `^`
// chains made right-associative, constants folded.
#pragma once

#include <memory>
#include <vector>

#include "compiler/ast/ast.hpp"
#include "compiler/check/definitions.hpp"
#include "compiler/model/model.hpp"

namespace taylorc::check {

// Where an expression is used decides what it may depend on.
struct Usage {
  unsigned allowed;   // Dependency bits
  const char* where;  // for messages: "... cannot be used in <where>"
};
inline constexpr Usage kConstantUsage{0, "a constant expression"};
inline constexpr Usage kInitialUsage{kOnParam, "an initial value (only consts and params are allowed)"};
inline constexpr Usage kDynamicUsage{kOnAnything, "an expression"};

// Piecewise nodes get their Model::piecewise index only when the model is
// complete, so a piecewise in an unused let leaves no entry (and no event).
class PiecewiseList {
 public:
  // A new Piecewise node for `entry`.
  std::shared_ptr<const model::Expr> add(model::Piecewise entry);

  // Keeps the entries reachable from the model's expressions, in creation
  // order, numbers them and stores them in model.piecewise.
  void finish(model::Model& model);

 private:
  struct Pending {
    std::shared_ptr<model::Expr> node;  // ours until finish() numbers it
    model::Piecewise entry;
  };
  std::vector<Pending> pending_;
};

class ExprBuilder {
 public:
  // `model` holds the params (with offsets) and tables declared so far.
  ExprBuilder(const Scope& scope, const NamedExprs& defs, const model::Model& model, PiecewiseList& piecewise)
      : scope_(scope), defs_(defs), model_(model), piecewise_(piecewise) {}

  // Throws CompileError for unknown names, misuse and failed folding.
  Built build(const ast::Expr& expr, const SourceFilePtr& file, const Usage& usage);

  // Visitor entry points for ast::Operand.
  Built operator()(const ast::Number& number);
  Built operator()(const ast::Name& name);
  Built operator()(const x3::forward_ast<ast::Call>& call);
  Built operator()(const x3::forward_ast<ast::Index>& index);
  Built operator()(const x3::forward_ast<ast::Piecewise>& piecewise);
  Built operator()(const x3::forward_ast<ast::Expr>& parenthesised);

 private:
  Built sum(const ast::Expr& expr);
  Built product(const ast::Product& product);
  Built power(const ast::Power& power);
  Built signs(const ast::Factor& factor, Built value);
  Built operand(const ast::Operand& operand);
  Built call(const ast::Call& call);
  Built element(const ast::Index& index);
  Built piecewise(const ast::Piecewise& piecewise);

  // Throws unless the usage allows a dependency `dep` on `what`.
  void require(unsigned dep, const std::string& what, const SourceLoc& loc) const;
  SourceLoc at(const x3::position_tagged& node) const { return SourceLoc{file_, ast::offset_of(node)}; }

  const Scope& scope_;
  const NamedExprs& defs_;
  const model::Model& model_;
  PiecewiseList& piecewise_;
  SourceFilePtr file_;
  Usage usage_ = kDynamicUsage;
};

}  // namespace taylorc::check
