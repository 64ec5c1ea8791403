// VecLanes<W>: W doubles of one batch coefficient in a GCC/Clang vector
// (vector_size(8 W)), the value type of the generated C++ batch kernels
// (compiler/backend/cpp/batch_emit_cpp.hpp). The arithmetic is the
// vector's, lane by lane IEEE (+ - * /, no FMA contraction in the kernels'
// flags; math::mul_add is the fused multiply-add of every lane, as
// std::fma is the scalar kernel's); the elementary functions are the C library's, called lane by lane
// as the scalar kernels call them. So the recurrences of recurrences.hpp run
// on VecLanes give every lane the scalar kernel's numbers, bit for bit.
//
// Layout: exactly W consecutive doubles with the alignment of a double, so
// a batch tape (batch_kernel.hpp) is an array of VecLanes wherever it was
// allocated. Include it before runtime/kernel/recurrences.hpp (the
// generated batch source does): the recurrences find math::sqrt and friends
// for VecLanes only if declared before their templates (else the batch
// code does not compile; it cannot pick a wrong overload).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "runtime/kernel/scalar_math.hpp"
#if defined(__FMA__)
#include <immintrin.h>
#endif

namespace taylorc {

namespace simd_detail {
// The vector types of each width (GCC takes vector_size only on
// non-dependent typedefs). aligned(8): a vector may sit anywhere a double
// may (unaligned loads); masks and branch numbers likewise.
#define TAYLORC_SIMD_TYPES(W)                                                \
  typedef double F##W __attribute__((vector_size(8 * W), aligned(8)));       \
  typedef std::int64_t M##W __attribute__((vector_size(8 * W), aligned(8))); \
  typedef std::int32_t I##W __attribute__((vector_size(4 * W), aligned(4))); \
  template <>                                                                \
  struct Types<W> {                                                          \
    using F = F##W;                                                          \
    using M = M##W;                                                          \
    using I = I##W;                                                          \
  };
template <int W>
struct Types;
TAYLORC_SIMD_TYPES(1)
TAYLORC_SIMD_TYPES(2)
TAYLORC_SIMD_TYPES(4)
TAYLORC_SIMD_TYPES(8)
#undef TAYLORC_SIMD_TYPES
}  // namespace simd_detail

template <int W>
struct VecLanes {
  static_assert(W == 1 || W == 2 || W == 4 || W == 8, "a vector of 1, 2, 4 or 8 doubles");
  using Vec = typename simd_detail::Types<W>::F;
  Vec v;

  VecLanes() = default;
  // A constant in every lane (the recurrences' T(0), T(k), ...).
  template <class A>
  requires std::is_arithmetic_v<A>
  explicit VecLanes(A a) {
    for (int j = 0; j < W; ++j) v[j] = static_cast<double>(a);  // (0 + a would turn -0 into +0)
  }

  // Lane j at p[j].
  static VecLanes load(const double* p) {
    VecLanes r;
    std::memcpy(&r.v, p, sizeof r.v);
    return r;
  }

  VecLanes& operator+=(const VecLanes& b) {
    v += b.v;
    return *this;
  }
};

template <int W>
inline VecLanes<W> operator+(const VecLanes<W>& a, const VecLanes<W>& b) {
  VecLanes<W> r;
  r.v = a.v + b.v;
  return r;
}
template <int W>
inline VecLanes<W> operator-(const VecLanes<W>& a, const VecLanes<W>& b) {
  VecLanes<W> r;
  r.v = a.v - b.v;
  return r;
}
template <int W>
inline VecLanes<W> operator*(const VecLanes<W>& a, const VecLanes<W>& b) {
  VecLanes<W> r;
  r.v = a.v * b.v;
  return r;
}
template <int W>
inline VecLanes<W> operator/(const VecLanes<W>& a, const VecLanes<W>& b) {
  VecLanes<W> r;
  r.v = a.v / b.v;
  return r;
}
template <int W>
inline VecLanes<W> operator-(const VecLanes<W>& a) {
  VecLanes<W> r;
  r.v = -a.v;
  return r;
}

// Per-lane branch selection (a Select row): `taken` where lane j's branch
// branches[j] is `branch`, else `other` -- a blend, no control flow.
template <int W>
inline VecLanes<W> blend_branch(const std::int32_t* branches, std::int32_t branch, const VecLanes<W>& taken,
                                const VecLanes<W>& other) {
  using I32 = typename simd_detail::Types<W>::I;
  using Mask = typename simd_detail::Types<W>::M;
  I32 b;
  std::memcpy(&b, branches, sizeof b);
  const Mask m = __builtin_convertvector(b == branch, Mask);
  VecLanes<W> r;
  r.v = m ? taken.v : other.v;
  return r;
}

// Whether some lane is in `branch` (a guarded row is computed, in every
// lane, when some lane needs it).
template <int W>
inline bool any_lane_in(const std::int32_t* branches, std::int32_t branch) {
  bool any = false;
  for (int j = 0; j < W; ++j) any |= branches[j] == branch;
  return any;
}

namespace math {

#define TAYLORC_VECLANES_UNARY(name)                                \
  template <int W>                                                  \
  inline VecLanes<W> name(const VecLanes<W>& a) {                   \
    VecLanes<W> r;                                                  \
    for (int j = 0; j < W; ++j) r.v[j] = std::name(double(a.v[j])); \
    return r;                                                       \
  }
TAYLORC_VECLANES_UNARY(sqrt)
TAYLORC_VECLANES_UNARY(exp)
TAYLORC_VECLANES_UNARY(log)
TAYLORC_VECLANES_UNARY(sin)
TAYLORC_VECLANES_UNARY(cos)
TAYLORC_VECLANES_UNARY(asin)
TAYLORC_VECLANES_UNARY(acos)
TAYLORC_VECLANES_UNARY(atan)
TAYLORC_VECLANES_UNARY(sinh)
TAYLORC_VECLANES_UNARY(cosh)
TAYLORC_VECLANES_UNARY(fabs)
#undef TAYLORC_VECLANES_UNARY

template <int W>
inline VecLanes<W> atan2(const VecLanes<W>& y, const VecLanes<W>& x) {
  VecLanes<W> r;
  for (int j = 0; j < W; ++j) r.v[j] = std::atan2(double(y.v[j]), double(x.v[j]));
  return r;
}

template <int W>
inline VecLanes<W> pow(const VecLanes<W>& x, const VecLanes<W>& a) {
  VecLanes<W> r;
  for (int j = 0; j < W; ++j) r.v[j] = math::pow(double(x.v[j]), double(a.v[j]));
  return r;
}

namespace detail {
// d = fma(a, b, c) on W lanes in registers of type Reg (memcpy: a VecLanes is
// aligned as a double only).
template <class Reg, int W, class Fma>
inline void fused_in_registers(const double* a, const double* b, const double* c, double* d, Fma fma) {
  constexpr int n = sizeof(Reg) / sizeof(double);
  for (int h = 0; h < W / n; ++h) {
    Reg x, y, z;
    std::memcpy(&x, a + n * h, sizeof x);
    std::memcpy(&y, b + n * h, sizeof y);
    std::memcpy(&z, c + n * h, sizeof z);
    const Reg r = fma(x, y, z);
    std::memcpy(d + n * h, &r, sizeof r);
  }
}
}  // namespace detail

// Lane by lane std::fma, as the scalar kernel's math::mul_add: the widest
// vector FMA instructions the target has (the same numbers: one rounding
// either way), else the C library's fma per lane.
template <int W>
inline VecLanes<W> mul_add(const VecLanes<W>& x, const VecLanes<W>& y, const VecLanes<W>& s) {
  VecLanes<W> r;
  [[maybe_unused]] const auto* a = reinterpret_cast<const double*>(&x.v);
  [[maybe_unused]] const auto* b = reinterpret_cast<const double*>(&y.v);
  [[maybe_unused]] const auto* c = reinterpret_cast<const double*>(&s.v);
  [[maybe_unused]] auto* d = reinterpret_cast<double*>(&r.v);
#if defined(__AVX512F__)
  if constexpr (W % 8 == 0) {
    detail::fused_in_registers<__m512d, W>(a, b, c, d,
                                           [](__m512d p, __m512d q, __m512d o) { return _mm512_fmadd_pd(p, q, o); });
    return r;
  }
#endif
#if defined(__FMA__)
  if constexpr (W % 4 == 0) {
    detail::fused_in_registers<__m256d, W>(a, b, c, d,
                                           [](__m256d p, __m256d q, __m256d o) { return _mm256_fmadd_pd(p, q, o); });
    return r;
  }
  if constexpr (W % 2 == 0) {
    detail::fused_in_registers<__m128d, W>(a, b, c, d,
                                           [](__m128d p, __m128d q, __m128d o) { return _mm_fmadd_pd(p, q, o); });
    return r;
  }
#endif
  for (int j = 0; j < W; ++j) r.v[j] = std::fma(double(x.v[j]), double(y.v[j]), double(s.v[j]));
  return r;
}

}  // namespace math

// The inputs of a batch jet as the generated scalar statements read them
// (`in.t`, `in.params[i]`, ...: see BatchView), each lane's value in its lane.
template <int W>
struct LaneInputArray {
  static_assert(sizeof(VecLanes<W>) == W * sizeof(double) && alignof(VecLanes<W>) == alignof(double));
  const double* p;
  VecLanes<W> operator[](int i) const { return VecLanes<W>::load(p + static_cast<std::ptrdiff_t>(i) * W); }
};

}  // namespace taylorc
