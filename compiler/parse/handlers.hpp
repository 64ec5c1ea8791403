// Rule-ID bases: position tagging on success, diagnostics on failure.
#pragma once

#include <string>
#include <type_traits>

#include "compiler/parse/config.hpp"

namespace taylorc::parse {

// Stores the byte offsets of a parsed node in its position_tagged fields
// (rules call on_success with `first` past the skipped whitespace).
struct annotate {
  template <typename Iterator, typename Attribute, typename Context>
  void on_success(const Iterator& first, const Iterator& last, Attribute& node, const Context& context) const {
    if constexpr (std::is_base_of_v<x3::position_tagged, Attribute>) {
      const ParseState& state = x3::get<parse_state_tag>(context);
      node.id_first = static_cast<int>(first - state.begin);
      node.id_last = static_cast<int>(last - state.begin);
    }
  }
};

// What the top rule expects after a complete declaration. An operand right
// after an expression on the same line most likely lacks an operator
// ("der x = 2 x"); at the start of a line it more likely lacks a keyword.
inline constexpr const char* kExpectDeclaration =
    "a declaration ('model', 'import', 'const', 'param', 'state', 'let', 'der', 'output', "
    "'mode', 'table' or 'event')";
inline constexpr const char* kExpectOperator = "an operator ('+', '-', '*', '/' or '^')";

// Throws the CompileError "expecting <what>" for a failed expectation at
// `where`. The caret goes to the next token; if that is on a later line (or
// there is none), to the end of the previous token, where the missing token
// belongs.
[[noreturn]] void throw_expecting(const ParseState& state, iterator_type where, const std::string& what);

// For the top rule: turns any expectation failure below it into a diagnostic.
struct report_errors {
  template <typename Iterator, typename Exception, typename Context>
  x3::error_handler_result on_error(Iterator&, const Iterator&, const Exception& failure,
                                    const Context& context) const {
    throw_expecting(x3::get<parse_state_tag>(context), failure.where(), failure.which());
  }
};

}  // namespace taylorc::parse
