// The lane ABI (runtime/kernel/batch_kernel.hpp) on the batch interpreter:
// lane j of a batch jet equals the scalar interpreter's jet at lane j's
// inputs, bit for bit, for W = 1, 2, 4, 8, with every lane at its own state,
// time, parameters, modes, piecewise branches and table segments.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "compiler/backend/interp/batch_interpreter.hpp"
#include "compiler/check/load.hpp"

namespace taylorc {
namespace {

constexpr int kOrder = 19;

// Inputs of one lane: the model's defaults perturbed by lane-specific amounts.
struct LaneInputs {
  std::vector<double> x, params, modes, segments;
  std::vector<std::int32_t> branches;
  double t = 0;
};

// Branch choice: any branch in any lane (the models' branches are defined
// everywhere), or the branch the argument's value lies in (HORUS: its
// atmosphere's exponentials overflow far from their layer).
enum class Branches { Shifted, FromState };

LaneInputs lane_inputs(const InterpretedKernel<double>& k, int lane, std::mt19937_64& rng, Branches mode) {
  const KernelInfo& info = k.info();
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  LaneInputs in;
  in.params = info.default_params;
  for (double& p : in.params) p *= 1 + jitter(rng);
  in.x.resize(static_cast<std::size_t>(info.n_states));
  k.initial_state(in.params.data(), in.x.data());
  for (double& x : in.x) x *= 1 + jitter(rng);
  in.modes = info.default_modes;
  for (double& m : in.modes) m += lane;
  // A different segment in every lane: knot x_i, c0 in (0.1, 0.5) (the
  // HORUS control tables are angles), c1..c3 small (the table's argument
  // may be large).
  std::uniform_real_distribution<double> datum(0.1, 0.5);
  for (std::size_t i = 0; i < info.tables.size(); ++i) {
    in.segments.push_back(100.0 * lane);
    in.segments.push_back(datum(rng));
    for (int c = 1; c < kTableSegmentStride - 1; ++c) in.segments.push_back(1e-9 * datum(rng));
  }
  for (const PiecewiseInfo& p : info.piecewise)
    in.branches.push_back(static_cast<std::int32_t>((lane + 1) % (p.breakpoints.size() + 1)));
  if (mode == Branches::FromState) {
    // The arguments at order 0 (they do not depend on the branches).
    std::vector<double> tape(static_cast<std::size_t>(info.n_vars));
    std::copy(in.x.begin(), in.x.end(), tape.begin());
    StepInputs<double> s0;
    s0.params = in.params.data();
    s0.modes = in.modes.data();
    s0.table_segments = in.segments.data();
    s0.branches = in.branches.data();
    k.jet(tape.data(), 0, s0);
    for (std::size_t i = 0; i < info.piecewise.size(); ++i) {
      const PiecewiseInfo& p = info.piecewise[i];
      const double arg = tape[static_cast<std::size_t>(p.arg_var)];
      in.branches[i] = static_cast<std::int32_t>(std::upper_bound(p.breakpoints.begin(), p.breakpoints.end(), arg) -
                                                 p.breakpoints.begin());
    }
  }
  in.t = 0.125 * lane + jitter(rng);
  return in;
}

// Input-major, lane-minor (batch_kernel.hpp).
template <class V>
std::vector<V> interleave(const std::vector<LaneInputs>& lanes, std::vector<V> LaneInputs::*field) {
  const std::size_t w = lanes.size(), n = (lanes[0].*field).size();
  std::vector<V> out(n * w);
  for (std::size_t j = 0; j < w; ++j)
    for (std::size_t i = 0; i < n; ++i) out[i * w + j] = (lanes[j].*field)[i];
  return out;
}

// Whether the scalar jet of a lane with these branches computes row v.
bool computed(const Decomposition& d, int v, const std::vector<std::int32_t>& branches) {
  if (v < d.n_states) return true;
  const AuxVar& a = d.var(v);
  return a.guard < 0 || branches[static_cast<std::size_t>(a.guard)] == a.guard_branch;
}

void check_model(const std::string& file, int width, Branches branches_mode = Branches::Shifted) {
  SCOPED_TRACE(file + " W=" + std::to_string(width));
  const model::Model m = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + file);
  const auto batch = make_batch_interpreter<double>(m, width);
  const auto& scalar = dynamic_cast<const InterpretedKernel<double>&>(batch->scalar());
  const KernelInfo& info = batch->info();
  const Decomposition& d = scalar.lowered().dynamics;
  ASSERT_EQ(batch->width(), width);

  std::mt19937_64 rng(42 + static_cast<unsigned>(width));
  std::vector<LaneInputs> lanes;
  for (int j = 0; j < width; ++j) lanes.push_back(lane_inputs(scalar, j, rng, branches_mode));
  const auto params = interleave(lanes, &LaneInputs::params);
  const auto modes = interleave(lanes, &LaneInputs::modes);
  const auto segments = interleave(lanes, &LaneInputs::segments);
  const auto branches = interleave(lanes, &LaneInputs::branches);
  std::vector<double> t;
  for (const LaneInputs& l : lanes) t.push_back(l.t);

  const std::size_t stride = kOrder + 1;
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars) * stride * static_cast<std::size_t>(width));
  for (int j = 0; j < width; ++j)
    for (int i = 0; i < info.n_states; ++i)
      tape[batch_index(i, 0, kOrder, width, j)] = lanes[static_cast<std::size_t>(j)].x[static_cast<std::size_t>(i)];
  BatchInputs<double> bin;
  bin.t = t.data();
  bin.params = params.data();
  bin.modes = modes.data();
  bin.table_segments = segments.data();
  bin.branches = branches.data();
  batch->jet(tape.data(), kOrder, bin);

  int compared = 0, nans = 0;
  for (int j = 0; j < width; ++j) {
    const LaneInputs& l = lanes[static_cast<std::size_t>(j)];
    std::vector<double> want(static_cast<std::size_t>(info.n_vars) * stride);
    for (int i = 0; i < info.n_states; ++i)
      want[static_cast<std::size_t>(i) * stride] = l.x[static_cast<std::size_t>(i)];
    StepInputs<double> in;
    in.t = l.t;
    in.params = l.params.data();
    in.modes = l.modes.data();
    in.table_segments = l.segments.data();
    in.branches = l.branches.data();
    scalar.jet(want.data(), kOrder, in);
    for (int v = 0; v < info.n_vars; ++v) {
      if (!computed(d, v, l.branches)) continue;
      for (int k = 0; k <= kOrder; ++k) {
        const double got = tape[batch_index(v, k, kOrder, width, j)];
        const double ref = want[static_cast<std::size_t>(v) * stride + static_cast<std::size_t>(k)];
        // A NaN's sign and payload depend on operand order, which IEEE
        // leaves open: NaN matches NaN, everything else bit for bit.
        if (std::isnan(ref)) {
          ASSERT_TRUE(std::isnan(got)) << "lane " << j << " row " << v << " order " << k;
          ++nans;
          continue;
        }
        ASSERT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(ref))
            << "lane " << j << " row " << v << " order " << k << ": " << got << " vs " << ref;
        ++compared;
      }
    }
  }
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

TEST(BatchJet, BranchesDifferAcrossLanes) {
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
