// Lanes<T, W>: W values of T, one per trajectory of a batch, with the
// arithmetic and the elementary functions applied lane by lane. The batch
// interpreter runs the scalar recurrences (recurrences.hpp) on it, so every
// lane sees exactly the scalar operations in the scalar order: lane j of a
// batch jet is the scalar jet at lane j's inputs, bit for bit.
//
// Layout: exactly W consecutive T (a batch tape is an array of Lanes, see
// batch_kernel.hpp). recurrences.hpp includes it, so that the overloads
// below are seen where the recurrences call math::sqrt etc.
#pragma once

#include <type_traits>

#include "runtime/kernel/scalar_math.hpp"

namespace taylorc {

template <class T, int W>
struct Lanes {
  T v[W];

  Lanes() = default;
  // A constant in every lane (the recurrences' T(0), T(k), ...).
  template <class A>
  requires std::is_arithmetic_v<A>
  explicit Lanes(A a) {
    for (int j = 0; j < W; ++j) v[j] = T(a);
  }

  Lanes& operator+=(const Lanes& b) {
    for (int j = 0; j < W; ++j) v[j] += b.v[j];
    return *this;
  }
};

#define TAYLORC_LANES_BINARY(op)                                               \
  template <class T, int W>                                                    \
  inline Lanes<T, W> operator op(const Lanes<T, W>& a, const Lanes<T, W>& b) { \
    Lanes<T, W> r;                                                             \
    for (int j = 0; j < W; ++j) r.v[j] = a.v[j] op b.v[j];                     \
    return r;                                                                  \
  }
TAYLORC_LANES_BINARY(+)
TAYLORC_LANES_BINARY(-)
TAYLORC_LANES_BINARY(*)
TAYLORC_LANES_BINARY(/)
#undef TAYLORC_LANES_BINARY

template <class T, int W>
inline Lanes<T, W> operator-(const Lanes<T, W>& a) {
  Lanes<T, W> r;
  for (int j = 0; j < W; ++j) r.v[j] = -a.v[j];
  return r;
}

namespace math {

#define TAYLORC_LANES_UNARY(name)                            \
  template <class T, int W>                                  \
  inline Lanes<T, W> name(const Lanes<T, W>& a) {            \
    Lanes<T, W> r;                                           \
    for (int j = 0; j < W; ++j) r.v[j] = math::name(a.v[j]); \
    return r;                                                \
  }
TAYLORC_LANES_UNARY(sqrt)
TAYLORC_LANES_UNARY(exp)
TAYLORC_LANES_UNARY(log)
TAYLORC_LANES_UNARY(sin)
TAYLORC_LANES_UNARY(cos)
TAYLORC_LANES_UNARY(asin)
TAYLORC_LANES_UNARY(acos)
TAYLORC_LANES_UNARY(atan)
TAYLORC_LANES_UNARY(sinh)
TAYLORC_LANES_UNARY(cosh)
TAYLORC_LANES_UNARY(fabs)
#undef TAYLORC_LANES_UNARY

template <class T, int W>
inline Lanes<T, W> atan2(const Lanes<T, W>& y, const Lanes<T, W>& x) {
  Lanes<T, W> r;
  for (int j = 0; j < W; ++j) r.v[j] = math::atan2(y.v[j], x.v[j]);
  return r;
}

template <class T, int W>
inline Lanes<T, W> pow(const Lanes<T, W>& x, const Lanes<T, W>& a) {
  Lanes<T, W> r;
  for (int j = 0; j < W; ++j) r.v[j] = math::pow(x.v[j], a.v[j]);
  return r;
}

template <class T, int W>
inline Lanes<T, W> mul_add(const Lanes<T, W>& x, const Lanes<T, W>& y, const Lanes<T, W>& s) {
  Lanes<T, W> r;
  for (int j = 0; j < W; ++j) r.v[j] = math::mul_add(x.v[j], y.v[j], s.v[j]);
  return r;
}

}  // namespace math
}  // namespace taylorc
