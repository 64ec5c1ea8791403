// Source text -> AST.
#pragma once

#include "compiler/ast/ast.hpp"
#include "compiler/source/diagnostic.hpp"

namespace taylorc::parse {

// Parses one file (imports are not followed). Throws taylorc::CompileError,
// formatted by format_diagnostic, on the first error.
ast::Module parse(const SourceFilePtr& file);

}  // namespace taylorc::parse
