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
#include "tests/batch/batch_inputs.hpp"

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
  const auto jit = jit_compile_batch(m, width);
  const auto interp = make_batch_interpreter<double>(m, jit->width());
  const auto& scalar = dynamic_cast<const InterpretedKernel<double>&>(interp->scalar());
  const Decomposition& d = scalar.lowered().dynamics;
  const KernelInfo& info = interp->info();
  const int w = jit->width();
  // The ball: any branch in any lane; the others: their arguments' branches.
  const Branches mode = file == "ball.ode" ? Branches::Shifted : Branches::FromState;
  for (const int order : {0, 5, 19}) {
    SCOPED_TRACE(file + " W=" + std::to_string(w) + " order " + std::to_string(order));
    batch_test::Batch a(scalar, w, order, 7 + static_cast<unsigned>(order), mode);
    batch_test::Batch b(scalar, w, order, 7 + static_cast<unsigned>(order), mode);
    jit->jet(a.tape.data(), order, a.in);
    interp->jet(b.tape.data(), order, b.in);
    batch_test::Comparison c;
    for (int j = 0; j < w; ++j)
      ASSERT_TRUE(c.lane(d, a.lanes[static_cast<std::size_t>(j)].branches, a.tape, order, w, j,
                         [&](int v, int k) { return b.tape[batch_index(v, k, order, w, j)]; }));
    const int compared = c.compared, nans = c.nans;
    EXPECT_GE(2 * compared, w * info.n_vars * (order + 1));
    EXPECT_LT(nans, compared / 10 + 1) << "the inputs make the test vacuous";
  }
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
  const model::Model m = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/ball.ode");
  const auto kernel = jit_compile_batch(m);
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
  BatchTaylorIntegrator<double> bi(*kernel, opts);
  bi.run(n, setup, [&](int i, const TaylorIntegrator<double>& ti, const PropagateResult<double>& r) {
    outcomes[static_cast<std::size_t>(i)] = ti.outcome(r);
    logs[static_cast<std::size_t>(i)] = ti.event_log();
    states[static_cast<std::size_t>(i)] = ti.state();
  });
  EXPECT_GT(bi.stats().lane_steps, 0);
  for (int i = 0; i < n; ++i) {
    TaylorIntegrator<double> ti(kernel->scalar(), opts);
    EXPECT_EQ(outcomes[static_cast<std::size_t>(i)], ti.outcome(ti.propagate_until(setup(i, ti)))) << i;
    const auto& want = ti.event_log();
    const auto& got = logs[static_cast<std::size_t>(i)];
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

}  // namespace
}  // namespace taylorc
