// `--set NAME=VALUE` overrides of parameters and initial states.
#pragma once

#include <string>
#include <vector>

#include "runtime/kernel/kernel.hpp"

namespace taylorc::cli {

struct Overrides {
  std::vector<std::pair<int, double>> params;  // flattened index, value
  std::vector<std::pair<int, double>> states;  // state index, initial value
};

// Parses "NAME=VALUE", "NAME[i]=VALUE" or "ARRAY=v0,v1,...". Throws
// std::invalid_argument with a one-line message naming what is wrong.
Overrides parse_overrides(const std::vector<std::string>& sets, const KernelInfo& info);

// Parameters and initial state after the overrides.
struct RunInputs {
  std::vector<double> params;
  std::vector<double> state;
};
RunInputs resolve_inputs(const Kernel<double>& kernel, const Overrides& o);

}  // namespace taylorc::cli
