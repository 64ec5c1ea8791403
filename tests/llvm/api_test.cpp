// The public API around the kernels: IR text, statistics, shape choice, and
// errors reported as exceptions with messages (never a crash).
#include <gtest/gtest.h>

#include <functional>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/check/load.hpp"
#include "jit_test_support.hpp"

namespace taylorc {
namespace {

model::Model kepler() { return load_model_file(test::model_path("kepler")); }

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const CompileError& e) {
    return e.what();
  }
  return "";
}

TEST(JitApi, EmitsReadableIrBeforeAndAfterOptimisation) {
  for (JitShape shape : {JitShape::Unrolled, JitShape::Compact}) {
    const auto raw = emit_llvm_ir(kepler(), test::memory_only(shape, 5), false);
    const auto opt = emit_llvm_ir(kepler(), test::memory_only(shape, 5), true);
    EXPECT_NE(raw.find("define void @taylorc_jet(ptr noalias"), std::string::npos) << raw;
    EXPECT_NE(raw.find("define void @taylorc_initial_state("), std::string::npos);
    EXPECT_NE(opt.find("define void @taylorc_jet("), std::string::npos);
    // The unrolled module holds no compact code: its fallback for other
    // orders is a module of its own, compiled on first use.
    if (shape == JitShape::Compact) EXPECT_NE(raw.find("@taylorc.rec.pow.k("), std::string::npos) << raw;
    else EXPECT_EQ(raw.find("@taylorc.rec."), std::string::npos) << raw;
  }
}

TEST(JitApi, AutoShapeUnrollsSmallModelsWithAKnownOrder) {
  EXPECT_EQ(jit_stats(*jit_compile(kepler(), test::memory_only(JitShape::Auto, 19)))->shape, JitShape::Unrolled);
  EXPECT_EQ(jit_stats(*jit_compile(kepler(), test::memory_only(JitShape::Auto, 0)))->shape, JitShape::Compact);
}

// kepler at order 19 is ~1600 sum terms, ~0.16 s of O3 by the estimate.
TEST(JitApi, AutoShapeUnrollsWithinTheCompileBudget) {
  JitOptions o = test::memory_only(JitShape::Auto, 19);
  o.auto_compile_budget_s = 0.1;
  EXPECT_EQ(jit_stats(*jit_compile(kepler(), o))->shape, JitShape::Compact);
  o.auto_compile_budget_s = 0.2;
  EXPECT_EQ(jit_stats(*jit_compile(kepler(), o))->shape, JitShape::Unrolled);
  o.auto_compile_budget_s = -1.0;
  EXPECT_THROW(jit_compile(kepler(), o), CompileError);
}

TEST(JitApi, StatisticsDescribeTheCompilation) {
  const auto k = jit_compile(kepler(), test::memory_only(JitShape::Unrolled, 7));
  const JitStats* s = jit_stats(*k);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->order, 7);
  EXPECT_GT(s->ir_instructions, 0u);
  EXPECT_GT(s->object_bytes, 0u);
  EXPECT_GE(s->compile_ms, 0.0);
  const auto again = jit_compile(kepler(), test::memory_only(JitShape::Unrolled, 7));
  EXPECT_EQ(jit_stats(*again)->cache, JitCacheHit::Memory);
  EXPECT_EQ(jit_stats(*make_interpreter<double>(kepler())), nullptr);
}

TEST(JitApi, VerboseReportsOnStderr) {
  JitOptions o = test::memory_only(JitShape::Compact, 0);
  o.verbose = true;
  o.fp_contract = true;  // a key not compiled by other tests: a cold compilation
  ::testing::internal::CaptureStderr();
  jit_compile(kepler(), o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("taylorc: jit kepler: compact"), std::string::npos) << err;
}

TEST(JitApi, CompilesFromSourceText) {
  const auto k = jit_compile_string("model decay\nparam r = 0.5\nstate x = 2\nder x = -r * x\n",
                                    test::memory_only(JitShape::Auto, 6));
  const auto tape = test::tape_of<double>(*k, 6);
  double expect = 2.0;  // x_k = x_0 (-r)^k / k!
  for (int j = 0; j <= 6; ++j) {
    EXPECT_DOUBLE_EQ(tape[static_cast<std::size_t>(j)], expect);
    expect *= -0.5 / (j + 1);
  }
}

TEST(JitApi, BadOptionsAreCompileErrors) {
  EXPECT_NE(message_of([] {
              jit_compile(kepler(), test::memory_only(JitShape::Unrolled, 0));
            }).find("needs JitOptions::order"),
            std::string::npos);
  EXPECT_NE(message_of([] { jit_compile(kepler(), test::memory_only(JitShape::Compact, -3)); }).find("out of range"),
            std::string::npos);
  EXPECT_NE(message_of([] {
              jit_compile(kepler(), test::memory_only(JitShape::Unrolled, 5000));
            }).find("use the Compact shape"),
            std::string::npos);
}

TEST(JitApi, BadModelsAreCompileErrors) {
  EXPECT_THROW(jit_compile_string("model broken\nstate x = \n", test::memory_only(JitShape::Auto, 5)), CompileError);
  // A decomposition the front end would never produce: a parameter that
  // does not exist. Rejected before any IR is emitted.
  model::Model m = kepler();
  m.params.clear();
  EXPECT_NE(message_of([&] { jit_compile(m, test::memory_only(JitShape::Compact, 0)); }).find("out of range"),
            std::string::npos);
}

}  // namespace
}  // namespace taylorc
