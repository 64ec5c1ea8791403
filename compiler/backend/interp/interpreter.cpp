#include "compiler/backend/interp/interpreter.hpp"

#include <algorithm>
#include <vector>

#include "compiler/backend/interp/coefficient.hpp"
#include "compiler/backend/kernel_info.hpp"

namespace taylorc {

namespace {

// The scalar interpreter's inputs (see coefficient.hpp).
template <class T>
struct ScalarEnv {
  const StepInputs<T>& in;
  T time() const { return in.t; }
  T scalar(const Scalar& s) const {
    switch (s.kind) {
      case Scalar::Kind::Const: return s.reciprocal ? T(1) / T(s.value) : T(s.value);
      case Scalar::Kind::Param: return in.params[s.index];
      case Scalar::Kind::Mode: return in.modes[s.index];
      case Scalar::Kind::TableSegment: return in.table_segments[s.index];
    }
    return T(0);
  }
  bool active(int guard, int branch) const { return in.branches[guard] == branch; }
  template <class Row>
  void select(const AuxVar& a, int k, T* w, Row&& row) const {
    w[k] = row(a.args[static_cast<std::size_t>(in.branches[a.index])])[k];
  }
};

}  // namespace

template <class T>
void interpret_jet(const Decomposition& d, T* tape, int order, const StepInputs<T>& in) {
  interp::run_jet(d, tape, order, ScalarEnv<T>{in}, in.skip_outputs != 0);
}

template <class T>
InterpretedKernel<T>::InterpretedKernel(LoweredModel lowered, KernelInfo info)
    : lowered_(std::move(lowered)), info_(std::move(info)) {}

template <class T>
void InterpretedKernel<T>::jet(T* tape, int order, const StepInputs<T>& in) const {
  interpret_jet(lowered_.dynamics, tape, order, in);
}

template <class T>
void InterpretedKernel<T>::initial_state(const T* params, T* x) const {
  const Decomposition& d = lowered_.initial;
  std::vector<T> tape(static_cast<std::size_t>(d.n_vars()));
  std::vector<T> modes(info_.default_modes.begin(), info_.default_modes.end());
  StepInputs<T> in;
  in.params = params;
  in.modes = modes.data();
  interpret_jet(d, tape.data(), 0, in);
  for (std::size_t i = 0; i < d.output_var.size(); ++i) x[i] = tape[static_cast<std::size_t>(d.output_var[i])];
}

template <class T>
void InterpretedKernel<T>::action_values(const T* x, const StepInputs<T>& in, T* out) const {
  const Decomposition& d = lowered_.actions;
  std::vector<T> tape(static_cast<std::size_t>(d.n_vars()));
  std::copy(x, x + d.n_states, tape.begin());
  interpret_jet(d, tape.data(), 0, in);
  for (std::size_t i = 0; i < d.output_var.size(); ++i) out[i] = tape[static_cast<std::size_t>(d.output_var[i])];
}

template <class T>
std::unique_ptr<InterpretedKernel<T>> make_interpreter(const model::Model& m) {
  LoweredModel lowered = decompose(m);
  KernelInfo info = make_kernel_info(m, lowered.dynamics);
  return std::make_unique<InterpretedKernel<T>>(std::move(lowered), std::move(info));
}

#define TAYLORC_INSTANTIATE(T)                                                         \
  template void interpret_jet<T>(const Decomposition&, T*, int, const StepInputs<T>&); \
  template class InterpretedKernel<T>;                                                 \
  template std::unique_ptr<InterpretedKernel<T>> make_interpreter<T>(const model::Model&);

TAYLORC_INSTANTIATE(double)
TAYLORC_INSTANTIATE(long double)
#ifdef TAYLORC_HAS_FLOAT128
TAYLORC_INSTANTIATE(__float128)
#endif
#undef TAYLORC_INSTANTIATE

}  // namespace taylorc
