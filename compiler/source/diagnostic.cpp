#include "compiler/source/diagnostic.hpp"

#include <algorithm>
#include <string_view>

namespace taylorc {

SourceFile::SourceFile(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i)
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
}

SourceFile::LineCol SourceFile::line_col(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  // The last line start <= offset.
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const auto line = static_cast<std::size_t>(it - line_starts_.begin());
  return {static_cast<int>(line), static_cast<int>(offset - line_starts_[line - 1] + 1)};
}

std::string SourceFile::line_text(int line) const {
  if (line < 1 || static_cast<std::size_t>(line) > line_starts_.size()) return {};
  const std::size_t begin = line_starts_[line - 1];
  std::size_t end = static_cast<std::size_t>(line) < line_starts_.size() ? line_starts_[line] - 1 : text_.size();
  if (end > begin && text_[end - 1] == '\r') --end;  // CRLF files
  return text_.substr(begin, end - begin);
}

namespace {

// Longest source excerpt quoted; longer lines are cut to a window around the
// caret so that generated one-line models and binary input stay readable.
constexpr std::size_t kMaxQuoted = 100;
constexpr std::size_t kContextBefore = 60;

bool is_continuation(unsigned char c) { return (c & 0xC0) == 0x80; }

// Length of the valid UTF-8 sequence starting at s[i], or 0 if invalid.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if (!is_continuation(static_cast<unsigned char>(s[i + k]))) return 0;
  return n;
}

// The quoted line as it goes to a terminal: control bytes and invalid UTF-8
// become '?', byte for byte, so that the caret arithmetic stays valid.
std::string printable(std::string_view s) {
  std::string out(s);
  for (std::size_t i = 0; i < out.size();) {
    const auto c = static_cast<unsigned char>(out[i]);
    const std::size_t n = utf8_length(out, i);
    if (n == 0 || (c < 0x20 && c != '\t') || c == 0x7F) {
      out[i] = '?';
      ++i;
    } else {
      i += n;
    }
  }
  return out;
}

}  // namespace

std::string format_diagnostic(const SourceLoc& loc, const std::string& message) {
  if (!loc.file) return "error: " + message;

  const SourceFile& file = *loc.file;
  const auto [line, col] = file.line_col(loc.offset);
  std::string out = file.path() + ":" + std::to_string(line) + ":" + std::to_string(col) + ": error: " + message + "\n";

  std::string text = printable(file.line_text(line));
  auto caret = static_cast<std::size_t>(col - 1);
  caret = std::min(caret, text.size());
  if (text.size() > kMaxQuoted) {
    std::size_t begin = caret > kContextBefore ? caret - kContextBefore : 0;
    while (begin > 0 && is_continuation(static_cast<unsigned char>(text[begin]))) --begin;
    std::size_t end = std::min(text.size(), begin + kMaxQuoted);
    while (end < text.size() && is_continuation(static_cast<unsigned char>(text[end]))) ++end;
    const std::string head = begin > 0 ? "..." : "";
    const std::string tail = end < text.size() ? "..." : "";
    text = head + text.substr(begin, end - begin) + tail;
    caret = caret - begin + head.size();
  }

  // Gutter as wide as the line number, at least five columns (as clang).
  std::string number = std::to_string(line);
  const std::string gutter(std::max<std::size_t>(5, number.size()), ' ');
  number.insert(0, gutter.size() - number.size(), ' ');
  out += number + " | " + text + "\n";

  // Caret line: tabs stay tabs and a multi-byte character takes one column,
  // so the caret lines up under the offending byte on a terminal.
  std::string pad;
  for (std::size_t i = 0; i < caret; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\t') pad += '\t';
    else if (!is_continuation(c)) pad += ' ';
  }
  out += gutter + " | " + pad + "^";
  return out;
}

}  // namespace taylorc
