#include "compiler/backend/kernel_info.hpp"

namespace taylorc {

KernelInfo make_kernel_info(const model::Model& m, const Decomposition& d) {
  KernelInfo info;
  info.model_name = m.name;
  info.n_states = d.n_states;
  info.n_vars = d.n_vars();
  info.state_names = d.state_names;
  info.der_var = d.der_var;
  info.output_names = d.output_names;
  info.output_var = d.output_var;
  for (const auto& p : m.params) info.params.push_back({p.name, p.offset, p.size, p.is_array});
  info.n_params = m.n_params();
  info.default_params = m.default_params();
  for (const auto& mode : m.modes) {
    info.mode_names.push_back(mode.name);
    info.default_modes.push_back(mode.initial);
  }
  for (const auto& t : m.tables) info.table_names.push_back(t.name);
  info.n_piecewise = static_cast<int>(m.piecewise.size());
  return info;
}

}  // namespace taylorc
