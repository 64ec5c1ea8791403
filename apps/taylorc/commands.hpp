// The taylorc subcommands; each registers itself on the CLI11 app and runs
// from its callback. Errors are thrown and reported once, in main().
#pragma once

#include <CLI/CLI.hpp>

namespace taylorc::cli {

// Thrown by a command that completed but must end with a non-zero exit code
// (e.g. an integration that did not reach its end), after printing its report.
struct ExitStatus {
  int code;
};

void add_check_command(CLI::App& app);
void add_decompose_command(CLI::App& app);
void add_emit_cpp_command(CLI::App& app);
void add_emit_llvm_command(CLI::App& app);
void add_jet_command(CLI::App& app);
void add_run_command(CLI::App& app);

}  // namespace taylorc::cli
