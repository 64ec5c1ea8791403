#include "apps/reentry/commands.hpp"
namespace taylorc::reentry {
void add_optimize_command(CLI::App&) {}
}
