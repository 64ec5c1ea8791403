// Helpers of the sensitivity tests: augmented models from source text,
// flights through the interpreter in any precision, S as a matrix.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "compiler/sensitivity/augment.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/sensitivity/sensitivities.hpp"

namespace taylorc::sensitivity_test {

inline model::Model augmented(const std::string& source, const std::vector<std::string>& wrt) {
  return sensitivity::augment(load_model_string(source), wrt);
}

template <class T = double>
std::shared_ptr<const Kernel<T>> interpreter(const std::string& source, const std::vector<std::string>& wrt = {}) {
  return make_interpreter<T>(augmented(source, wrt));
}

template <class T>
TaylorOptions<T> tolerance(T tol) {
  TaylorOptions<T> o;
  o.tol_abs = o.tol_rel = tol;
  return o;
}

// One flight from t = 0 to t_end (or a stopping event) with the model's
// defaults, parameters `params` (empty: defaults) and initial state x0
// (empty: the model's). Returns the final state; `t_final` the time.
template <class T>
Vector<T> fly(const Kernel<T>& k, T t_end, T tol, const std::vector<T>& params = {}, const std::vector<T>& x0 = {},
              T* t_final = nullptr, bool jumps = true) {
  TaylorOptions<T> o = tolerance<T>(tol);
  o.events.sensitivity_jumps = jumps;
  TaylorIntegrator<T> ti(k, o);
  std::vector<T> p = params;
  if (p.empty())
    for (double d : k.info().default_params) p.push_back(T(d));
  ti.set_params(std::vector<T>(p));
  Vector<T> x(k.info().n_states);
  k.initial_state(p.data(), x.data());
  for (std::size_t i = 0; i < x0.size(); ++i) x[static_cast<Eigen::Index>(i)] = x0[i];
  ti.set_state(x);
  const auto r = ti.propagate_until(t_end);
  EXPECT_TRUE(r.status == IntegratorStatus::Success || r.status == IntegratorStatus::Stopped) << to_string(r.status);
  if (t_final) *t_final = ti.time();
  return ti.state();
}

// A number for RecordProperty (std::to_string prints 1e-12 as 0.000000).
inline std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

inline double rel(double x, double ref) { return std::abs(x - ref) / std::max(1e-300, std::abs(ref)); }

}  // namespace taylorc::sensitivity_test
