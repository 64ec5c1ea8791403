// The front end's entry points: .ode source -> checked model.
#pragma once

#include <string>

#include "compiler/model/model.hpp"

namespace taylorc {

// Loads, parses and checks a model file and the files it imports (paths
// relative to the importing file).
//
// Throws taylorc::CompileError, and nothing else, for any bad input: its
// what() is the formatted diagnostic (format_diagnostic).
model::Model load_model_file(const std::string& path);

// The same for source text; `display_path` names it in diagnostics and its
// imports are relative to the current directory.
model::Model load_model_string(const std::string& text, const std::string& display_path = "<string>");

}  // namespace taylorc
