// Elementary functions for every scalar type a kernel may be instantiated
// with: double, long double and __float128 (libquadmath). Generated code and
// the recurrences call these, so one template serves all three types.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

#if defined(__SIZEOF_FLOAT128__) && !defined(__clang__)
#define TAYLORC_HAS_FLOAT128 1
#include <quadmath.h>
#endif

namespace taylorc::math {

#define TAYLORC_UNARY(name)                             \
  inline double name(double x) { return std::name(x); } \
  inline long double name(long double x) { return std::name(x); }

TAYLORC_UNARY(sqrt)
TAYLORC_UNARY(exp)
TAYLORC_UNARY(log)
TAYLORC_UNARY(sin)
TAYLORC_UNARY(cos)
TAYLORC_UNARY(tan)
TAYLORC_UNARY(asin)
TAYLORC_UNARY(acos)
TAYLORC_UNARY(atan)
TAYLORC_UNARY(sinh)
TAYLORC_UNARY(cosh)
TAYLORC_UNARY(tanh)
TAYLORC_UNARY(fabs)
#undef TAYLORC_UNARY

// s + x y, the one multiply-add of the recurrences' sums of products, in
// every backend at the same places. double: fused, one rounding (std::fma: an
// instruction where the target has FMA, the C library's exact software fma
// elsewhere). long double and __float128 have no hardware FMA on x86, and a
// software one would make the long double reference several times slower:
// multiply, then add.
inline double mul_add(double x, double y, double s) { return std::fma(x, y, s); }
inline long double mul_add(long double x, long double y, long double s) { return s + x * y; }
inline double atan2(double y, double x) { return std::atan2(y, x); }
inline long double atan2(long double y, long double x) { return std::atan2(y, x); }

// x^a for the exponents +-1.5 (Kepler's and N-body's r^-3 is (r^2)^-1.5)
// from a square root, a product and, for -1.5, a division, as heyoka does:
// libm's pow was ~10 % of a Kepler step. Within 2 ulp (pow: within 1);
// pow's values at +-0 and +inf, NaN at -inf where pow gives +inf. (+-2.5
// the same way would be 3 ulp: left to pow.) Every backend evaluates the
// same operations in the same order (the JIT: llvm_backend::call_math).
// false: another exponent, pow's.
template <class T, class Sqrt>
inline bool pow_by_root(T x, T a, Sqrt sqrt, T& r) {
  if (a == T(1.5)) r = x * sqrt(x);
  else if (a == T(-1.5)) r = T(1) / (x * sqrt(x));
  else return false;
  return true;
}
inline double pow(double x, double a) {
  double r;
  return pow_by_root(
             x, a, [](double v) { return std::sqrt(v); }, r)
             ? r
             : std::pow(x, a);
}
inline long double pow(long double x, long double a) {
  long double r;
  return pow_by_root(
             x, a, [](long double v) { return std::sqrt(v); }, r)
             ? r
             : std::pow(x, a);
}
inline bool isfinite(double x) { return std::isfinite(x); }
inline bool isfinite(long double x) { return std::isfinite(x); }
inline double floor(double x) { return std::floor(x); }
inline long double floor(long double x) { return std::floor(x); }
inline double ceil(double x) { return std::ceil(x); }
inline long double ceil(long double x) { return std::ceil(x); }

#ifdef TAYLORC_HAS_FLOAT128
inline __float128 sqrt(__float128 x) { return sqrtq(x); }
inline __float128 exp(__float128 x) { return expq(x); }
inline __float128 log(__float128 x) { return logq(x); }
inline __float128 sin(__float128 x) { return sinq(x); }
inline __float128 cos(__float128 x) { return cosq(x); }
inline __float128 tan(__float128 x) { return tanq(x); }
inline __float128 asin(__float128 x) { return asinq(x); }
inline __float128 acos(__float128 x) { return acosq(x); }
inline __float128 atan(__float128 x) { return atanq(x); }
inline __float128 sinh(__float128 x) { return sinhq(x); }
inline __float128 cosh(__float128 x) { return coshq(x); }
inline __float128 tanh(__float128 x) { return tanhq(x); }
inline __float128 fabs(__float128 x) { return fabsq(x); }
inline __float128 atan2(__float128 y, __float128 x) { return atan2q(y, x); }
inline __float128 pow(__float128 x, __float128 a) {
  __float128 r;
  return pow_by_root(
             x, a, [](__float128 v) { return sqrtq(v); }, r)
             ? r
             : powq(x, a);
}
inline __float128 mul_add(__float128 x, __float128 y, __float128 s) { return s + x * y; }
inline bool isfinite(__float128 x) { return finiteq(x) != 0; }
inline __float128 floor(__float128 x) { return floorq(x); }
inline __float128 ceil(__float128 x) { return ceilq(x); }
#endif

// Machine epsilon of T (numeric_limits is not specialised for __float128 in
// strict modes).
template <class T>
constexpr T epsilon() {
#ifdef TAYLORC_HAS_FLOAT128
  if constexpr (std::is_same_v<T, __float128>) return FLT128_EPSILON;
  else
#endif
    return std::numeric_limits<T>::epsilon();
}

// Limits of T, for the same reason as epsilon().
template <class T>
constexpr T infinity() {
#ifdef TAYLORC_HAS_FLOAT128
  if constexpr (std::is_same_v<T, __float128>) return __builtin_infq();
  else
#endif
    return std::numeric_limits<T>::infinity();
}

template <class T>
constexpr T quiet_nan() {
#ifdef TAYLORC_HAS_FLOAT128
  if constexpr (std::is_same_v<T, __float128>) return __builtin_nanq("");
  else
#endif
    return std::numeric_limits<T>::quiet_NaN();
}

// Largest finite value.
template <class T>
constexpr T max_value() {
#ifdef TAYLORC_HAS_FLOAT128
  if constexpr (std::is_same_v<T, __float128>) return FLT128_MAX;
  else
#endif
    return std::numeric_limits<T>::max();
}

// Smallest positive normal value.
template <class T>
constexpr T min_normal() {
#ifdef TAYLORC_HAS_FLOAT128
  if constexpr (std::is_same_v<T, __float128>) return FLT128_MIN;
  else
#endif
    return std::numeric_limits<T>::min();
}

}  // namespace taylorc::math
