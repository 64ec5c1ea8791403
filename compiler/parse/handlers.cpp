#include "compiler/parse/handlers.hpp"

namespace taylorc::parse {

namespace {

// X3 names literal strings with double quotes ("->"); the diagnostics quote
// tokens with single quotes throughout.
std::string describe(const std::string& what) {
  if (what.size() >= 2 && what.front() == '"' && what.back() == '"')
    return "'" + what.substr(1, what.size() - 2) + "'";
  return what;
}

}  // namespace

void throw_expecting(const ParseState& state, iterator_type where, const std::string& what) {
  const std::string& text = state.file->text();
  std::size_t at = static_cast<std::size_t>(where - state.begin);
  std::size_t i = at;
  while (i < text.size()) {
    if (text[i] == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r') {
      ++i;
    } else {
      break;
    }
  }
  // At the end of the file, point just past the last token instead.
  if (i < text.size()) at = i;
  throw CompileError(SourceLoc{state.file, at}, "expecting " + describe(what));
}

}  // namespace taylorc::parse
