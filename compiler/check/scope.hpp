// The one namespace of a model: every declared name, whatever its kind.
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>

#include "compiler/source/diagnostic.hpp"

namespace taylorc::check {

enum class SymbolKind { Const, Param, State, Let, Output, Mode, Table, Event };

// "state", "param", ...: how messages name a kind.
std::string_view kind_name(SymbolKind kind);

struct Symbol {
  SymbolKind kind;
  int index;      // into the checker's list for that kind
  SourceLoc loc;  // the name in its declaration
};

// Throws CompileError if `name` is a keyword or a built-in function.
void check_declarable(const std::string& name, const SourceLoc& loc);

class Scope {
 public:
  // Declares `name`; throws CompileError for reserved words and for a name
  // declared before (naming where).
  void declare(const std::string& name, SymbolKind kind, int index, const SourceLoc& loc);

  // The symbol called `name`, or null.
  const Symbol* find(const std::string& name) const;

 private:
  std::unordered_map<std::string, Symbol> symbols_;
};

}  // namespace taylorc::check
