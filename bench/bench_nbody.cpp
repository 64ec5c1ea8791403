// Cost as the model grows (issue 10): the N-body problem (bench/nbody_model.hpp)
// at order 19, tol 1e-15, for N = 3, 10, 30 on the LLVM JIT, as heyoka's
// nbody_heyoka anchor measures it: cold compile time (no cache) and
// microseconds per integrator step.
//
//   build/bench/bench_nbody --benchmark_counters_tabular=true
//   build/bench/bench_nbody --write-init=DIR   # DIR/nbody<N>.{ode,init} for nbody_heyoka
//
// Unrolled N > 3 compiles for tens of seconds: nbody_step/unrolled runs N = 3 only.
#include <benchmark/benchmark.h>

#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "bench/nbody_model.hpp"
#include "compiler/backend/llvm/kernel_cache.hpp"
#include "compiler/check/load.hpp"
#include "runtime/integrator/taylor_integrator.hpp"

namespace {

using taylorc::JitShape;

const taylorc::model::Model& model(int n) {
  static std::map<int, taylorc::model::Model> models;
  auto it = models.find(n);
  if (it == models.end())
    it = models.emplace(n, taylorc::load_model_string(taylorc::bench::nbody_model(n).model, "nbody.ode")).first;
  return it->second;
}

taylorc::JitOptions options(JitShape shape) {
  taylorc::JitOptions o;
  o.shape = shape;
  o.order = 19;
  o.use_disk_cache = false;
  return o;
}

// Cold compilation (a fresh compiler, no disk cache), ms.
void nbody_compile(benchmark::State& state, JitShape shape) {
  const int n = static_cast<int>(state.range(0));
  double ms = 0;
  for (auto _ : state) {
    taylorc::JitCompiler fresh;
    const auto k = fresh.get<double>(model(n), options(shape));
    ms += k->stats().compile_ms;
    state.counters["ir_instructions"] = static_cast<double>(k->stats().ir_instructions);
  }
  state.counters["ms"] = ms / static_cast<double>(state.iterations());
}

// Integrator steps at order 19, tol 1e-15, from the model's initial state
// over t in [0, 20] (about three inner orbits).
void nbody_step(benchmark::State& state, JitShape shape) {
  const int n = static_cast<int>(state.range(0));
  const auto k = taylorc::JitCompiler::global().get<double>(model(n), options(shape));
  taylorc::TaylorOptions<double> opts;
  opts.order = 19;
  opts.tol_abs = opts.tol_rel = 1e-15;
  std::int64_t steps = 0;
  for (auto _ : state) {
    taylorc::TaylorIntegrator<double> ti(*k, opts);
    const auto r = ti.propagate_until(20.0);
    steps += r.n_steps;
    benchmark::DoNotOptimize(ti.state().data());
  }
  state.counters["steps"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
  // CPU seconds / (steps * 1e-6): microseconds per step.
  state.counters["us_per_step"] =
      benchmark::Counter(static_cast<double>(steps) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// --write-init=DIR: the models and their states for nbody_heyoka.
bool write_init(int argc, char** argv) {
  const char* flag = "--write-init=";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], flag, std::strlen(flag)) != 0) continue;
    const std::string dir = argv[i] + std::strlen(flag);
    for (int n : {3, 10, 30}) {
      const auto nb = taylorc::bench::nbody_model(n);
      std::ofstream(dir + "/nbody" + std::to_string(n) + ".ode") << nb.model;
      std::ofstream init(dir + "/nbody" + std::to_string(n) + ".init");
      init.precision(17);
      for (double v : nb.state) init << v << " ";
      init << "\n";
    }
    return true;
  }
  return false;
}

}  // namespace

BENCHMARK_CAPTURE(nbody_compile, compact, JitShape::Compact)
    ->Arg(3)
    ->Arg(10)
    ->Arg(30)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(nbody_step, compact, JitShape::Compact)->Arg(3)->Arg(10)->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(nbody_step, unrolled, JitShape::Unrolled)->Arg(3)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  if (write_init(argc, argv)) return 0;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
