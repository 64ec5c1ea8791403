// consts, lets and outputs: named expressions that other expressions use,
// built in dependency order and then shared by reference.
#pragma once

#include <optional>
#include <vector>

#include "compiler/check/fold.hpp"
#include "compiler/check/program.hpp"
#include "compiler/check/scope.hpp"

namespace taylorc::check {

struct NamedExpr {
  SymbolKind kind;  // Const, Let or Output
  Located<ast::Definition> source;
  std::optional<Built> value;  // set once built
};

using NamedExprs = std::vector<NamedExpr>;

// An order to build `defs` in (indices), each after the ones it uses. Throws
// CompileError naming the cycle ("cycle among lets: a -> b -> a") if there
// is one. Names that are not consts, lets or outputs are ignored here.
std::vector<int> dependency_order(const NamedExprs& defs, const Scope& scope);

}  // namespace taylorc::check
