// Checks of numeric command-line options shared by `taylorc` and `reentry`,
// with messages a new user can act on ("--tol: must be > 0, got 0") instead
// of CLI11's PositiveNumber range, which prints DBL_MAX with all its 309
// digits. Each is a CLI11 validator run on the option's text before
// conversion; nan and inf never pass.
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace taylorc::cli_checks {

// The rounding unit of double, 2^-53: a relative tolerance below it asks for
// more than any step in double can deliver.
inline constexpr double kDoubleRoundingUnit = DBL_EPSILON / 2;

// `text` as a finite double (the whole text), or false.
inline bool finite_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(out);
}

inline std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Why `text` is not a valid relative tolerance in double, or empty.
inline std::string tolerance_problem(const std::string& text) {
  double v = 0;
  if (!finite_number(text, v)) return "must be a finite number, got '" + text + "'";
  if (!(v > 0)) return "must be > 0, got " + text;
  if (v < kDoubleRoundingUnit)
    return text + " is below the rounding unit of double (" + short_number(kDoubleRoundingUnit) +
           "): no step can be that accurate";
  return {};
}

// A relative (and absolute) tolerance of a double-precision integration.
inline CLI::Validator tolerance() {
  return CLI::Validator([](std::string& s) { return tolerance_problem(s); }, "TOL > 0", "TOLERANCE");
}

inline CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& s) {
        double v = 0;
        if (!finite_number(s, v)) return "must be a finite number, got '" + s + "'";
        return v > 0 ? std::string() : "must be > 0, got " + s;
      },
      "> 0", "POSITIVE");
}

inline CLI::Validator non_negative() {
  return CLI::Validator(
      [](std::string& s) {
        double v = 0;
        if (!finite_number(s, v)) return "must be a finite number, got '" + s + "'";
        return v >= 0 ? std::string() : "must be >= 0, got " + s;
      },
      ">= 0", "NON_NEGATIVE");
}

inline CLI::Validator finite() {
  return CLI::Validator(
      [](std::string& s) {
        double v = 0;
        return finite_number(s, v) ? std::string() : "must be a finite number, got '" + s + "'";
      },
      "finite", "FINITE");
}

// How many samples a grid of spacing `dt` over a span of `span` has; throws
// std::invalid_argument naming `option` beyond `limit` (a typo such as
// 1e-30 would otherwise fill the memory, or overflow an int).
inline double grid_points(double span, double dt, const std::string& option, double limit = 1e8) {
  const double n = std::floor(std::fabs(span) / dt + 1e-9) + 1;
  if (!(n <= limit))
    throw std::invalid_argument(option + " " + short_number(dt) + " gives " + short_number(n) +
                                " grid points, more than " + short_number(limit));
  return n;
}

}  // namespace taylorc::cli_checks
