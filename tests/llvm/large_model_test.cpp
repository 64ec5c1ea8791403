// A bigger system: 30 coupled oscillators (a ring), 60 states. The compact
// shape must compile it at order 25 and agree with the interpreter; the
// compile time is printed, not asserted (machines differ).
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/check/load.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

// der x_i = v_i, der v_i = -k x_i + c (x_{i+1} - 2 x_i + x_{i-1}) + 0.01 sin(x_i)
std::string oscillators(int n) {
  std::ostringstream s;
  s << "model oscillators" << n << "\nparam k = 1.0\nparam c = 0.25\n";
  for (int i = 0; i < n; ++i)
    s << "state x_" << i << " = " << 0.1 * ((i * 7) % 11 - 5) << "\nstate v_" << i << " = 0\n";
  for (int i = 0; i < n; ++i) {
    const int next = (i + 1) % n, prev = (i + n - 1) % n;
    s << "der x_" << i << " = v_" << i << "\n";
    s << "der v_" << i << " = -k * x_" << i << " + c * (x_" << next << " - 2 * x_" << i << " + x_" << prev
      << ") + 0.01 * sin(x_" << i << ")\n";
  }
  return s.str();
}

TEST(LargeModel, ThirtyOscillatorsCompactAtOrder25) {
  const int order = 25;
  const model::Model m = load_model_string(oscillators(30), "oscillators30.ode");
  // Compact by request: at ~28,900 unrolled sum terms Auto's choice for this
  // model depends on the measured compile rate (ir_emitter.hpp).
  JitOptions o = test::memory_only(JitShape::Compact, order);
  const auto jit = jit_compile(m, o);
  const JitStats& s = *jit_stats(*jit);
  EXPECT_EQ(s.shape, JitShape::Compact);
  std::printf(
      "[ info ] 30 oscillators, compact, order %d: %.1f ms (emit %.1f, optimise %.1f, codegen %.1f, link %.1f), "
      "%zu IR instructions, %zu-byte object\n",
      order, s.compile_ms, s.emit_ms, s.optimise_ms, s.codegen_ms, s.link_ms, s.ir_instructions, s.object_bytes);

  const auto ref = make_interpreter<double>(m);
  const auto c = test::compare_tapes(test::tape_of<double>(*jit, order), test::tape_of<double>(*ref, order),
                                     ref->info().n_vars, order);
  EXPECT_LE(c.worst, 1e-15);
  EXPECT_EQ(c.bitwise_equal, c.coefficients);
}

// The same model unrolled still works (explicit request): slower to compile,
// printed for comparison.
TEST(LargeModel, ThirtyOscillatorsUnrolledOnRequest) {
  const int order = 25;
  const model::Model m = load_model_string(oscillators(30), "oscillators30.ode");
  const auto jit = jit_compile(m, test::memory_only(JitShape::Unrolled, order));
  const JitStats& s = *jit_stats(*jit);
  std::printf("[ info ] 30 oscillators, unrolled, order %d: %.1f ms, %zu IR instructions, %zu-byte object\n", order,
              s.compile_ms, s.ir_instructions, s.object_bytes);
  const auto ref = make_interpreter<double>(m);
  const auto c = test::compare_tapes(test::tape_of<double>(*jit, order), test::tape_of<double>(*ref, order),
                                     ref->info().n_vars, order);
  EXPECT_EQ(c.bitwise_equal, c.coefficients);
}

}  // namespace
}  // namespace taylorc
