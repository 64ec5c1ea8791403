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

// The ball on JIT kernels: the batch integrator gives the scalar JIT
// integrator's event logs and final states, bit for bit.
TEST(BatchJit, BallBatchIntegratorMatchesTheScalarJitIntegrator) {
  const auto kernel = jit_compile_batch(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/ball.ode"));
  batch_test::expect_ball_batch_matches_scalar(*kernel);
}

}  // namespace
}  // namespace taylorc
