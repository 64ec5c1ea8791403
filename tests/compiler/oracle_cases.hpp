// Small models, one per elementary function, each written twice: in the
// model language and as C++ on the oracle jet type (tests/support/jet.hpp).
#pragma once

#include <string>
#include <vector>

#include "tests/support/jet.hpp"

namespace taylorc::testing {

// Each case: two states x, y from (x0, y0) at t0, and one output; the
// parameter p = 0.7 (P in the oracle) is constant.
#define TAYLORC_ORACLE_CASES(X)                                                                                        \
  X(arithmetic, "(x * y - 0.3) / (1 + y)", (x * y - T(0.3)) / (T(1) + y), "x - 0.5 * y - t / 3",                       \
    x - T(0.5) * y - t / T(3), "x / y - 2 * x", x / y - T(2) * x, 0.5, 0.8)                                            \
  X(integer_powers, "x^2 - 0.1 * y^3", x* x - T(0.1) * y * y * y, "0.2 * x^-2 + y^5 * 0.01",                           \
    T(0.2) / (x * x) + y * y * y * y * y * T(0.01), "x^4 - y^-3", x * x * x * x - T(1) / (y * y * y), 0.9, 0.8)        \
  X(real_power, "0.2 * (x + 1)^1.5", T(0.2) * pow(x + T(1), T(1.5)), "y^-0.7 - 0.5", pow(y, T(-0.7)) - T(0.5),         \
    "x^0.3 * y^2.5", pow(x, T(0.3)) * pow(y, T(2.5)), 0.5, 1.2)                                                        \
  X(sqrt, "sqrt(x + y)", sqrt(x + y), "-0.3 * y * sqrt(x)", T(-0.3) * y * sqrt(x), "sqrt(x * y)", sqrt(x * y), 0.5,    \
    0.8)                                                                                                               \
  X(exp, "exp(-x) * 0.5", exp(-x) * T(0.5), "exp(0.3 * x - y) - t", exp(T(0.3) * x - y) - t, "exp(x + y)", exp(x + y), \
    0.2, 0.4)                                                                                                          \
  X(log, "log(1 + x^2)", log(T(1) + x * x), "-log(y) * 0.4", -log(y) * T(0.4), "log(x * y)", log(x * y), 0.6, 1.5)     \
  X(sin_cos, "sin(x + y)", sin(x + y), "cos(2 * x) - 0.1 * y", cos(T(2) * x) - T(0.1) * y, "sin(x) * cos(y)",          \
    sin(x) * cos(y), 0.3, 0.7)                                                                                         \
  X(tan, "tan(0.5 * x) + 0.2", tan(T(0.5) * x) + T(0.2), "-y * tan(x - 0.3)", -y * tan(x - T(0.3)), "tan(x * y)",      \
    tan(x * y), 0.3, 0.7)                                                                                              \
  X(asin, "asin(0.5 * x) + 0.1", asin(T(0.5) * x) + T(0.1), "-0.2 * asin(y - 0.5)", T(-0.2) * asin(y - T(0.5)),        \
    "asin(x * y)", asin(x * y), 0.3, 0.7)                                                                              \
  X(acos, "acos(0.5 * x) - 0.9", acos(T(0.5) * x) - T(0.9), "0.2 * acos(y - 0.5) - y", T(0.2) * acos(y - T(0.5)) - y,  \
    "acos(x * y)", acos(x * y), 0.3, 0.7)                                                                              \
  X(atan, "atan(x + y)", atan(x + y), "0.5 - atan(2 * y)", T(0.5) - atan(T(2) * y), "atan(x * y)", atan(x * y), 0.3,   \
    0.7)                                                                                                               \
  X(atan2, "atan2(y, x + 1)", atan2(y, x + T(1)), "-0.3 * atan2(x, y)", T(-0.3) * atan2(x, y), "atan2(x - y, x + y)",  \
    atan2(x - y, x + y), 0.3, 0.7)                                                                                     \
  X(sinh_cosh, "sinh(y) * 0.3", sinh(y) * T(0.3), "0.5 - cosh(x) * 0.2", T(0.5) - cosh(x) * T(0.2),                    \
    "sinh(x) * cosh(y)", sinh(x) * cosh(y), 0.3, 0.7)                                                                  \
  X(tanh, "tanh(x - y)", tanh(x - y), "tanh(2 * x) * y", tanh(T(2) * x) * y, "tanh(x * y)", tanh(x * y), 0.3, 0.7)     \
  X(time_and_pi, "cos(t) * pi / 4", cos(t) * T(3.141592653589793) / T(4), "-y + t^2 / 10", -y + t * t / T(10),         \
    "x * t", x * t, 0.3, 0.7)                                                                                          \
  /* the rewrites of lowering: sin/cos of acos/asin, atan2(sin u, cos u) (wrapped: u > pi here) */                     \
  X(identities, "sin(acos(0.5 * x)) * y", sin(acos(T(0.5) * x)) * y, "cos(asin(y - 0.5)) - atan2(sin(x), cos(x))",     \
    cos(asin(y - T(0.5))) - atan2(sin(x), cos(x)), "atan2(sin(x * y + 3), cos(x * y + 3)) + cos(acos(0.3 * y))",       \
    atan2(sin(x * y + T(3)), cos(x * y + T(3))) + cos(acos(T(0.3) * y)), 0.3, 0.7)                                     \
  /* rows constant over a step (of the parameter p = 0.7): products with them, divisions by them */                    \
  X(constant_rows, "x * sin(p) - y * sqrt(p)", x* sin(P) - y * sqrt(P), "y * cos(p) / (1 + p)",                        \
    y * cos(P) / (T(1) + P), "x * exp(p) * y + x / sqrt(p)", x * exp(P) * y + x / sqrt(P), 0.4, 0.6)                   \
  /* products re-associated for sharing (products.cpp): shared pairs, repeated factors, constant factors last */       \
  X(shared_products, "x * sin(y) * cos(x) * p - y * cos(y) * cos(x)", x* sin(y) * cos(x) * P - y * cos(y) * cos(x),    \
    "x * cos(x) / (1 + y^2) + x * y * x * sin(p)", x * cos(x) / (T(1) + y * y) + x * y * x * sin(P),                   \
    "x^3 * y^2 * x * cos(x) * y^2", x * x * x * y * y * x * cos(x) * y * y, 0.4, 0.6)                                  \
  /* reciprocals shared: c / y^2 and (c / y)^2 as powers of 1 / y, a / y as a * (1 / y) */                             \
  X(shared_reciprocals, "3 / (y + 1)^2 - x / (y + 1)", T(3) / ((y + T(1)) * (y + T(1))) - x / (y + T(1)),              \
    "(2 / (y + 1))^2 * x - y^-2", (T(2) / (y + T(1))) * (T(2) / (y + T(1))) * x - T(1) / (y * y),                      \
    "x / y + sin(x) / y", x / y + sin(x) / y, 0.4, 0.6)                                                                \
  /* chains of linear operations as n-ary LinComb rows (lin_comb.cpp): multiples, scalars, a parameter, t */           \
  X(linear_combinations, "x - 0.5 * y - t / 3 + 2 - p * x", x - T(0.5) * y - t / T(3) + T(2) - P * x,                  \
    "-x + 0.25 * y - (x - 3 * y) * y + p", -x + T(0.25) * y - (x - T(3) * y) * y + P, "1 - x - y - x * y + p * y",     \
    T(1) - x - y - x * y + P * y, 0.4, 0.6)

struct OracleCase {
  const char* name;
  std::string ode;
  double x0, y0;
};

inline std::vector<OracleCase> oracle_cases() {
  std::vector<OracleCase> out;
#define TAYLORC_CASE_TEXT(NAME, DX, CX, DY, CY, DO, CO, X0, Y0)                                           \
  out.push_back({#NAME,                                                                                   \
                 std::string("model case_") + #NAME +                                                     \
                     "\nparam p = 0.7\nstate x = " #X0 "\nstate y = " #Y0 "\nder x = " DX "\nder y = " DY \
                     "\noutput o = " DO "\n",                                                             \
                 X0, Y0});
  TAYLORC_ORACLE_CASES(TAYLORC_CASE_TEXT)
#undef TAYLORC_CASE_TEXT
  return out;
}

// The oracle's series of x, y and the output for case `name`.
template <class T>
std::vector<Jet<T>> oracle_series(const std::string& name, std::size_t order, T t0) {
#define TAYLORC_CASE_JET(NAME, DX, CX, DY, CY, DO, CO, X0, Y0)      \
  if (name == #NAME) {                                              \
    [[maybe_unused]] const T P = T(0.7);                            \
    auto rhs = [&](const Jet<T>& t, const std::vector<Jet<T>>& s) { \
      [[maybe_unused]] const Jet<T>& x = s[0];                      \
      [[maybe_unused]] const Jet<T>& y = s[1];                      \
      (void)t;                                                      \
      return std::vector<Jet<T>>{CX, CY};                           \
    };                                                              \
    auto sol = picard<T>(order, t0, {T(X0), T(Y0)}, rhs);           \
    [[maybe_unused]] const Jet<T>& x = sol[0];                      \
    [[maybe_unused]] const Jet<T>& y = sol[1];                      \
    const Jet<T> t = Jet<T>::variable(order, t0);                   \
    (void)t;                                                        \
    return {sol[0], sol[1], CO};                                    \
  }
  TAYLORC_ORACLE_CASES(TAYLORC_CASE_JET)
#undef TAYLORC_CASE_JET
  return {};
}

}  // namespace taylorc::testing
