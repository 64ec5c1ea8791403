// Helpers of the generated-C++-against-interpreter tests: a kernel's tape at
// given inputs, and the cells in which two tapes differ.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "runtime/kernel/kernel.hpp"

namespace taylorc::kernel_tapes {

// Inputs with every branch and table segment set to something non-trivial.
template <class T>
struct Inputs {
  explicit Inputs(const KernelInfo& info, int branch)
      : params(info.default_params.begin(), info.default_params.end()),
        modes(info.default_modes.begin(), info.default_modes.end()),
        segments(info.tables.size() * kTableSegmentStride),
        branches(static_cast<std::size_t>(info.n_piecewise), branch) {
    for (std::size_t i = 0; i < segments.size(); ++i) segments[i] = T(0.125) * T(static_cast<int>(i) + 1);
    for (auto& m : modes) m += T(2);
  }
  StepInputs<T> at(T t) const {
    StepInputs<T> in;
    in.t = t;
    in.params = params.data();
    in.modes = modes.data();
    in.table_segments = segments.data();
    in.branches = branches.data();
    return in;
  }
  std::vector<T> params, modes, segments;
  std::vector<std::int32_t> branches;
};

template <class T>
std::vector<T> tape_of(const Kernel<T>& k, int order, T t, int branch) {
  const KernelInfo& info = k.info();
  const Inputs<T> inputs(info, branch);
  const std::vector<T>& params = inputs.params;
  std::vector<T> x(static_cast<std::size_t>(info.n_states));
  k.initial_state(params.data(), x.data());
  std::vector<T> tape(static_cast<std::size_t>(info.n_vars * (order + 1)), T(-1));
  for (int i = 0; i < info.n_states; ++i)
    tape[static_cast<std::size_t>(i * (order + 1))] = x[static_cast<std::size_t>(i)];
  k.jet(tape.data(), order, inputs.at(t));
  return tape;
}

// Cells whose values differ (value equality: long double's padding bytes
// are not part of the value; NaN in both is agreement).
template <class T>
std::size_t mismatches(const std::vector<T>& a, const std::vector<T>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] == b[i] || (a[i] != a[i] && b[i] != b[i]) ? 0u : 1u;
  return n;
}

// The cells of a tape at `order` that a kernel promises (runtime/kernel/kernel.hpp):
// the states, their derivatives, the outputs, the event and switching
// functions' rows. The straight-line C++ leaves the other rows' cells
// unspecified (they live in locals).
inline std::vector<bool> promised_cells(const KernelInfo& info, int order) {
  std::vector<bool> rows(static_cast<std::size_t>(info.n_vars), false);
  auto mark = [&](int v) {
    if (v >= 0 && v < info.n_vars) rows[static_cast<std::size_t>(v)] = true;
  };
  for (int v = 0; v < info.n_states; ++v) mark(v);
  for (int v : info.der_var) mark(v);
  for (int v : info.output_var) mark(v);
  for (const auto& e : info.events) mark(e.var);
  for (const auto& p : info.piecewise) mark(p.arg_var);
  for (const auto& t : info.tables) mark(t.arg_var);
  std::vector<bool> cells;
  for (bool r : rows) cells.insert(cells.end(), static_cast<std::size_t>(order + 1), r);
  return cells;
}

// mismatches() over the promised cells only.
template <class T>
std::size_t mismatches(const std::vector<T>& a, const std::vector<T>& b, const std::vector<bool>& cells) {
  std::vector<T> pa, pb;
  for (std::size_t i = 0; i < a.size() && i < cells.size(); ++i)
    if (cells[i]) {
      pa.push_back(a[i]);
      pb.push_back(b[i]);
    }
  return mismatches(pa, pb);
}

}  // namespace taylorc::kernel_tapes
