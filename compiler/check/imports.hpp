// Reading sources and following `import "file.ode"`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "compiler/check/program.hpp"

namespace taylorc::check {

// Imports may nest this deep (a chain a -> b -> c ... of distinct files).
inline constexpr int kMaxImportDepth = 64;

// The contents of a regular file, or nullopt if it cannot be read.
std::optional<std::string> read_text_file(const std::filesystem::path& path);

// Parses `main` and, recursively, every file it imports. Import paths are
// relative to the importing file: `main_dir` is where the main file's
// imports are looked up; `main_key` identifies the main file for cycle
// detection (its canonical path; empty for text that is not a file).
// Throws CompileError for syntax errors, missing files and import cycles.
Program load_program(const SourceFilePtr& main, const std::filesystem::path& main_dir,
                     const std::filesystem::path& main_key);

}  // namespace taylorc::check
