#include "apps/taylorc/overrides.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace taylorc::cli {

namespace {

double parse_number(const std::string& text, const std::string& what) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = first + text.size();
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || !std::isfinite(v))
    throw std::invalid_argument("--set " + what + ": '" + text + "' is not a finite number");
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i)
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  return out;
}

}  // namespace

Overrides parse_overrides(const std::vector<std::string>& sets, const KernelInfo& info) {
  Overrides o;
  for (const std::string& set : sets) {
    const auto eq = set.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--set '" + set + "': expecting NAME=VALUE");
    std::string name = set.substr(0, eq);
    const std::string value = set.substr(eq + 1);
    int element = -1;
    if (auto br = name.find('['); br != std::string::npos) {
      if (name.back() != ']') throw std::invalid_argument("--set '" + set + "': expecting NAME[i]=VALUE");
      element = static_cast<int>(parse_number(name.substr(br + 1, name.size() - br - 2), name));
      name = name.substr(0, br);
    }
    bool found = false;
    for (const ParamInfo& p : info.params) {
      if (p.name != name) continue;
      found = true;
      if (element >= 0) {
        if (!p.is_array || element >= p.size)
          throw std::invalid_argument("--set '" + set + "': index out of range for '" + name + "'");
        o.params.emplace_back(p.offset + element, parse_number(value, set));
      } else {
        const auto parts = split(value, ',');
        if (static_cast<int>(parts.size()) != p.size)
          throw std::invalid_argument("--set '" + set + "': '" + name + "' has " + std::to_string(p.size) +
                                      " element(s)");
        for (int i = 0; i < p.size; ++i) o.params.emplace_back(p.offset + i, parse_number(parts[i], set));
      }
    }
    for (std::size_t i = 0; i < info.state_names.size() && !found; ++i)
      if (info.state_names[i] == name && element < 0) {
        found = true;
        o.states.emplace_back(static_cast<int>(i), parse_number(value, set));
      }
    if (!found) throw std::invalid_argument("--set '" + set + "': no parameter or state named '" + name + "'");
  }
  return o;
}

RunInputs resolve_inputs(const Kernel<double>& kernel, const Overrides& o) {
  const KernelInfo& info = kernel.info();
  RunInputs in;
  in.params = info.default_params;
  for (auto [i, v] : o.params) in.params[static_cast<std::size_t>(i)] = v;
  in.state.resize(static_cast<std::size_t>(info.n_states));
  kernel.initial_state(in.params.data(), in.state.data());
  for (auto [i, v] : o.states) in.state[static_cast<std::size_t>(i)] = v;
  return in;
}

}  // namespace taylorc::cli
