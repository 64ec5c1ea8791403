// A Kernel<T> running JIT-compiled code. The compiled code is shared by every
// kernel made from the same decomposition and options (the in-memory cache
// hands out the same CompiledCode); each kernel adds its model's KernelInfo.
//
// Thread-safe: after construction a kernel only calls immutable machine code
// through function pointers.
#pragma once

#include <memory>
#include <vector>

#include "compiler/backend/llvm/jit_options.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc::llvm_backend {

class LinkedObject;

// Machine code in memory and its entry points (see ir_emitter.hpp).
struct CompiledCode {
  std::unique_ptr<LinkedObject> object;
  void* jet = nullptr;
  void* jet_any_order = nullptr;  // Unrolled with compact fallback
  void* initial_state = nullptr;
  void* action_values = nullptr;
  JitShape shape = JitShape::Compact;
  int order = -1;  // Unrolled: the only order `jet` computes
  std::size_t ir_instructions = 0;
  std::size_t object_bytes = 0;

  CompiledCode();
  ~CompiledCode();
  CompiledCode(CompiledCode&&) noexcept;
  CompiledCode& operator=(CompiledCode&&) noexcept;
};

}  // namespace taylorc::llvm_backend

namespace taylorc {

template <class T>
class JitKernel final : public Kernel<T> {
 public:
  JitKernel(std::shared_ptr<const llvm_backend::CompiledCode> code, KernelInfo info, JitStats stats);

  const KernelInfo& info() const override { return info_; }
  // Compact: any order >= 0. Unrolled: the compiled order, other orders via
  // the compact fallback or std::invalid_argument if it was not compiled.
  void jet(T* tape, int order, const StepInputs<T>& in) const override;
  void initial_state(const T* params, T* x) const override;
  void action_values(const T* x, const StepInputs<T>& in, T* out) const override;

  const JitStats& stats() const { return stats_; }

 private:
  using JetFn = void (*)(T*, int, const StepInputs<T>*);
  using InitialFn = void (*)(const T*, const T*, T*);
  using ActionsFn = void (*)(const T*, const StepInputs<T>*, T*);

  std::shared_ptr<const llvm_backend::CompiledCode> code_;
  KernelInfo info_;
  JitStats stats_;
  std::vector<T> default_modes_;
  JetFn jet_;
  JetFn jet_any_order_;
  InitialFn initial_;
  ActionsFn actions_;
};

extern template class JitKernel<double>;
extern template class JitKernel<long double>;

}  // namespace taylorc
