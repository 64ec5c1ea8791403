#include "apps/reentry/option_checks.hpp"

#include "apps/reentry/csv.hpp"

namespace taylorc::reentry {

std::vector<double> parse_positive_list(const std::string& option, const std::string& text) {
  std::vector<double> out;
  for (const std::string& field : split_commas(text)) {
    double v = 0;
    if (!parse_number(field, v)) throw std::invalid_argument(option + ": '" + field + "' is not a number");
    require_positive(option, v);
    out.push_back(v);
  }
  return out;
}

}  // namespace taylorc::reentry
