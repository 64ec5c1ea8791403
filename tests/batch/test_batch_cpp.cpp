// The generated C++ batch kernels (taylorc emit-cpp --batch, built with
// taylorc_add_model(... BATCH ...): Kepler at W = 2, 4, 8, the ball at 4, 8,
// the elementary-function model at 4) against the batch interpreter, bit for
// bit, at orders 0, 5, 19; and the batch integrator on a generated batch
// kernel against the scalar integrator on the generated scalar kernel.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "compiler/check/load.hpp"
#include "model_ball/ball_batch.hpp"
#include "model_functions/functions_batch.hpp"
#include "model_kepler/kepler_batch.hpp"
#include "tests/batch/ball_batch_check.hpp"
#include "tests/batch/batch_tape_check.hpp"

namespace taylorc {
namespace {

using batch_test::Branches;

model::Model shipped(const std::string& file) { return load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + file); }

TEST(BatchCpp, KeplerMatchesTheBatchInterpreterBitForBit) {
  for (const int w : {2, 4, 8}) {
    const auto k = generated::kepler::make_batch_kernel(w);
    ASSERT_EQ(k->width(), w);
    batch_test::expect_matches_batch_interpreter(*k, shipped("kepler.ode"), Branches::FromState);
  }
}

// Lanes in different drag branches (blends and guarded rows), wind segments
// and modes.
TEST(BatchCpp, BallMatchesTheBatchInterpreterBitForBit) {
  for (const int w : {4, 8})
    batch_test::expect_matches_batch_interpreter(*generated::ball::make_batch_kernel(w), shipped("ball.ode"),
                                                 Branches::Shifted);
}

// Every elementary function of the language (the lane-by-lane libm calls).
TEST(BatchCpp, FunctionsMatchTheBatchInterpreterBitForBit) {
  batch_test::expect_matches_batch_interpreter(*generated::functions::make_batch_kernel(4), shipped("functions.ode"),
                                               Branches::FromState);
}

TEST(BatchCpp, BallBatchIntegratorMatchesTheScalarGeneratedIntegrator) {
  batch_test::expect_ball_batch_matches_scalar(*generated::ball::make_batch_kernel(4));
}

TEST(BatchCpp, AWidthNotGeneratedIsAnError) {
  EXPECT_EQ(sizeof generated::kepler::batch_widths / sizeof(int), 3u);
  EXPECT_THROW(generated::kepler::make_batch_kernel(1), std::invalid_argument);
  EXPECT_THROW(generated::kepler::make_batch_kernel(16), std::invalid_argument);
}

}  // namespace
}  // namespace taylorc
