// --wrt x,y,mu: the sensitivities a command's model is augmented with
// (compiler/sensitivity; docs/sensitivities.md).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "compiler/model/model.hpp"

namespace taylorc::cli {

void add_wrt_option(CLI::App& cmd, std::string& wrt);

// Loads and checks the model file, augmented with the sensitivities of
// `wrt` (none when empty). A bad name: std::invalid_argument "--wrt: ...".
model::Model load_model_with_wrt(const std::string& file, const std::string& wrt);

}  // namespace taylorc::cli
