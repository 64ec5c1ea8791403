#include "compiler/parse/prescan.hpp"

#include <cstdio>
#include <string>

namespace taylorc::parse {

namespace {

// Length of the valid UTF-8 sequence at text[i] (overlong forms and
// surrogates rejected), or 0 if there is none.
std::size_t utf8_sequence(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  std::size_t n;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  return n;
}

std::string hex_byte(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", c);
  return buf;
}

}  // namespace

void check_text(const SourceFilePtr& file) {
  const std::string& text = file->text();
  if (text.size() > kMaxFileSize)
    throw CompileError(SourceLoc{file, 0}, "file is too large (" + std::to_string(text.size()) +
                                               " bytes; the limit is " + std::to_string(kMaxFileSize) + ")");
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_sequence(text, i);
    const bool control = (c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F;
    if (n == 0 || control)
      throw CompileError(SourceLoc{file, i},
                         "file is not text (byte " + hex_byte(c) + " at offset " + std::to_string(i) + ")");
    i += n;
  }
}

void check_nesting(const SourceFilePtr& file) {
  const std::string& text = file->text();
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    switch (text[i]) {
      case '#':  // comment: to the end of the line
        while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
        break;
      case '"':  // file name: to the closing quote or the end of the line
        while (i + 1 < text.size() && text[i + 1] != '"' && text[i + 1] != '\n') ++i;
        if (i + 1 < text.size() && text[i + 1] == '"') ++i;
        break;
      case '(':
      case '[':
      case '{':
        if (++depth > kMaxNesting)
          throw CompileError(SourceLoc{file, i},
                             "brackets nested too deeply (the limit is " + std::to_string(kMaxNesting) + " levels)");
        break;
      case ')':
      case ']':
      case '}':
        if (depth > 0) --depth;
        break;
      default: break;
    }
  }
}

}  // namespace taylorc::parse
