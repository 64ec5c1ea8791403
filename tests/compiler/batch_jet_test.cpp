// The lane ABI (runtime/kernel/batch_kernel.hpp) on the batch interpreter:
// lane j of a batch jet equals the scalar interpreter's jet at lane j's
// inputs, bit for bit, for W = 1, 2, 4, 8, with every lane at its own state,
// time, parameters, modes, piecewise branches and table segments.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "compiler/backend/interp/batch_interpreter.hpp"
#include "compiler/check/load.hpp"
#include "tests/batch/batch_inputs.hpp"

namespace taylorc {
namespace {

using batch_test::Branches;

constexpr int kOrder = 19;

void check_model(const std::string& file, int width, Branches branches_mode = Branches::Shifted) {
  SCOPED_TRACE(file + " W=" + std::to_string(width));
  const model::Model m = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + file);
  const auto batch = make_batch_interpreter<double>(m, width);
  const auto& scalar = dynamic_cast<const InterpretedKernel<double>&>(batch->scalar());
  const KernelInfo& info = batch->info();
  const Decomposition& d = scalar.lowered().dynamics;
  ASSERT_EQ(batch->width(), width);

  batch_test::Batch b(scalar, width, kOrder, 42 + static_cast<unsigned>(width), branches_mode);
  batch->jet(b.tape.data(), kOrder, b.in);

  const std::size_t stride = kOrder + 1;
  batch_test::Comparison c;
  for (int j = 0; j < width; ++j) {
    const batch_test::LaneInputs& l = b.lanes[static_cast<std::size_t>(j)];
    std::vector<double> want(static_cast<std::size_t>(info.n_vars) * stride);
    for (int i = 0; i < info.n_states; ++i)
      want[static_cast<std::size_t>(i) * stride] = l.x[static_cast<std::size_t>(i)];
    scalar.jet(want.data(), kOrder, b.scalar_inputs(j));
    ASSERT_TRUE(c.lane(d, l.branches, b.tape, kOrder, width, j, [&](int v, int k) {
      return want[static_cast<std::size_t>(v) * stride + static_cast<std::size_t>(k)];
    }));
  }
  const int compared = c.compared, nans = c.nans;
  EXPECT_GT(compared, width * info.n_vars);
  EXPECT_LT(nans, compared / 10) << "the inputs make the test vacuous";
}

class BatchJet : public ::testing::TestWithParam<int> {};

TEST_P(BatchJet, KeplerLanesAtDifferentEccentricities) { check_model("kepler.ode", GetParam()); }
// Piecewise drag in a different branch, the wind table in a different
// segment and the bounce mode at a different value in every lane.
TEST_P(BatchJet, BallLanesInDifferentBranchesAndSegments) { check_model("ball.ode", GetParam()); }
// HORUS: atmosphere, Mach and wind piecewise/table definitions per lane.
TEST_P(BatchJet, HorusWindLanesInDifferentBranchesAndSegments) {
  check_model("horus_wind.ode", GetParam(), Branches::FromState);
}

INSTANTIATE_TEST_SUITE_P(Widths, BatchJet, ::testing::Values(1, 2, 4, 8));

TEST(BatchJet, BallHasThreeBranchesAndATable) {
  // The ball's three drag branches are all present in a batch of 4 (so the
  // test above exercises per-lane selection, not one branch for all).
  const model::Model m = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/ball.ode");
  const auto k = make_interpreter<double>(m);
  ASSERT_EQ(k->info().piecewise.size(), 1u);
  EXPECT_EQ(k->info().piecewise[0].breakpoints.size(), 2u);
  EXPECT_EQ(k->info().tables.size(), 1u);
}

TEST(BatchJet, RejectsWidthsOutsideOneToEight) {
  const model::Model m = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/kepler.ode");
  EXPECT_THROW(make_batch_interpreter<double>(m, 0), std::invalid_argument);
  EXPECT_THROW(make_batch_interpreter<double>(m, 9), std::invalid_argument);
}

}  // namespace
}  // namespace taylorc
