// The differential check of the backends on one model: the LLVM JIT, in
// both code shapes, against the interpreter (the oracle), coefficient by
// coefficient, bit for bit (NaN equals NaN), at the model's initial state
// with every piecewise definition on the branch that state selects. Shared
// by the fuzz target (fuzz_expressions.cpp) and its regression test
// (tests/llvm/random_expression_test.cpp).
//
// The generated C++ backend is not in the loop: it needs a C++ compiler run
// per model (seconds, against the JIT's tens of milliseconds). The test
// suite holds it to the interpreter bit for bit on every shipped model in
// double, long double and __float128 (tests/compiler/cpp_backend_test.cpp).
#pragma once

#include <string>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/kernel_cache.hpp"
#include "compiler/model/model.hpp"
#include "tests/llvm/jit_test_support.hpp"

namespace taylorc::fuzzing {

// Empty if the backends agree, else what differs.
inline std::string backends_disagree(const model::Model& m, int order, double t) {
  const auto interp = make_interpreter<double>(m);
  const test::Inputs<double> inputs = test::settled_inputs<double>(*interp, t);
  const auto expected = test::tape_of<double>(*interp, order, t, inputs);
  for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
    JitCompiler compiler;  // private: nothing accumulates across inputs
    const auto jit = compiler.get<double>(m, test::memory_only(shape, order));
    const auto got = test::tape_of<double>(*jit, order, t, inputs);
    const auto c = test::compare_tapes(got, expected, interp->info().n_vars, order);
    if (c.bitwise_equal != c.coefficients)
      return std::string("JIT ") + to_string(shape) + ": " + std::to_string(c.coefficients - c.bitwise_equal) + " of " +
             std::to_string(c.coefficients) + " coefficients differ from the interpreter (worst relative " +
             std::to_string(c.worst) + ")";
  }
  return {};
}

}  // namespace taylorc::fuzzing
