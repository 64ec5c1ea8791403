// Shared helpers of the LLVM backend tests: running a kernel from a model's
// initial state and comparing tapes coefficient by coefficient.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "compiler/backend/llvm/jit_options.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc::test {

inline std::string model_path(const std::string& stem) { return std::string(TAYLORC_MODELS_DIR) + "/" + stem + ".ode"; }

// Every shipped model, models/*.ode, by stem.
inline std::vector<std::string> shipped_models() {
  std::vector<std::string> stems;
  for (const auto& e : std::filesystem::directory_iterator(TAYLORC_MODELS_DIR))
    if (e.path().extension() == ".ode") stems.push_back(e.path().stem().string());
  std::sort(stems.begin(), stems.end());
  return stems;
}

// In-process only: tests that do not test the disk cache leave no files.
inline JitOptions memory_only(JitShape shape, int order) {
  JitOptions o;
  o.shape = shape;
  o.order = order;
  o.use_disk_cache = false;
  return o;
}

// Runtime inputs of a kernel: its defaults, plus room for tables/branches.
template <class T>
struct Inputs {
  std::vector<T> params, modes, tables;
  std::vector<std::int32_t> branches;

  explicit Inputs(const KernelInfo& info)
      : params(info.default_params.begin(), info.default_params.end()),
        modes(info.default_modes.begin(), info.default_modes.end()),
        tables(info.table_names.size() * kTableSegmentStride, T(0)),
        branches(static_cast<std::size_t>(info.n_piecewise), 0) {}

  StepInputs<T> step(T t) const {
    StepInputs<T> in;
    in.t = t;
    in.params = params.data();
    in.modes = modes.data();
    in.table_segments = tables.data();
    in.branches = branches.data();
    return in;
  }
};

// The full tape from the model's initial state at time t.
template <class T>
std::vector<T> tape_of(const Kernel<T>& k, int order, T t, const Inputs<T>& inputs) {
  const KernelInfo& info = k.info();
  std::vector<T> x(static_cast<std::size_t>(info.n_states));
  k.initial_state(inputs.params.data(), x.data());
  std::vector<T> tape(static_cast<std::size_t>(info.n_vars * (order + 1)), T(-1));
  for (int i = 0; i < info.n_states; ++i)
    tape[static_cast<std::size_t>(i * (order + 1))] = x[static_cast<std::size_t>(i)];
  k.jet(tape.data(), order, inputs.step(t));
  return tape;
}

// Inputs as an integrator would set them at the initial state: each
// piecewise definition on the branch its argument selects (iterated, since
// arguments may depend on other piecewise values). Tables stay zero.
template <class T>
Inputs<T> settled_inputs(const Kernel<T>& k, T t) {
  const KernelInfo& info = k.info();
  Inputs<T> in(info);
  for (int iter = 0; iter < 20; ++iter) {
    const auto tape = tape_of(k, 0, t, in);
    bool changed = false;
    for (std::size_t i = 0; i < info.piecewise.size(); ++i) {
      const auto& pw = info.piecewise[i];
      const double arg = static_cast<double>(tape[static_cast<std::size_t>(pw.arg_var)]);
      const auto b = static_cast<std::int32_t>(std::upper_bound(pw.breakpoints.begin(), pw.breakpoints.end(), arg) -
                                               pw.breakpoints.begin());
      changed = changed || b != in.branches[i];
      in.branches[i] = b;
    }
    if (!changed) break;
  }
  return in;
}

template <class T>
std::vector<T> tape_of(const Kernel<T>& k, int order, T t = T(0.375)) {
  return tape_of(k, order, t, settled_inputs(k, t));
}

struct TapeComparison {
  std::size_t coefficients = 0;
  std::size_t bitwise_equal = 0;  // value equality (long double padding ignored; NaN equals NaN)
  std::size_t nan = 0;            // coefficients NaN in both
  double worst = 0.0;             // max |a - b| / (largest |b| of the row)
};

// Coefficient-wise comparison with a floor for coefficients near zero: the
// error is relative to the largest coefficient of the same row.
template <class T>
TapeComparison compare_tapes(const std::vector<T>& a, const std::vector<T>& b, int n_vars, int order) {
  TapeComparison c;
  const auto stride = static_cast<std::size_t>(order + 1);
  for (std::size_t v = 0; v < static_cast<std::size_t>(n_vars); ++v) {
    // Rows of inactive piecewise branches are unspecified (AuxVar::guard):
    // the reference `b` (the interpreter) skips them, leaving tape_of's fill.
    bool untouched = true;
    for (std::size_t k = 0; k < stride; ++k) untouched = untouched && b[v * stride + k] == T(-1);
    if (untouched) continue;
    long double row_max = 0;
    for (std::size_t k = 0; k < stride; ++k)
      row_max = std::max(row_max, std::fabs(static_cast<long double>(b[v * stride + k])));
    for (std::size_t k = 0; k < stride; ++k) {
      const std::size_t i = v * stride + k;
      ++c.coefficients;
      const bool both_nan = std::isnan(a[i]) && std::isnan(b[i]);
      c.nan += both_nan ? 1u : 0u;
      if (a[i] == b[i] || both_nan) {
        ++c.bitwise_equal;
        continue;
      }
      const long double err = std::fabs(static_cast<long double>(a[i]) - static_cast<long double>(b[i]));
      const double rel =
          (row_max > 0 && std::isfinite(static_cast<double>(err))) ? static_cast<double>(err / row_max) : INFINITY;
      c.worst = std::max(c.worst, rel);
    }
  }
  return c;
}

}  // namespace taylorc::test
