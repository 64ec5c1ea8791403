// Adapts a generated model (a struct of static templates, see the C++
// backend) to the Kernel interface. One virtual call per jet, none inside.
#pragma once

#include "runtime/kernel/kernel.hpp"

namespace taylorc {

template <class Model, class T>
class StaticKernel final : public Kernel<T> {
 public:
  const KernelInfo& info() const override { return Model::info(); }
  void jet(T* tape, int order, const StepInputs<T>& in) const override { Model::jet(tape, order, in); }
  void initial_state(const T* params, T* x) const override { Model::initial_state(params, x); }
  void action_values(const T* x, const StepInputs<T>& in, T* out) const override { Model::action_values(x, in, out); }
};

}  // namespace taylorc
