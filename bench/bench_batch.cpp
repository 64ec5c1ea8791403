// Batch mode (issue 12): the Kepler jet in ns per trajectory-step at orders
// 11 and 19, scalar JIT kernels (compact and unrolled) against the JIT's
// batch kernels of W lanes (compact and unrolled shapes on <W x double>):
// the time of one batch call divided by W. And whole integrations (BM_*Integration): Kepler,
// 100 orbits from pericentre at e = 0.5 (+1e-3 per lane), tol 1e-8 (order
// 11) and 1e-15 (order 19), heyoka's anchor problem (kepler_heyoka), in ns
// per trajectory-step: scalar TaylorIntegrator vs BatchTaylorIntegrator of W
// lanes. BM_Cpp*: the generated C++ kernels (bench_model_kepler: the scalar
// kernel unrolled at 11 and 19, the batch kernels' loop form on VecLanes<W>).
// docs/batch.md has the numbers.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "bench_model_kepler/kepler.hpp"
#include "bench_model_kepler/kepler_batch.hpp"
#include "compiler/backend/llvm/batch_jit.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/check/load.hpp"
#include "runtime/batch/batch_integrator.hpp"

namespace {

using namespace taylorc;

const model::Model& kepler() {
  static const model::Model m = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/kepler.ode");
  return m;
}

void time_scalar_jet(benchmark::State& state, const Kernel<double>& kernel, int order) {
  const Kernel<double>* k = &kernel;
  std::vector<double> tape(static_cast<std::size_t>(k->info().n_vars * (order + 1)));
  const double x0[4] = {0.5, 0.0, 0.0, 1.7320508075688772};
  const std::vector<double> params(k->info().default_params.begin(), k->info().default_params.end());
  StepInputs<double> in;
  in.params = params.data();
  in.skip_outputs = 1;
  for (auto _ : state) {
    for (int i = 0; i < 4; ++i) tape[static_cast<std::size_t>(i * (order + 1))] = x0[i];
    k->jet(tape.data(), order, in);
    benchmark::DoNotOptimize(tape.data());
  }
  state.counters["ns_per_trajectory_step"] = benchmark::Counter(
      static_cast<double>(state.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void scalar_jet(benchmark::State& state, JitShape shape) {
  const int order = static_cast<int>(state.range(0));
  JitOptions opts;
  opts.order = order;
  opts.shape = shape;
  time_scalar_jet(state, *jit_compile(kepler(), opts), order);
}

void time_batch_jet(benchmark::State& state, const BatchKernel<double>& kernel, int order) {
  const BatchKernel<double>* k = &kernel;
  const int w = k->width();
  const KernelInfo& info = k->info();
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars * (order + 1) * w));
  std::vector<double> params(static_cast<std::size_t>(info.n_params * w)), t(static_cast<std::size_t>(w), 0.0);
  for (int p = 0; p < info.n_params; ++p)
    for (int j = 0; j < w; ++j)
      params[static_cast<std::size_t>(p * w + j)] = info.default_params[static_cast<std::size_t>(p)];
  BatchInputs<double> in;
  in.t = t.data();
  in.params = params.data();
  in.skip_outputs = 1;
  for (auto _ : state) {
    for (int j = 0; j < w; ++j) {
      const double e = 0.1 + 0.1 * j;  // a different orbit per lane
      tape[batch_index(0, 0, order, w, j)] = 1 - e;
      tape[batch_index(1, 0, order, w, j)] = 0;
      tape[batch_index(2, 0, order, w, j)] = 0;
      tape[batch_index(3, 0, order, w, j)] = std::sqrt((1 + e) / (1 - e));
    }
    k->jet(tape.data(), order, in);
    benchmark::DoNotOptimize(tape.data());
  }
  state.counters["ns_per_trajectory_step"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * w, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void batch_jet(benchmark::State& state, JitShape shape) {
  const int order = static_cast<int>(state.range(0));
  const int w = static_cast<int>(state.range(1));
  JitOptions opts;
  opts.order = order;
  opts.shape = shape;
  time_batch_jet(state, *jit_compile_batch(kepler(), w, opts), order);
}

// heyoka's anchor (kepler_heyoka.cpp): the orbit of lane l at e = 0.5 + 1e-3 l.
// Built in place (copying a 4-element buffer into a Vector makes GCC 12 warn
// about Eigen's 8-wide AVX-512 copy path, which that size never takes).
Vector<double> kepler_start(int lane) {
  const double e = 0.5 + 1e-3 * lane;
  Vector<double> x(4);
  x << 1 - e, 0.0, 0.0, std::sqrt((1 + e) / (1 - e));
  return x;
}

TaylorOptions<double> kepler_options(int order) {
  TaylorOptions<double> o;
  o.order = order;
  o.tol_abs = o.tol_rel = order == 11 ? 1e-8 : 1e-15;
  return o;
}

constexpr double kKeplerEnd = 100 * 2 * M_PI;

void scalar_integration(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  JitOptions opts;
  opts.order = order;  // the JIT's choice for this order: unrolled for Kepler
  const auto k = jit_compile(kepler(), opts);
  std::int64_t steps = 0;
  for (auto _ : state) {
    TaylorIntegrator<double> ti(*k, kepler_options(order));
    ti.set_state(kepler_start(0));
    steps += ti.propagate_until(kKeplerEnd).n_steps;
  }
  state.counters["ns_per_trajectory_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void batch_integration(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  const int w = static_cast<int>(state.range(1));
  JitOptions opts;
  opts.order = order;  // the JIT's choice for this order: unrolled for Kepler
  const auto k = jit_compile_batch(kepler(), w, opts);
  std::int64_t steps = 0, rounds = 0, scalar_jets = 0;
  for (auto _ : state) {
    BatchTaylorIntegrator<double> bi(*k, kepler_options(order));
    bi.run(
        w,
        [&](int i, TaylorIntegrator<double>& lane) {
          lane.set_state(kepler_start(i));
          return kKeplerEnd;
        },
        [&](int, const TaylorIntegrator<double>&, const PropagateResult<double>& r) { steps += r.n_steps; });
    rounds += bi.stats().rounds;
    scalar_jets += bi.stats().scalar_jets;
  }
  // Per trajectory-step: batch jet calls and jets the lanes' scalar kernel
  // recomputed (LaneKernel fallbacks).
  state.counters["rounds_per_step"] = static_cast<double>(rounds) / static_cast<double>(steps);
  state.counters["scalar_jets_per_step"] = static_cast<double>(scalar_jets) / static_cast<double>(steps);
  state.counters["ns_per_trajectory_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ScalarCompact(benchmark::State& s) { scalar_jet(s, JitShape::Compact); }
void BM_ScalarUnrolled(benchmark::State& s) { scalar_jet(s, JitShape::Unrolled); }
void BM_BatchCompact(benchmark::State& s) { batch_jet(s, JitShape::Compact); }
void BM_BatchUnrolled(benchmark::State& s) { batch_jet(s, JitShape::Unrolled); }
void BM_CppScalar(benchmark::State& s) {
  time_scalar_jet(s, *generated::kepler::make_kernel<double>(), static_cast<int>(s.range(0)));
}
void BM_CppBatch(benchmark::State& s) {
  time_batch_jet(s, *generated::kepler::make_batch_kernel(static_cast<int>(s.range(1))), static_cast<int>(s.range(0)));
}

}  // namespace

BENCHMARK(BM_ScalarCompact)->Arg(11)->Arg(19);
BENCHMARK(BM_ScalarUnrolled)->Arg(11)->Arg(19);
BENCHMARK(BM_BatchCompact)->ArgsProduct({{11, 19}, {1, 2, 4, 8}});
BENCHMARK(BM_BatchUnrolled)->ArgsProduct({{11, 19}, {1, 2, 4, 8}});
BENCHMARK(BM_CppScalar)->Arg(11)->Arg(19);
BENCHMARK(BM_CppBatch)->ArgsProduct({{11, 19}, {2, 4, 8}});
BENCHMARK(scalar_integration)->Arg(11)->Arg(19)->Unit(benchmark::kMillisecond);
BENCHMARK(batch_integration)->ArgsProduct({{11, 19}, {1, 4, 8}})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
