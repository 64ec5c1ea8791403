// Eigen support for __float128 (GNU extension, libquadmath).
//
// std::numeric_limits is not specialised for __float128 in GCC 12, so Eigen's
// generic traits would report epsilon() = 0 and an unsigned type; these
// traits spell everything out. Enough for vectors and matrices of states
// (storage, arithmetic, cwiseAbs, maxCoeff, norm); decompositions are not a
// goal. Include this (or any runtime header that includes it) before
// instantiating an Eigen type on __float128.
#pragma once

#include <Eigen/Core>

#include "runtime/kernel/scalar_math.hpp"

#ifdef TAYLORC_HAS_FLOAT128

namespace Eigen {

template <>
struct NumTraits<__float128> : GenericNumTraits<__float128> {
  enum {
    IsInteger = 0,
    IsSigned = 1,
    IsComplex = 0,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 10,  // software arithmetic: tell Eigen's cost model
    MulCost = 10
  };
  using Real = __float128;
  using NonInteger = __float128;
  using Literal = __float128;
  using Nested = __float128;

  static constexpr __float128 epsilon() { return taylorc::math::epsilon<__float128>(); }
  static constexpr __float128 dummy_precision() { return __float128(1e-30); }
  static constexpr int digits10() { return FLT128_DIG; }
  static constexpr int digits() { return FLT128_MANT_DIG; }
  static constexpr int min_exponent() { return FLT128_MIN_EXP; }
  static constexpr int max_exponent() { return FLT128_MAX_EXP; }
  static constexpr __float128 highest() { return FLT128_MAX; }
  static constexpr __float128 lowest() { return -FLT128_MAX; }
  static constexpr __float128 infinity() { return taylorc::math::infinity<__float128>(); }
  static constexpr __float128 quiet_NaN() { return taylorc::math::quiet_nan<__float128>(); }
};

namespace internal {
// Eigen's generic sqrt calls std::sqrt, which has no __float128 overload.
template <>
struct sqrt_impl<__float128> {
  static __float128 run(const __float128& x) { return taylorc::math::sqrt(x); }
};
}  // namespace internal

}  // namespace Eigen

#endif  // TAYLORC_HAS_FLOAT128
