// The JIT against the reference interpreter, for every shipped model, both
// code shapes and several orders. With no fast-math options the JIT emits
// the interpreter's operations in the interpreter's order, so the tapes must
// agree bit for bit; the 1e-15 bound is the documented contract.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/check/load.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

using test::compare_tapes;
using test::memory_only;
using test::tape_of;

using Case = std::tuple<std::string, JitShape, int>;

class JitVsInterpreter : public ::testing::TestWithParam<Case> {};

TEST_P(JitVsInterpreter, CoefficientsAgree) {
  const auto& [stem, shape, order] = GetParam();
  const model::Model m = load_model_file(test::model_path(stem));
  const auto jit = jit_compile(m, memory_only(shape, order));
  const auto ref = make_interpreter<double>(m);
  ASSERT_EQ(jit->info().n_vars, ref->info().n_vars);
  ASSERT_EQ(jit_stats(*jit)->shape, shape);

  for (double t : {0.0, 0.375}) {
    const auto a = tape_of<double>(*jit, order, t);
    const auto b = tape_of<double>(*ref, order, t);
    const auto c = compare_tapes(a, b, ref->info().n_vars, order);
    EXPECT_LE(c.worst, 1e-15) << stem << " t=" << t;
    EXPECT_EQ(c.bitwise_equal, c.coefficients) << stem << " t=" << t << ": worst relative difference " << c.worst;
    // Inactive piecewise branches may be NaN (e.g. an atmosphere layer's
    // formula outside its layer); the states' coefficients must not be.
    for (int i = 0; i < ref->info().n_states * (order + 1); ++i)
      ASSERT_TRUE(std::isfinite(b[static_cast<std::size_t>(i)])) << stem << ": test inputs give a non-finite state";
  }
  std::vector<double> xa(static_cast<std::size_t>(m.states.size())), xb(xa.size());
  const auto params = m.default_params();
  jit->initial_state(params.data(), xa.data());
  ref->initial_state(params.data(), xb.data());
  EXPECT_EQ(xa, xb);
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  const auto& [stem, shape, order] = info.param;
  return stem + "_" + to_string(shape) + "_" + std::to_string(order);
}

INSTANTIATE_TEST_SUITE_P(ShippedModels, JitVsInterpreter,
                         ::testing::Combine(::testing::ValuesIn(test::shipped_models()),
                                            ::testing::Values(JitShape::Unrolled, JitShape::Compact),
                                            ::testing::Values(5, 12, 25)),
                         case_name);

// The compact kernel takes the order at run time: one kernel, many orders.
TEST(JitCompact, OneKernelServesEveryOrder) {
  const model::Model m = load_model_file(test::model_path("functions"));
  const auto jit = jit_compile(m, memory_only(JitShape::Compact, 0));
  const auto ref = make_interpreter<double>(m);
  for (int order : {0, 1, 2, 3, 7, 40}) {
    const auto c = compare_tapes(tape_of<double>(*jit, order), tape_of<double>(*ref, order), ref->info().n_vars, order);
    EXPECT_EQ(c.bitwise_equal, c.coefficients) << "order " << order;
  }
}

// Unrolled kernels run other orders through the compact code compiled with
// them (JitOptions::compact_fallback).
TEST(JitUnrolled, OtherOrdersUseTheCompactFallback) {
  const model::Model m = load_model_file(test::model_path("kepler"));
  const auto jit = jit_compile(m, memory_only(JitShape::Unrolled, 11));
  const auto ref = make_interpreter<double>(m);
  for (int order : {0, 3, 11, 19}) {
    const auto c = compare_tapes(tape_of<double>(*jit, order), tape_of<double>(*ref, order), ref->info().n_vars, order);
    EXPECT_EQ(c.bitwise_equal, c.coefficients) << "order " << order;
  }
}

TEST(JitUnrolled, WithoutFallbackOtherOrdersAreRejected) {
  const model::Model m = load_model_file(test::model_path("kepler"));
  JitOptions o = memory_only(JitShape::Unrolled, 11);
  o.compact_fallback = false;
  const auto jit = jit_compile(m, o);
  std::vector<double> tape(static_cast<std::size_t>(jit->info().n_vars * 13));
  StepInputs<double> in;
  const auto params = m.default_params();
  in.params = params.data();
  EXPECT_THROW(jit->jet(tape.data(), 12, in), std::invalid_argument);
  EXPECT_THROW(jit->jet(tape.data(), -1, in), std::invalid_argument);
  EXPECT_NO_THROW(jit->jet(tape.data(), 11, in));
}

// StepInputs::skip_outputs: the step rows as usual, the output-only rows
// left untouched (what integrators ask for).
TEST(JitSkipOutputs, FillsOnlyTheStepRows) {
  const model::Model m = load_model_file(test::model_path("kepler"));
  const auto ref = make_interpreter<double>(m);
  const KernelInfo& info = ref->info();
  ASSERT_LT(info.n_step_vars, info.n_vars) << "kepler's energy output should have rows of its own";
  const int order = 9;
  for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
    const auto jit = jit_compile(m, memory_only(shape, order));
    const auto full = tape_of<double>(*ref, order);
    test::Inputs<double> inputs(info);
    std::vector<double> tape(full.size(), -1.0);
    for (int i = 0; i < info.n_states; ++i)
      tape[static_cast<std::size_t>(i * (order + 1))] = full[static_cast<std::size_t>(i * (order + 1))];
    StepInputs<double> in = inputs.step(0.375);
    in.skip_outputs = 1;
    jit->jet(tape.data(), order, in);
    const auto step_end = static_cast<std::size_t>(info.n_step_vars * (order + 1));
    for (std::size_t i = 0; i < tape.size(); ++i) {
      if (i < step_end) EXPECT_EQ(tape[i], full[i]) << to_string(shape) << " coefficient " << i;
      else EXPECT_EQ(tape[i], -1.0) << to_string(shape) << " coefficient " << i << " was written";
    }
  }
}

// long double (x86_fp80): the interpreter's extended precision, bit for bit.
class JitLongDouble : public ::testing::TestWithParam<std::tuple<std::string, JitShape>> {};

TEST_P(JitLongDouble, CoefficientsAgree) {
  const auto& [stem, shape] = GetParam();
  const int order = 12;
  const model::Model m = load_model_file(test::model_path(stem));
  const auto jit = jit_compile_long_double(m, memory_only(shape, order));
  const auto ref = make_interpreter<long double>(m);
  const auto c =
      compare_tapes(tape_of<long double>(*jit, order), tape_of<long double>(*ref, order), ref->info().n_vars, order);
  EXPECT_EQ(c.bitwise_equal, c.coefficients) << "worst relative difference " << c.worst;
}

INSTANTIATE_TEST_SUITE_P(ShippedModels, JitLongDouble,
                         ::testing::Combine(::testing::ValuesIn(test::shipped_models()),
                                            ::testing::Values(JitShape::Unrolled, JitShape::Compact)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + to_string(std::get<1>(info.param));
                         });

// FMA contraction and fast math trade the last bits for speed: close, not equal.
TEST(JitFastMath, CloseToTheInterpreter) {
  const model::Model m = load_model_file(test::model_path("functions"));
  const auto ref = make_interpreter<double>(m);
  for (bool fast : {false, true}) {
    for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
      JitOptions o = memory_only(shape, 20);
      o.fp_contract = true;
      o.fast_math = fast;
      const auto jit = jit_compile(m, o);
      const auto c = compare_tapes(tape_of<double>(*jit, 20), tape_of<double>(*ref, 20), ref->info().n_vars, 20);
      EXPECT_LE(c.worst, 1e-12) << "fast_math " << fast << " " << to_string(shape);
    }
  }
}

// The unfused sums (multiply, then add: the arithmetic before the fused
// multiply-adds) differ from the interpreter's fused ones in the last bits.
TEST(JitUnfused, CloseToTheInterpreter) {
  const model::Model m = load_model_file(test::model_path("functions"));
  const auto ref = make_interpreter<double>(m);
  for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
    JitOptions o = memory_only(shape, 20);
    o.fused_multiply_add = false;
    const auto jit = jit_compile(m, o);
    const auto c = compare_tapes(tape_of<double>(*jit, 20), tape_of<double>(*ref, 20), ref->info().n_vars, 20);
    EXPECT_LE(c.worst, 1e-12) << to_string(shape);
  }
}

}  // namespace
}  // namespace taylorc
