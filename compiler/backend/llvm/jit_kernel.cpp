#include "compiler/backend/llvm/jit_kernel.hpp"

#include <stdexcept>
#include <string>

#include "compiler/backend/llvm/jit.hpp"

namespace taylorc::llvm_backend {

CompiledCode::CompiledCode() = default;
CompiledCode::~CompiledCode() = default;
CompiledCode::CompiledCode(CompiledCode&&) noexcept = default;
CompiledCode& CompiledCode::operator=(CompiledCode&&) noexcept = default;

const CompiledCode& LazyCode::get() const {
  std::call_once(once_, [this] { code_ = build_(); });
  return *code_;
}

}  // namespace taylorc::llvm_backend

namespace taylorc {

template <class T>
JitKernel<T>::JitKernel(std::shared_ptr<const llvm_backend::CompiledCode> code, KernelInfo info, JitStats stats)
    : code_(std::move(code)),
      info_(std::move(info)),
      stats_(stats),
      default_modes_(info_.default_modes.begin(), info_.default_modes.end()),
      jet_(reinterpret_cast<JetFn>(code_->jet)),
      jet_order0_(reinterpret_cast<JetFn>(code_->jet_order0)),
      initial_(reinterpret_cast<InitialFn>(code_->initial_state)),
      actions_(reinterpret_cast<ActionsFn>(code_->action_values)) {}

template <class T>
void JitKernel<T>::jet(T* tape, int order, const StepInputs<T>& in) const {
  if (order < 0) throw std::invalid_argument("taylorc: jet order must be >= 0, got " + std::to_string(order));
  if (code_->shape == JitShape::Compact || order == code_->order) return jet_(tape, order, &in);
  if (order == 0 && jet_order0_) return jet_order0_(tape, order, &in);
  if (code_->fallback) return reinterpret_cast<JetFn>(code_->fallback->get().jet)(tape, order, &in);
  throw std::invalid_argument("taylorc: JIT kernel of model '" + info_.model_name +
                              "' was compiled unrolled for order " + std::to_string(code_->order) +
                              " without compact fallback; called with order " + std::to_string(order));
}

template <class T>
void JitKernel<T>::initial_state(const T* params, T* x) const {
  initial_(params, default_modes_.data(), x);
}

template <class T>
void JitKernel<T>::action_values(const T* x, const StepInputs<T>& in, T* out) const {
  actions_(x, &in, out);
}

template class JitKernel<double>;
template class JitKernel<long double>;

}  // namespace taylorc
