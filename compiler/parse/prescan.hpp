// Checks on the raw text, before the grammar sees it: that it is text at all,
// and that brackets do not nest deeper than the recursive parser can take.
#pragma once

#include "compiler/source/diagnostic.hpp"

namespace taylorc::parse {

// Deepest bracket nesting accepted; deeper input is an error, not a stack
// overflow in the recursive-descent parser or the checker.
inline constexpr int kMaxNesting = 256;

// Largest source file accepted (offsets must fit the AST's int positions).
inline constexpr std::size_t kMaxFileSize = std::size_t{64} << 20;

// Throws CompileError for control bytes other than tab, newline and carriage
// return, for invalid UTF-8 and for oversized files.
void check_text(const SourceFilePtr& file);

// Throws CompileError at the first bracket nested deeper than kMaxNesting.
void check_nesting(const SourceFilePtr& file);

}  // namespace taylorc::parse
