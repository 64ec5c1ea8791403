// A model's source as the checker sees it: the main file with its imports
// expanded in place (each file once), as one sequence of declarations.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "compiler/ast/ast.hpp"
#include "compiler/source/diagnostic.hpp"

namespace taylorc::check {

namespace x3 = boost::spirit::x3;

// A declaration and the file it was written in (for locations).
template <typename Decl>
struct Located {
  const Decl* decl = nullptr;
  SourceFilePtr file;

  SourceLoc loc(const x3::position_tagged& node) const { return SourceLoc{file, ast::offset_of(node)}; }
};

// "file:line:col", for messages that refer to a second location.
inline std::string position_text(const SourceLoc& loc) {
  if (!loc.file) return "<unknown>";
  const auto at = loc.file->line_col(loc.offset);
  return loc.file->path() + ":" + std::to_string(at.line) + ":" + std::to_string(at.col);
}

struct Program {
  std::vector<std::unique_ptr<ast::Module>> modules;  // owns the syntax trees
  std::vector<Located<ast::Declaration>> declarations;
  Located<ast::ModelDecl> model;  // decl is null if no file names the model
  SourceFilePtr main;
};

}  // namespace taylorc::check
