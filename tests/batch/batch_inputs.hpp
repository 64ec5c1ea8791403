// Inputs of a batch for the lane ABI tests: every lane at its own state,
// time, parameters, modes, branches and table segments, and the batch tape
// and BatchInputs built from them (runtime/kernel/batch_kernel.hpp).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "compiler/decompose/decomposition.hpp"
#include "runtime/kernel/batch_kernel.hpp"

namespace taylorc::batch_test {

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

inline LaneInputs lane_inputs(const Kernel<double>& k, int lane, std::mt19937_64& rng, Branches mode) {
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
    // HORUS (FromState): constant in the segment (its table arguments, energy
    // and altitude, are large enough to overflow a cubic's high orders).
    const double slope = mode == Branches::FromState ? 0.0 : 1e-9;
    for (int c = 1; c < kTableSegmentStride - 1; ++c) in.segments.push_back(slope * datum(rng));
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
inline std::vector<V> interleave(const std::vector<LaneInputs>& lanes, std::vector<V> LaneInputs::*field) {
  const std::size_t w = lanes.size(), n = (lanes[0].*field).size();
  std::vector<V> out(n * w);
  for (std::size_t j = 0; j < w; ++j)
    for (std::size_t i = 0; i < n; ++i) out[i * w + j] = (lanes[j].*field)[i];
  return out;
}

// Whether the scalar jet of a lane with these branches computes row v.
inline bool computed(const Decomposition& d, int v, const std::vector<std::int32_t>& branches) {
  if (v < d.n_states) return true;
  const AuxVar& a = d.var(v);
  return a.guard < 0 || branches[static_cast<std::size_t>(a.guard)] == a.guard_branch;
}

// A batch of `width` lanes of kernel k: the lanes' inputs, the batch tape
// (states written) and inputs pointing into this object.
struct Batch {
  std::vector<LaneInputs> lanes;
  std::vector<double> params, modes, segments, t, tape;
  std::vector<std::int32_t> branches;
  BatchInputs<double> in;

  Batch(const Kernel<double>& k, int width, int order, unsigned seed, Branches mode) {
    std::mt19937_64 rng(seed);
    for (int j = 0; j < width; ++j) lanes.push_back(lane_inputs(k, j, rng, mode));
    params = interleave(lanes, &LaneInputs::params);
    modes = interleave(lanes, &LaneInputs::modes);
    segments = interleave(lanes, &LaneInputs::segments);
    branches = interleave(lanes, &LaneInputs::branches);
    for (const LaneInputs& l : lanes) t.push_back(l.t);
    const KernelInfo& info = k.info();
    tape.assign(
        static_cast<std::size_t>(info.n_vars) * static_cast<std::size_t>(order + 1) * static_cast<std::size_t>(width),
        0.0);
    for (int j = 0; j < width; ++j)
      for (int i = 0; i < info.n_states; ++i)
        tape[batch_index(i, 0, order, width, j)] = lanes[static_cast<std::size_t>(j)].x[static_cast<std::size_t>(i)];
    in.t = t.data();
    in.params = params.data();
    in.modes = modes.data();
    in.table_segments = segments.data();
    in.branches = branches.data();
  }
  Batch(const Batch&) = delete;
  Batch& operator=(const Batch&) = delete;

  // Lane j's scalar inputs.
  StepInputs<double> scalar_inputs(int j) const {
    const LaneInputs& l = lanes[static_cast<std::size_t>(j)];
    StepInputs<double> s;
    s.t = l.t;
    s.params = l.params.data();
    s.modes = l.modes.data();
    s.table_segments = l.segments.data();
    s.branches = l.branches.data();
    return s;
  }
};

// Values compared bit for bit (a NaN matches any NaN: its sign and payload
// depend on operand order, which IEEE leaves open).
struct Comparison {
  int compared = 0, nans = 0;
  // got == want; false (with a gtest failure) if not.
  bool same(double got, double want, int lane, int row, int k) {
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(got)) << "lane " << lane << " row " << row << " order " << k;
      ++nans;
      return std::isnan(got);
    }
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(want))
        << "lane " << lane << " row " << row << " order " << k << ": " << got << " vs " << want;
    ++compared;
    return std::bit_cast<std::uint64_t>(got) == std::bit_cast<std::uint64_t>(want);
  }
  // Every row lane j computes, orders 0..order: got's lane j against want(v, k).
  template <class Want>
  bool lane(const Decomposition& d, const std::vector<std::int32_t>& branches, const std::vector<double>& got,
            int order, int width, int j, Want&& want) {
    for (int v = 0; v < d.n_vars(); ++v) {
      if (!computed(d, v, branches)) continue;
      for (int k = 0; k <= order; ++k)
        if (!same(got[batch_index(v, k, order, width, j)], want(v, k), j, v, k)) return false;
    }
    return true;
  }
};

}  // namespace taylorc::batch_test
