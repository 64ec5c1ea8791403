// BatchTaylorIntegrator against the scalar TaylorIntegrator, trajectory by
// trajectory: same outcome, step count, event log (G-stops and events, times
// and switches) and final state and time, bit for bit (a lane runs the scalar
// integrator's code on a jet equal to the scalar one bit for bit), for batch
// widths 1, 2, 4, 8 and more trajectories than lanes (refill).
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "compiler/backend/interp/batch_interpreter.hpp"
#include "compiler/check/load.hpp"
#include "runtime/batch/batch_integrator.hpp"
#include "runtime/tables/table_builders.hpp"

namespace taylorc {
namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// What a trajectory leaves behind.
struct Outcome {
  std::string outcome;
  PropagateResult<double> r;
  std::vector<double> x;
  double t = 0;
  std::vector<EventRecord<double>> log;
  bool done = false;
};

Outcome outcome_of(const TaylorIntegrator<double>& ti, const PropagateResult<double>& r) {
  Outcome o;
  o.outcome = ti.outcome(r);
  o.r = r;
  o.x.assign(ti.state().data(), ti.state().data() + ti.state().size());
  o.t = ti.time();
  o.log = ti.event_log();
  o.done = true;
  return o;
}

void expect_same(const Outcome& batch, const Outcome& scalar, int i) {
  SCOPED_TRACE("trajectory " + std::to_string(i));
  ASSERT_TRUE(batch.done);
  EXPECT_EQ(batch.outcome, scalar.outcome);
  EXPECT_EQ(batch.r.status, scalar.r.status);
  EXPECT_EQ(batch.r.n_steps, scalar.r.n_steps);
  EXPECT_EQ(batch.r.n_events, scalar.r.n_events);
  EXPECT_EQ(batch.r.stop_event, scalar.r.stop_event);
  EXPECT_TRUE(same_bits(batch.t, scalar.t)) << batch.t << " vs " << scalar.t;
  ASSERT_EQ(batch.x.size(), scalar.x.size());
  for (std::size_t k = 0; k < batch.x.size(); ++k)
    EXPECT_TRUE(same_bits(batch.x[k], scalar.x[k]) || (std::isnan(batch.x[k]) && std::isnan(scalar.x[k])))
        << "state " << k << ": " << batch.x[k] << " vs " << scalar.x[k];
  ASSERT_EQ(batch.log.size(), scalar.log.size());
  for (std::size_t k = 0; k < batch.log.size(); ++k) {
    const auto &a = batch.log[k], &b = scalar.log[k];
    EXPECT_TRUE(same_bits(a.t, b.t) && a.kind == b.kind && a.index == b.index && a.crossing == b.crossing &&
                a.from == b.from && a.to == b.to)
        << "log entry " << k << " at " << a.t << " vs " << b.t;
  }
}

// Runs n trajectories through the batch integrator and through the scalar
// one (same setup function) and compares them; returns the batch's stats.
BatchStats compare(const model::Model& m, int width, int n, const TaylorOptions<double>& opts,
                   const BatchTaylorIntegrator<double>::Setup& setup, std::vector<Outcome>* out = nullptr) {
  const auto kernel = make_batch_interpreter<double>(m, width);
  std::vector<Outcome> batch(static_cast<std::size_t>(n));
  BatchTaylorIntegrator<double> bi(*kernel, opts);
  bi.run(n, setup, [&](int i, const TaylorIntegrator<double>& ti, const PropagateResult<double>& r) {
    EXPECT_FALSE(batch[static_cast<std::size_t>(i)].done) << "trajectory " << i << " finished twice";
    batch[static_cast<std::size_t>(i)] = outcome_of(ti, r);
  });
  for (int i = 0; i < n; ++i) {
    TaylorIntegrator<double> ti(kernel->scalar(), opts);
    const double t_end = setup(i, ti);
    const auto r = ti.propagate_until(t_end);
    expect_same(batch[static_cast<std::size_t>(i)], outcome_of(ti, r), i);
  }
  EXPECT_EQ(bi.stats().trajectories, n);
  if (out) *out = batch;
  return bi.stats();
}

model::Model load(const std::string& file) { return load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + file); }

TaylorOptions<double> tolerance(double tol) {
  TaylorOptions<double> o;
  o.tol_abs = o.tol_rel = tol;
  return o;
}

class Batch : public ::testing::TestWithParam<int> {};

// Kepler at eccentricities 0.05 .. 0.85: different step sizes and step
// counts per lane; 11 trajectories so that lanes refill.
TEST_P(Batch, KeplerLanesAtDifferentEccentricities) {
  const model::Model m = load("kepler.ode");
  for (const double tol : {1e-8, 1e-15}) {
    SCOPED_TRACE(tol);
    const auto stats = compare(m, GetParam(), 11, tolerance(tol), [](int i, TaylorIntegrator<double>& ti) {
      std::vector<double> p(ti.params().data(), ti.params().data() + ti.params().size());
      p[0] = 0.05 + 0.08 * i;  // e
      ti.set_params(p);
      Vector<double> x0(4);
      x0 << 1 - p[0], 0, 0, std::sqrt((1 + p[0]) / (1 - p[0]));
      ti.set_state(x0);
      return 10.0 + i;
    });
    EXPECT_GT(stats.lane_steps, 11 * 10);
    EXPECT_EQ(stats.scalar_jets, 0);  // no events: every jet from the batch
    if (GetParam() > 1) {
      EXPECT_LT(stats.rounds, stats.lane_steps);
    }
  }
}

// The ball (piecewise drag, wind table, bounce counter, terminal
// timeout): lanes dropped from different heights with different
// restitution and wind bounce at different times, in different drag
// branches and wind segments; odd trajectories run into the timeout.
TEST_P(Batch, BallLanesBouncingAtDifferentTimes) {
  const model::Model m = load("ball.ode");
  std::vector<Outcome> out;
  const auto stats = compare(
      m, GetParam(), 9, tolerance(1e-12),
      [](int i, TaylorIntegrator<double>& ti) {
        Eigen::VectorXd x(5), y(5);
        x << 0.0, 1.0, 3.0, 6.0, 12.0;
        y << 0.0, 0.3 * i, -0.2, 0.5, 0.1 * i;
        ti.set_table("wind", tables::natural_spline_table(x, y));
        std::vector<double> p{9.81, 0.9 - 0.03 * i};  // g, c
        ti.set_params(p);
        Vector<double> x0(2);
        x0 << 10.0 - 0.7 * i, 0.5 * i;
        ti.set_state(x0);
        return i % 2 ? 40.0 : 7.0 + i;
      },
      &out);
  EXPECT_GT(stats.lane_steps, 0);
  // Not vacuous: bounces, drag-branch and wind-segment G-stops at
  // different times in every trajectory, timeouts and t_end both reached.
  std::vector<double> first_bounce;
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].outcome, i % 2 ? "timeout" : "t_end") << i;
    std::array<int, 3> kinds{};
    for (const auto& e : out[i].log) {
      ++kinds[static_cast<std::size_t>(e.kind)];
      if (e.kind == EventKind::user && e.index == 0 && first_bounce.size() == i) first_bounce.push_back(e.t);
    }
    for (int k : kinds) EXPECT_GT(k, 0) << "trajectory " << i;
  }
  ASSERT_EQ(first_bounce.size(), out.size());
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_NE(first_bounce[i], first_bounce[i - 1]);
}

// One trajectory starts at the singularity r = 0 (non-finite at once),
// another runs into it; the other lanes finish.
TEST_P(Batch, ALaneGoesNonFiniteWhileTheOthersFinish) {
  const model::Model m = load("kepler.ode");
  std::vector<Outcome> seen;
  const auto kernel = make_batch_interpreter<double>(m, GetParam());
  auto setup = [](int i, TaylorIntegrator<double>& ti) {
    Vector<double> x0(4);
    if (i == 2) x0 << 0, 0, 0, 1;            // r = 0
    else if (i == 4) x0 << 1, 0, -1e300, 0;  // overflows in the first step
    else x0 << 1, 0, 0, 1;                   // circular
    ti.set_state(x0);
    return 6.0;
  };
  const auto stats = compare(m, GetParam(), 6, tolerance(1e-12), setup);
  BatchTaylorIntegrator<double> bi(*kernel, tolerance(1e-12));
  std::vector<std::string> outcomes(6);
  bi.run(6, setup, [&](int i, const TaylorIntegrator<double>& ti, const PropagateResult<double>& r) {
    outcomes[static_cast<std::size_t>(i)] = ti.outcome(r);
  });
  EXPECT_EQ(outcomes[2], "non-finite");
  EXPECT_NE(outcomes[4], "t_end");
  for (int i : {0, 1, 3, 5}) EXPECT_EQ(outcomes[static_cast<std::size_t>(i)], "t_end") << i;
  EXPECT_GT(stats.lane_steps, 0);
}

INSTANTIATE_TEST_SUITE_P(Widths, Batch, ::testing::Values(1, 2, 4, 8));

TEST(Batch, NoTrajectoriesIsNoWork) {
  const auto kernel = make_batch_interpreter<double>(load("kepler.ode"), 4);
  BatchTaylorIntegrator<double> bi(*kernel, tolerance(1e-10));
  int calls = 0;
  bi.run(
      0, [&](int, TaylorIntegrator<double>&) { return ++calls, 1.0; },
      [&](int, const TaylorIntegrator<double>&, const PropagateResult<double>&) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(bi.stats().rounds, 0);
  EXPECT_THROW(bi.run(-1, nullptr, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace taylorc
