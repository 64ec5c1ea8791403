// The taylorc subcommands; each registers itself on the CLI11 app and runs
// from its callback. Errors are thrown and reported once, in main().
#pragma once

#include <CLI/CLI.hpp>

namespace taylorc::cli {

void add_check_command(CLI::App& app);
void add_decompose_command(CLI::App& app);
void add_emit_cpp_command(CLI::App& app);
void add_jet_command(CLI::App& app);
void add_run_command(CLI::App& app);

}  // namespace taylorc::cli
