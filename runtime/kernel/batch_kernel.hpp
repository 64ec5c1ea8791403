// The kernel ABI with lanes: one call computes the Taylor coefficients of W
// independent trajectories of one model (W = 1, 2, 4, 8: the doubles of a
// SIMD register). Lane j of every array is trajectory j.
//
// The batch tape is the scalar tape (kernel.hpp) with every coefficient
// widened to W lanes, lane-minor:
//
//     tape[(v * (order + 1) + k) * W + j] = (u_v)_k of lane j
//
// and the per-step inputs likewise, input-major, lane-minor:
//
//     t[j], params[p * W + j], modes[m * W + j], branches[b * W + j],
//     table_segments[(table * kTableSegmentStride + c) * W + j]
//
// Contract of every backend: lane j of the tape equals, bit for bit, the
// scalar kernel's tape for lane j's state and inputs (rows a lane's
// branches do not need, see AuxVar::guard, are unspecified in both).
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "runtime/kernel/kernel.hpp"

namespace taylorc {

template <class T>
struct BatchInputs {
  const T* t = nullptr;  // [W]
  const T* params = nullptr;
  const T* modes = nullptr;
  const T* table_segments = nullptr;
  const std::int32_t* branches = nullptr;
  // As StepInputs::skip_outputs, for every lane.
  std::int32_t skip_outputs = 0;
};

template <class T>
class BatchKernel {
 public:
  virtual ~BatchKernel() = default;
  virtual const KernelInfo& info() const = 0;
  // W, the lanes per coefficient.
  virtual int width() const = 0;
  // Fills every lane of the tape up to `order` (the caller writes each lane's
  // order-0 state coefficients). Thread-safe as Kernel::jet.
  virtual void jet(T* tape, int order, const BatchInputs<T>& in) const = 0;
  // The same model, one trajectory (initial states, event actions, and the
  // reference every lane must equal).
  virtual const Kernel<T>& scalar() const = 0;
};

// Storage for batch tapes and inputs, aligned to a cache line: a lane
// vector (W doubles, 32 bytes at W = 4) then never straddles two lines,
// which a plain std::vector<double> (16-byte aligned) makes every other
// vector of the tape do (a split load or store per coefficient).
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, kAlign); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const noexcept {
    return true;
  }
};
template <class T>
using BatchVector = std::vector<T, CacheLineAllocator<T>>;

// Index of coefficient k of row v, lane j.
inline std::size_t batch_index(int v, int k, int order, int width, int lane) {
  return (static_cast<std::size_t>(v) * static_cast<std::size_t>(order + 1) + static_cast<std::size_t>(k)) *
             static_cast<std::size_t>(width) +
         static_cast<std::size_t>(lane);
}

namespace detail {
// W known at compile time (W > 0): the strided copy unrolls to a load and a
// store per coefficient (a lane's step reads its rows every step: in a
// HORUS campaign the copy with a run-time stride was ~8 % of the CPU time).
template <int W, class T>
void gather_rows(const T* batch, const std::vector<int>& rows, std::size_t n, std::size_t w, int lane, T* scalar) {
  const std::size_t stride = W > 0 ? static_cast<std::size_t>(W) : w;
  for (int v : rows) {
    const T* src = batch + static_cast<std::size_t>(v) * n * stride + static_cast<std::size_t>(lane);
    T* dst = scalar + static_cast<std::size_t>(v) * n;
    for (std::size_t k = 0; k < n; ++k) dst[k] = src[k * stride];
  }
}
}  // namespace detail

// Copies the given rows of one lane of a batch tape into a scalar tape.
template <class T>
void gather_rows(const T* batch, const std::vector<int>& rows, int order, int width, int lane, T* scalar) {
  const std::size_t n = static_cast<std::size_t>(order + 1), w = static_cast<std::size_t>(width);
  switch (width) {
    case 2: return detail::gather_rows<2>(batch, rows, n, w, lane, scalar);
    case 4: return detail::gather_rows<4>(batch, rows, n, w, lane, scalar);
    case 8: return detail::gather_rows<8>(batch, rows, n, w, lane, scalar);
    default: return detail::gather_rows<0>(batch, rows, n, w, lane, scalar);
  }
}

}  // namespace taylorc
