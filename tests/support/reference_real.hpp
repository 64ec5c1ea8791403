// The type the tests evaluate their independent references in (the analytic
// Kepler solution, closed forms): wider than the double results they check.
//
// __float128 where the build has libquadmath's functions for it (GCC:
// TAYLORC_HAS_FLOAT128, runtime/kernel/scalar_math.hpp); long double where
// it has not (clang, e.g. the sanitizer build, has the type but not
// <quadmath.h>). long double's 64-bit significand puts a reference for a
// double result ~2000 times below double rounding, and for the long double
// results checked here (bounds >= 1e-14) far below their bounds. The tests
// that run the integrators in __float128, or need a reference finer than
// long double, skip without it (TAYLORC_SKIP_WITHOUT_FLOAT128).
#pragma once

#include <gtest/gtest.h>

#include "runtime/kernel/scalar_math.hpp"

namespace taylorc::testing {

#ifdef TAYLORC_HAS_FLOAT128
using ReferenceReal = __float128;
#else
using ReferenceReal = long double;
#endif

}  // namespace taylorc::testing

// At the top of a test whose body is inside #ifdef TAYLORC_HAS_FLOAT128.
#define TAYLORC_SKIP_WITHOUT_FLOAT128() \
  GTEST_SKIP() << "needs __float128 with libquadmath (TAYLORC_HAS_FLOAT128: GCC builds); this compiler has not"
