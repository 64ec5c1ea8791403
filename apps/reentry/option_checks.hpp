// Checks of numeric command-line values, one line each, naming the option
// (std::invalid_argument, which main() reports as "reentry: error: ..."
// with exit code 2). For every reentry command's options.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace taylorc::reentry {

inline std::string option_value_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// v finite and > 0.
inline void require_positive(const std::string& option, double v) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(option + " must be > 0 (got " + option_value_text(v) + ")");
}

// v finite and >= lo.
inline void require_at_least(const std::string& option, double v, double lo) {
  if (!(v >= lo) || !std::isfinite(v))
    throw std::invalid_argument(option + " must be >= " + option_value_text(lo) + " (got " + option_value_text(v) +
                                ")");
}

// lo <= v <= hi.
inline void require_in_range(const std::string& option, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi))
    throw std::invalid_argument(option + " must be in [" + option_value_text(lo) + ", " + option_value_text(hi) +
                                "] (got " + option_value_text(v) + ")");
}

// "a,b,c" -> {"a", "b", "c"} (empty fields kept: the caller rejects them).
inline std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out(1);
  for (char c : text) {
    if (c == ',') out.emplace_back();
    else out.back() += c;
  }
  return out;
}

// --batch: "auto" -> 0, "1", "2", "4", "8" -> the lane count.
inline int parse_batch_option(const std::string& text) {
  if (text == "auto") return 0;
  if (text == "1" || text == "2" || text == "4" || text == "8") return std::stoi(text);
  throw std::invalid_argument("--batch: '" + text + "' (auto, 1, 2, 4 or 8)");
}

// "1e-6,1e-8" -> {1e-6, 1e-8}, each a number > 0 (e.g. --tols).
std::vector<double> parse_positive_list(const std::string& option, const std::string& text);

}  // namespace taylorc::reentry
