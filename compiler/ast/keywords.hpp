// Reserved words of the language, shared by the grammar and the checker.
#pragma once

#include <array>
#include <string_view>

namespace taylorc::ast {

// Words that structure declarations. The grammar never reads them as an
// operand, so a missing expression is reported at the keyword that follows.
inline constexpr std::array<std::string_view, 19> kStructuralKeywords = {
    "model", "import",    "const", "param", "state", "let", "der",  "output", "mode", "table",
    "event", "piecewise", "else",  "up",    "down",  "any", "stop", "record", "using"};

// Predefined names: the time and the constant pi.
inline constexpr std::string_view kTime = "t";
inline constexpr std::string_view kPi = "pi";

inline bool is_structural_keyword(std::string_view word) {
  for (auto k : kStructuralKeywords)
    if (k == word) return true;
  return false;
}

}  // namespace taylorc::ast
