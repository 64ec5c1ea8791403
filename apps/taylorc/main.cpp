// taylorc: compile ODE models to Taylor-series recurrences and integrate them.
#include <exception>
#include <iostream>
#include <stdexcept>

#include "apps/taylorc/commands.hpp"
#include "compiler/source/diagnostic.hpp"

int main(int argc, char** argv) {
  CLI::App app{"taylorc: ODE models -> Taylor-series recurrences -> integration"};
  app.require_subcommand(1);
  taylorc::cli::add_check_command(app);
  taylorc::cli::add_decompose_command(app);
  taylorc::cli::add_emit_cpp_command(app);
  taylorc::cli::add_emit_llvm_command(app);
  taylorc::cli::add_jet_command(app);
  taylorc::cli::add_run_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and friends as CLI11 prints them; a bad option as one line, exit 2.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "taylorc: error: " << e.what() << '\n';
    return 2;
  } catch (const taylorc::cli::ExitStatus& e) {
    return e.code;
  } catch (const taylorc::CompileError& e) {
    std::cerr << e.what();
    if (std::string(e.what()).back() != '\n') std::cerr << '\n';
    return 1;
  } catch (const std::invalid_argument& e) {  // a bad option value, as CLI11's own errors
    std::cerr << "taylorc: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "taylorc: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
