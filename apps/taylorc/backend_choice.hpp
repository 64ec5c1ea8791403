// Which executor runs a model from the command line.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "runtime/kernel/kernel.hpp"

namespace taylorc::cli {

struct BackendChoice {
  std::string name = "interp";
};

void add_backend_option(CLI::App& cmd, BackendChoice& choice);

// Loads and checks the model, decomposes it and builds the chosen kernel.
std::unique_ptr<Kernel<double>> load_kernel(const std::string& file, const BackendChoice& choice);

}  // namespace taylorc::cli
