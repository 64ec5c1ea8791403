// The HORUS reentry model (models/horus.ode, no wind) through the
// interpreter for the RK tests: the default control profile (pchip tables
// through the model's nodes) and the initial bank sign towards the target,
// as tests/horus sets them up.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "runtime/rk/kernel_rhs.hpp"
#include "runtime/tables/table_builders.hpp"
#include "tests/rk/rk_support.hpp"

namespace taylorc::rk_test {

struct Horus {
  std::unique_ptr<Kernel<double>> kernel;
  std::shared_ptr<const tables::Table> alpha, sigma;
  std::vector<double> params;
};

inline std::vector<double> param_values(const KernelInfo& info, const std::string& name) {
  for (const auto& p : info.params)
    if (p.name == name)
      return {info.default_params.begin() + p.offset, info.default_params.begin() + p.offset + p.size};
  ADD_FAILURE() << "no parameter " << name;
  return {};
}

// The default control profile (pchip tables through the model's nodes) and
// the initial bank sign towards the target, as tests/horus does it.
inline Horus horus() {
  Horus h;
  h.kernel = make_interpreter<double>(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/horus.ode"));
  const KernelInfo& info = h.kernel->info();
  auto E = param_values(info, "E_nodes"), a = param_values(info, "alpha_nodes"), s = param_values(info, "sigma_nodes");
  std::reverse(E.begin(), E.end());
  std::reverse(a.begin(), a.end());
  std::reverse(s.begin(), s.end());
  const auto vec = [](const std::vector<double>& v) {
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  h.alpha = std::make_shared<const tables::Table>(tables::pchip_table(vec(E), vec(a)));
  h.sigma = std::make_shared<const tables::Table>(tables::pchip_table(vec(E), vec(s)));
  h.params = info.default_params;
  // chi_e at the initial state (an output: a full order-0 jet).
  std::vector<double> x(static_cast<std::size_t>(info.n_states)), f(x.size());
  h.kernel->initial_state(h.params.data(), x.data());
  rk::KernelRhs<double> rhs(*h.kernel);
  rhs.set_table("alpha_profile", h.alpha);
  rhs.set_table("sigma_profile", h.sigma);
  rhs.eval_selected(0.0, x.data(), f.data());
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars));
  std::copy(x.begin(), x.end(), tape.begin());
  h.kernel->jet(tape.data(), 0, rhs.inputs(0.0));
  int chi_e = -1;
  for (std::size_t i = 0; i < info.output_names.size(); ++i)
    if (info.output_names[i] == "chi_e") chi_e = info.output_var[i];
  EXPECT_GE(chi_e, 0);
  for (const auto& p : info.params)
    if (p.name == "bank_sign0")
      h.params[static_cast<std::size_t>(p.offset)] = tape[static_cast<std::size_t>(chi_e)] > 0 ? 1.0 : -1.0;
  return h;
}

template <class I>
void setup(I& in, const Horus& h) {
  in.set_table(0, h.alpha);
  in.set_table(1, h.sigma);
  in.set_params(h.params);
}

inline double max_relative_difference(const Vector<double>& a, const Vector<double>& b) {
  double worst = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1e-3, std::abs(b[i])));
  return worst;
}

}  // namespace taylorc::rk_test
