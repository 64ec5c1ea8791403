// The batch interpreter: the reference interpreter on W lanes (any W from 1
// to kMaxBatchWidth), the oracle the JIT's batch kernels are tested against.
// It runs the scalar recurrences lane by lane (runtime/kernel/lanes.hpp), so
// lane j equals the scalar interpreter at lane j's inputs bit for bit.
#pragma once

#include <memory>

#include "compiler/backend/interp/interpreter.hpp"
#include "runtime/kernel/batch_kernel.hpp"

namespace taylorc {

inline constexpr int kMaxBatchWidth = 8;

// Fills the batch tape for decomposition `d` (see batch_kernel.hpp);
// std::invalid_argument unless 1 <= width <= kMaxBatchWidth.
template <class T>
void interpret_batch_jet(const Decomposition& d, int width, T* tape, int order, const BatchInputs<T>& in);

template <class T>
class InterpretedBatchKernel final : public BatchKernel<T> {
 public:
  InterpretedBatchKernel(std::shared_ptr<const InterpretedKernel<T>> scalar, int width);

  const KernelInfo& info() const override { return scalar_->info(); }
  int width() const override { return width_; }
  void jet(T* tape, int order, const BatchInputs<T>& in) const override;
  const Kernel<T>& scalar() const override { return *scalar_; }

 private:
  std::shared_ptr<const InterpretedKernel<T>> scalar_;
  int width_;
};

template <class T>
std::unique_ptr<InterpretedBatchKernel<T>> make_batch_interpreter(const model::Model& m, int width);

}  // namespace taylorc
