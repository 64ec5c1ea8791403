// The JIT's batch kernels (compiler/backend/llvm/batch_emitter.hpp) against
// the batch interpreter, bit for bit, on every shipped model, W = 1, 2, 4, 8
// and the host's default, orders 0, 5 and 19; and the batch integrator on
// JIT kernels against the scalar integrator on the scalar JIT kernel.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "compiler/backend/interp/batch_interpreter.hpp"
#include "compiler/backend/llvm/batch_jit.hpp"
#include "compiler/check/load.hpp"
#include "runtime/batch/batch_integrator.hpp"
#include "runtime/tables/table_builders.hpp"
#include "tests/batch/ball_batch_check.hpp"
#include "tests/batch/batch_tape_check.hpp"

namespace taylorc {
namespace {

using batch_test::Branches;

std::vector<std::string> shipped_models() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(TAYLORC_MODELS_DIR))
    if (e.path().extension() == ".ode") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void check_model(const std::string& file, int width) {
  const model::Model m = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + file);
  // The ball: any branch in any lane; the others: their arguments' branches.
  batch_test::expect_matches_batch_interpreter(*jit_compile_batch(m, width), m,
                                               file == "ball.ode" ? Branches::Shifted : Branches::FromState);
}

class BatchJit : public ::testing::TestWithParam<int> {};

TEST_P(BatchJit, EveryShippedModelMatchesTheBatchInterpreterBitForBit) {
  const auto models = shipped_models();
  ASSERT_GE(models.size(), 9u);
  for (const std::string& f : models) check_model(f, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Widths, BatchJit, ::testing::Values(1, 2, 4, 8));

TEST(BatchJit, DefaultWidthIsTheHostsWidest) {
  const int w = host_batch_width();
  EXPECT_TRUE(w == 2 || w == 4 || w == 8);
  const auto k = jit_compile_batch(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/kepler.ode"));
  EXPECT_EQ(k->width(), w);
  EXPECT_THROW(jit_compile_batch(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/kepler.ode"), 9), CompileError);
}

// The Unrolled batch shape (batch_unrolled.hpp) at its order, and its
// compact code at the other orders, bit for bit the batch interpreter.
model::Model shipped(const std::string& file) { return load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + file); }

std::shared_ptr<const BatchKernel<double>> unrolled_batch(const model::Model& m, int width, int order) {
  JitOptions o;
  o.shape = JitShape::Unrolled;
  o.order = order;
  auto k = jit_compile_batch(m, width, o);
  EXPECT_EQ(batch_jit_stats(*k)->shape, JitShape::Unrolled);
  EXPECT_EQ(batch_jit_stats(*k)->order, order);
  return k;
}

// Every shipped model at order 5 but, for the test's time (their unrolled
// compiles dominate it), horus.ode (horus_wind.ode without the wind) and
// horus_cartesian.ode (the same row kinds in other coordinates; the compact
// batch test above covers both); horus_wind at order 3.
TEST(BatchJitUnrolled, EveryShippedModelMatchesTheBatchInterpreterAtItsOrder) {
  for (const std::string& f : shipped_models()) {
    if (f == "horus.ode" || f == "horus_cartesian.ode") continue;
    const model::Model m = shipped(f);
    const Branches mode = f == "ball.ode" ? Branches::Shifted : Branches::FromState;
    const int order = f == "horus_wind.ode" ? 3 : 5;
    batch_test::expect_matches_batch_interpreter(*unrolled_batch(m, 4, order), m, mode, {order});
  }
}

// The other widths at order 19; order 0 runs the compact code.
TEST(BatchJitUnrolled, KeplerAndTheBallAtOrder19AndTheCompactCodeForOthers) {
  const std::pair<const char*, int> cases[] = {{"kepler.ode", 8}, {"ball.ode", 2}, {"ball.ode", 1}};
  for (const auto& [f, w] : cases)
    batch_test::expect_matches_batch_interpreter(*unrolled_batch(shipped(f), w, 19), shipped(f), Branches::Shifted,
                                                 {19, 0});
}

// JitShape::Auto (batch_unrolled.hpp): the host's lanes unroll at an order
// whose straight-line code fits kBatchUnrolledMaxAutoCost (HORUS with wind at
// order 11, unrolled_cost 19,092; Kepler at 19, 1,565) and keep the compact
// loops beyond it (HORUS with wind at order 18, 43,662: its 1.2-1.4 MB of
// code ran slower than the loops); lanes wider than the host's vectors keep
// them too, and an explicit Unrolled is obeyed.
TEST(BatchJitUnrolled, AutoUnrollsOnlyCodeThatFitsTheCache) {
  const model::Model wind = shipped("horus_wind.ode"), kepler = shipped("kepler.ode");
  const int w = host_batch_width();
  JitOptions o;
  o.order = 11;
  EXPECT_EQ(batch_jit_shape(wind, w, o), JitShape::Unrolled);
  if (w < 8) {
    EXPECT_EQ(batch_jit_shape(wind, 2 * w, o), JitShape::Compact);
  }
  o.order = 18;
  EXPECT_EQ(batch_jit_shape(wind, w, o), JitShape::Compact);
  o.order = 19;
  EXPECT_EQ(batch_jit_shape(kepler, w, o), JitShape::Unrolled);
  o.order = 18;
  o.shape = JitShape::Unrolled;
  EXPECT_EQ(batch_jit_shape(wind, w, o), JitShape::Unrolled);
}

// The ball on JIT kernels: the batch integrator gives the scalar JIT
// integrator's event logs and final states, bit for bit.
TEST(BatchJit, BallBatchIntegratorMatchesTheScalarJitIntegrator) {
  const auto kernel = jit_compile_batch(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/ball.ode"));
  batch_test::expect_ball_batch_matches_scalar(*kernel);
}

}  // namespace
}  // namespace taylorc
