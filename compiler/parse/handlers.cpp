#include "compiler/parse/handlers.hpp"

namespace taylorc::parse {

namespace {

// X3 names literal strings with double quotes ("->"); the diagnostics quote
// tokens with single quotes throughout.
std::string describe(const std::string& what) {
  if (what.size() >= 2 && what.front() == '"' && what.back() == '"') return "'" + what.substr(1, what.size() - 2) + "'";
  return what;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The first token at or after `at`, past whitespace and comments.
std::size_t next_token(const std::string& text, std::size_t at) {
  while (at < text.size()) {
    if (text[at] == '#') {
      while (at < text.size() && text[at] != '\n') ++at;
    } else if (is_space(text[at])) {
      ++at;
    } else {
      break;
    }
  }
  return at;
}

// The end of the last token before `pos` (a forward scan: comments cannot be
// recognised backwards). File names in quotes are single tokens.
std::size_t previous_token_end(const std::string& text, std::size_t pos) {
  std::size_t end = 0;
  for (std::size_t i = 0; i < pos;) {
    if (text[i] == '#') {
      while (i < pos && text[i] != '\n') ++i;
    } else if (is_space(text[i])) {
      ++i;
    } else if (text[i] == '"') {
      ++i;
      while (i < pos && text[i] != '"' && text[i] != '\n') ++i;
      if (i < pos && text[i] == '"') ++i;
      end = i;
    } else {
      end = ++i;
    }
  }
  return end;
}

}  // namespace

void throw_expecting(const ParseState& state, iterator_type where, const std::string& what) {
  const std::string& text = state.file->text();
  const std::size_t token = next_token(text, static_cast<std::size_t>(where - state.begin));
  const std::size_t previous = previous_token_end(text, token);
  // The caret goes under the next token if it is on the line of the previous
  // one (or there is no previous one), else just past the previous token.
  const bool at_token = token < text.size() && (previous == 0 || text.find('\n', previous) >= token);

  if (what == kExpectOperator || what == kExpectDeclaration) {
    // The token itself is wrong: point at it.
    const std::string expected =
        what == kExpectOperator && at_token && previous > 0 ? kExpectOperator : kExpectDeclaration;
    throw CompileError(SourceLoc{state.file, token}, "expecting " + expected);
  }
  throw CompileError(SourceLoc{state.file, at_token ? token : previous}, "expecting " + describe(what));
}

}  // namespace taylorc::parse
