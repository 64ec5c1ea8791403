#include "compiler/check/scope.hpp"

#include "compiler/ast/keywords.hpp"
#include "compiler/check/functions.hpp"
#include "compiler/check/program.hpp"

namespace taylorc::check {

std::string_view kind_name(SymbolKind kind) {
  switch (kind) {
    case SymbolKind::Const: return "const";
    case SymbolKind::Param: return "param";
    case SymbolKind::State: return "state";
    case SymbolKind::Let: return "let";
    case SymbolKind::Output: return "output";
    case SymbolKind::Mode: return "mode";
    case SymbolKind::Table: return "table";
    case SymbolKind::Event: return "event";
  }
  return "name";
}

void check_declarable(const std::string& name, const SourceLoc& loc) {
  if (ast::is_structural_keyword(name) || name == ast::kTime || name == ast::kPi)
    throw CompileError(loc, "'" + name + "' is a keyword and cannot be declared as a name");
  if (find_function(name))
    throw CompileError(loc, "'" + name + "' is a built-in function and cannot be declared as a name");
}

void Scope::declare(const std::string& name, SymbolKind kind, int index, const SourceLoc& loc) {
  check_declarable(name, loc);
  auto [it, inserted] = symbols_.try_emplace(name, Symbol{kind, index, loc});
  if (!inserted)
    throw CompileError(loc, "duplicate name '" + name + "' (first defined at " + position_text(it->second.loc) + ")");
}

const Symbol* Scope::find(const std::string& name) const {
  auto it = symbols_.find(name);
  return it == symbols_.end() ? nullptr : &it->second;
}

}  // namespace taylorc::check
