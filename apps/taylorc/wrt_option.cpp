#include "apps/taylorc/wrt_option.hpp"

#include "compiler/check/load.hpp"
#include "compiler/sensitivity/augment.hpp"

namespace taylorc::cli {

void add_wrt_option(CLI::App& cmd, std::string& wrt) {
  cmd.add_option("--wrt", wrt,
                 "first-order sensitivities with respect to these states' initial values and params (x,y,mu,w[1]; "
                 "an array name: each element)");
}

model::Model load_model_with_wrt(const std::string& file, const std::string& wrt) {
  model::Model m = load_model_file(file);
  if (wrt.empty()) return m;
  try {
    return sensitivity::augment(m, sensitivity::split_list(wrt));
  } catch (const sensitivity::RequestError& e) {
    throw std::invalid_argument(std::string("--wrt: ") + e.what());
  }
}

}  // namespace taylorc::cli
