// Source text and diagnostics shared by every compiler stage.
//
// A diagnostic names file:line:col, quotes the source line and puts a caret
// under the offending column, so errors point at the model, never into
// generated code.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace taylorc {

// One source file held in memory; positions are byte offsets into `text`.
class SourceFile {
 public:
  SourceFile(std::string path, std::string text);

  const std::string& path() const { return path_; }
  const std::string& text() const { return text_; }

  struct LineCol {
    int line = 1;  // 1-based
    int col = 1;   // 1-based, in bytes
  };
  LineCol line_col(std::size_t offset) const;
  // The text of the given 1-based line, without its newline.
  std::string line_text(int line) const;

 private:
  std::string path_;
  std::string text_;
  std::vector<std::size_t> line_starts_;
};

using SourceFilePtr = std::shared_ptr<const SourceFile>;

// A location in a source file. `file` may be null for synthesised nodes.
struct SourceLoc {
  SourceFilePtr file;
  std::size_t offset = 0;
};

// Formats a three-line diagnostic (no trailing newline):
//
//   path/to/file.ode:12:7: error: unknown name 'foo'
//      12 | der x = foo + 1
//         |         ^
//
// Tabs of the quoted line are kept in the caret line so that it lines up.
// Without a file (loc.file null) it is just "error: message".
std::string format_diagnostic(const SourceLoc& loc, const std::string& message);

// The one exception type of the compiler: carries a fully formatted message.
class CompileError : public std::runtime_error {
 public:
  explicit CompileError(const std::string& formatted) : std::runtime_error(formatted) {}
  CompileError(const SourceLoc& loc, const std::string& message)
      : std::runtime_error(format_diagnostic(loc, message)) {}
};

}  // namespace taylorc
