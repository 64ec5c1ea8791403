#include "apps/taylorc/backend_choice.hpp"

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"

namespace taylorc::cli {

void add_backend_option(CLI::App& cmd, BackendChoice& choice) {
  cmd.add_option("--backend", choice.name, "executor of the decomposition")
      ->check(CLI::IsMember({"interp"}))
      ->capture_default_str();
}

std::unique_ptr<Kernel<double>> load_kernel(const std::string& file, const BackendChoice& /*choice*/) {
  return make_interpreter<double>(load_model_file(file));
}

}  // namespace taylorc::cli
