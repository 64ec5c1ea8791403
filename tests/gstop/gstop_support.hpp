// Helpers of the G-stop tests: models from source text through the
// interpreter, integrators with a tolerance, the event log as (name, t).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/discontinuous_models.hpp"

namespace taylorc::gstop_test {

using testing::kernel_from;

template <class T = double>
TaylorOptions<T> tolerance(T tol) {
  TaylorOptions<T> o;
  o.tol_abs = o.tol_rel = tol;
  return o;
}

struct Logged {
  std::string name;
  double t;
  EventKind kind;
};

template <class T>
std::vector<Logged> log_of(const TaylorIntegrator<T>& ti) {
  std::vector<Logged> out;
  for (const auto& r : ti.event_log()) out.push_back({ti.event_name(r), static_cast<double>(r.t), r.kind});
  return out;
}

// Times of the log entries with this name.
template <class T>
std::vector<double> times_of(const TaylorIntegrator<T>& ti, const std::string& name) {
  std::vector<double> out;
  for (const auto& r : ti.event_log())
    if (ti.event_name(r) == name) out.push_back(static_cast<double>(r.t));
  return out;
}

inline std::string names(const std::vector<Logged>& log) {
  std::string s;
  for (const auto& e : log) s += (s.empty() ? "" : " ") + e.name + "@" + std::to_string(e.t);
  return s;
}

inline double relative_error(double x, double ref) { return std::abs(x - ref) / std::abs(ref); }

}  // namespace taylorc::gstop_test
