// The reference interpreter: executes a decomposition row by row, order by
// order, with no code generation. It is the oracle the generated C++ and the
// LLVM JIT are tested against.
#pragma once

#include <memory>

#include "compiler/decompose/decomposition.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc {

// Fills `tape` for decomposition `d` (see runtime/kernel/kernel.hpp).
template <class T>
void interpret_jet(const Decomposition& d, T* tape, int order, const StepInputs<T>& in);

template <class T>
class InterpretedKernel final : public Kernel<T> {
 public:
  InterpretedKernel(LoweredModel lowered, KernelInfo info);

  const KernelInfo& info() const override { return info_; }
  void jet(T* tape, int order, const StepInputs<T>& in) const override;
  void initial_state(const T* params, T* x) const override;
  void action_values(const T* x, const StepInputs<T>& in, T* out) const override;

  const LoweredModel& lowered() const { return lowered_; }

 private:
  LoweredModel lowered_;
  KernelInfo info_;
};

// Decomposes `m` and wraps it in an interpreter.
template <class T>
std::unique_ptr<InterpretedKernel<T>> make_interpreter(const model::Model& m);

}  // namespace taylorc
