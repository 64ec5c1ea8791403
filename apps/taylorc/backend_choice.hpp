// Which executor runs a model from the command line: the LLVM JIT (default)
// or the reference interpreter.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "runtime/kernel/kernel.hpp"

namespace taylorc::cli {

struct BackendChoice {
  std::string name = "jit";
  std::string shape = "auto";  // jit: auto | unrolled | compact
  bool verbose = false;        // print compile time and cache use
};

void add_backend_options(CLI::App& cmd, BackendChoice& choice);

// Loads and checks the model, decomposes it and builds the chosen kernel for
// calls at Taylor order `order` (the JIT specialises on it when unrolled).
// `wrt`: the sensitivities to add (apps/taylorc/wrt_option.hpp), none if empty.
std::shared_ptr<const Kernel<double>> load_kernel(const std::string& file, const BackendChoice& choice, int order,
                                                  const std::string& wrt = "");

}  // namespace taylorc::cli
