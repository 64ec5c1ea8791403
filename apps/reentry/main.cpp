// reentry: the HORUS-2B entry of Bergsma & Mooij 2016 flown with taylorc's
// Taylor integrator and G-stop (docs/reentry.md).
#include <exception>
#include <iostream>
#include <string>

#include "apps/reentry/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"reentry: HORUS-2B entry to the TAEM interface (Taylor integration with G-stop)"};
  app.require_subcommand(1);
  taylorc::reentry::add_simulate_command(app);
  taylorc::reentry::add_wind_command(app);
  taylorc::reentry::add_bench_command(app);
  taylorc::reentry::add_optimize_command(app);
  taylorc::reentry::add_compare_command(app);
  taylorc::reentry::add_montecarlo_command(app);
  taylorc::reentry::add_tables_command(app);
  taylorc::reentry::add_workprecision_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and friends as CLI11 prints them; a bad option as one line, exit 2.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "reentry: error: " << e.what() << '\n';
    return 2;
  } catch (const taylorc::reentry::ExitStatus& e) {
    return e.code;
  } catch (const std::exception& e) {
    // One line: diagnostics of the model compiler may span several.
    std::string what = e.what(), line;
    while (!what.empty() && what.back() == '\n') what.pop_back();
    for (char c : what) line += c == '\n' ? std::string(" | ") : std::string(1, c);
    std::cerr << "reentry: error: " << line << '\n';
    return 2;
  }
  return 0;
}
