// The ball on a batch kernel: the batch integrator (11 trajectories bouncing
// at different times, in different drag branches and wind segments) gives
// the scalar integrator's outcomes, event logs and final states on the batch
// kernel's scalar(), bit for bit. For any backend's batch kernel.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/batch/batch_integrator.hpp"
#include "runtime/tables/table_builders.hpp"

namespace taylorc::batch_test {

inline void expect_ball_batch_matches_scalar(const BatchKernel<double>& kernel) {
  TaylorOptions<double> opts;
  opts.tol_abs = opts.tol_rel = 1e-13;
  auto setup = [](int i, TaylorIntegrator<double>& ti) {
    Eigen::VectorXd x(4), y(4);
    x << 0.0, 2.5, 6.0, 12.0;
    y << 0.1 * i, -0.2, 0.4, 0.0;
    ti.set_table("wind", tables::natural_spline_table(x, y));
    Vector<double> x0(2);
    x0 << 10.0 - 0.5 * i, 0.0;
    ti.set_state(x0);
    return 12.0 + i;
  };
  const int n = 11;
  std::vector<std::vector<EventRecord<double>>> logs(n);
  std::vector<Vector<double>> states(n);
  std::vector<std::string> outcomes(n);
  BatchTaylorIntegrator<double> bi(kernel, opts);
  bi.run(n, setup, [&](int i, const TaylorIntegrator<double>& ti, const PropagateResult<double>& r) {
    outcomes[static_cast<std::size_t>(i)] = ti.outcome(r);
    logs[static_cast<std::size_t>(i)] = ti.event_log();
    states[static_cast<std::size_t>(i)] = ti.state();
  });
  EXPECT_GT(bi.stats().lane_steps, 0);
  for (int i = 0; i < n; ++i) {
    TaylorIntegrator<double> ti(kernel.scalar(), opts);
    EXPECT_EQ(outcomes[static_cast<std::size_t>(i)], ti.outcome(ti.propagate_until(setup(i, ti)))) << i;
    const auto& want = ti.event_log();
    const auto& got = logs[static_cast<std::size_t>(i)];
    EXPECT_GE(want.size(), 2u) << i << ": the ball bounces";
    ASSERT_EQ(got.size(), want.size()) << i;
    for (std::size_t e = 0; e < got.size(); ++e)
      EXPECT_TRUE(std::bit_cast<std::uint64_t>(got[e].t) == std::bit_cast<std::uint64_t>(want[e].t) &&
                  got[e].kind == want[e].kind && got[e].index == want[e].index)
          << i << " entry " << e;
    for (int k = 0; k < 2; ++k)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(states[static_cast<std::size_t>(i)][k]),
                std::bit_cast<std::uint64_t>(ti.state()[k]));
  }
}

}  // namespace taylorc::batch_test
