#include "compiler/backend/interp/interpreter.hpp"

#include <algorithm>
#include <vector>

#include "compiler/backend/kernel_info.hpp"
#include "runtime/kernel/recurrences.hpp"

namespace taylorc {

namespace {

template <class T>
T scalar_value(const Scalar& s, const StepInputs<T>& in) {
  switch (s.kind) {
    case Scalar::Kind::Const: return s.reciprocal ? T(1) / T(s.value) : T(s.value);
    case Scalar::Kind::Param: return in.params[s.index];
    case Scalar::Kind::Mode: return in.modes[s.index];
    case Scalar::Kind::TableSegment: return in.table_segments[s.index];
  }
  return T(0);
}

// The k-th coefficient of row v (pairs: both rows).
template <class T>
void coefficient(const Decomposition& d, int v, T* tape, int stride, int k, const StepInputs<T>& in) {
  const AuxVar& a = d.var(v);
  if (a.guard >= 0 && in.branches[a.guard] != a.guard_branch) return;  // an inactive branch
  auto row = [&](int r) { return tape + static_cast<std::ptrdiff_t>(r) * stride; };
  auto arg = [&](std::size_t i) { return row(a.args[i]); };
  T* w = row(v);
  switch (a.op) {
    case AuxOp::Time: w[k] = rec::time(in.t, k); return;
    case AuxOp::FromScalar: w[k] = rec::from_scalar(scalar_value(a.scalar, in), k); return;
    case AuxOp::Add: w[k] = rec::add(arg(0), arg(1), k); return;
    case AuxOp::AddScalar: w[k] = rec::add_scalar(arg(0), scalar_value(a.scalar, in), k); return;
    case AuxOp::Sub: w[k] = rec::sub(arg(0), arg(1), k); return;
    case AuxOp::SubScalar: w[k] = rec::sub_scalar(arg(0), scalar_value(a.scalar, in), k); return;
    case AuxOp::ScalarSub: w[k] = rec::scalar_sub(scalar_value(a.scalar, in), arg(0), k); return;
    case AuxOp::Neg: w[k] = rec::neg(arg(0), k); return;
    case AuxOp::Mul: w[k] = rec::mul(arg(0), arg(1), k); return;
    case AuxOp::Scale: w[k] = rec::scale(arg(0), arg(1), k); return;
    case AuxOp::MulScalar: w[k] = rec::mul_scalar(arg(0), scalar_value(a.scalar, in), k); return;
    case AuxOp::Div: w[k] = rec::div(arg(0), arg(1), w, k); return;
    case AuxOp::DivScalar: w[k] = rec::div_scalar(arg(0), scalar_value(a.scalar, in), k); return;
    case AuxOp::ScalarDiv: w[k] = rec::scalar_div(scalar_value(a.scalar, in), arg(0), w, k); return;
    case AuxOp::Square: w[k] = rec::square(arg(0), k); return;
    case AuxOp::Pow: w[k] = rec::pow(arg(0), T(a.exponent), w, k); return;
    case AuxOp::Sqrt: w[k] = rec::sqrt(arg(0), w, k); return;
    case AuxOp::Exp: w[k] = rec::exp(arg(0), w, k); return;
    case AuxOp::Log: w[k] = rec::log(arg(0), w, k); return;
    case AuxOp::Sin: rec::sin_cos(arg(0), w, row(a.partner), k); return;
    case AuxOp::Sinh: rec::sinh_cosh(arg(0), w, row(a.partner), k); return;
    case AuxOp::Cos:
    case AuxOp::Cosh: return;  // computed with its partner
    case AuxOp::Asin: w[k] = rec::asin(arg(0), arg(1), w, k); return;
    case AuxOp::Acos: w[k] = rec::acos(arg(0), arg(1), w, k); return;
    case AuxOp::Atan: w[k] = rec::atan(arg(0), arg(1), w, k); return;
    case AuxOp::Atan2: w[k] = rec::atan2(arg(0), arg(1), arg(2), w, k); return;
    case AuxOp::AngleWrap: w[k] = rec::angle_wrap(arg(0), k); return;
    case AuxOp::Select: w[k] = arg(static_cast<std::size_t>(in.branches[a.index]))[k]; return;
  }
}

}  // namespace

template <class T>
void interpret_jet(const Decomposition& d, T* tape, int order, const StepInputs<T>& in) {
  const int stride = order + 1;
  for (int k = 0; k <= order; ++k) {
    for (int v = d.n_states; v < d.n_step_vars; ++v) coefficient(d, v, tape, stride, k, in);
    if (k == order) break;
    // Eq. 21: (x)_{k+1} = (f)_k / (k + 1).
    for (int i = 0; i < d.n_states; ++i)
      tape[i * stride + k + 1] = tape[d.der_var[static_cast<std::size_t>(i)] * stride + k] / T(k + 1);
  }
  // The rows only outputs need depend on nothing after them: all orders at once.
  if (in.skip_outputs) return;
  for (int k = 0; k <= order; ++k)
    for (int v = d.n_step_vars; v < d.n_vars(); ++v) coefficient(d, v, tape, stride, k, in);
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
