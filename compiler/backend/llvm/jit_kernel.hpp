// A Kernel<T> running JIT-compiled code. The compiled code is shared by every
// kernel made from the same decomposition and options (the in-memory cache
// hands out the same CompiledCode); each kernel adds its model's KernelInfo.
//
// Thread-safe: after construction a kernel only calls immutable machine code
// through function pointers.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "compiler/backend/llvm/jit_options.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc::llvm_backend {

class LinkedObject;
struct CompiledCode;

// The compact code an unrolled kernel runs for the other orders, compiled
// (or loaded from the caches) on the first such call, not with the unrolled
// code: most runs never ask for another order, and compiling it cold was
// ~30 % of a big model's unrolled compile. Thread-safe; a failed build is
// retried by the next call.
class LazyCode {
 public:
  using Build = std::function<std::shared_ptr<const CompiledCode>()>;
  explicit LazyCode(Build build) : build_(std::move(build)) {}
  const CompiledCode& get() const;

 private:
  Build build_;
  mutable std::once_flag once_;
  mutable std::shared_ptr<const CompiledCode> code_;
};

// Machine code in memory and its entry points (see ir_emitter.hpp).
struct CompiledCode {
  std::unique_ptr<LinkedObject> object;
  void* jet = nullptr;
  void* jet_order0 = nullptr;          // Unrolled: order 0
  std::shared_ptr<LazyCode> fallback;  // Unrolled with compact fallback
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
  // Compact: any order >= 0. Unrolled: the compiled order and order 0, other
  // orders via the compact fallback (compiled on the first such call) or std::invalid_argument if it was not compiled.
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
  JetFn jet_order0_;
  InitialFn initial_;
  ActionsFn actions_;
};

extern template class JitKernel<double>;
extern template class JitKernel<long double>;

}  // namespace taylorc
