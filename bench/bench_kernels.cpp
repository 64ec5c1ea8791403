// ns per Taylor jet (all coefficients of one step) and per full integrator
// step, generated C++ vs the interpreter, for Kepler and the paper's Eq. 13.
//
//   build/bench/bench_kernels --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "bench_model_example13/example13.hpp"
#include "bench_model_kepler/kepler.hpp"
#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "kepler_orbits.hpp"
#include "runtime/integrator/taylor_integrator.hpp"

namespace {

using taylorc::Kernel;

std::unique_ptr<Kernel<double>> kernel(const std::string& model, bool generated) {
  if (generated) {
    if (model == "kepler") return taylorc::generated::kepler::make_kernel<double>();
    return taylorc::generated::example13::make_kernel<double>();
  }
  return taylorc::make_interpreter<double>(
      taylorc::load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + model + ".ode"));
}

// One jet per iteration at order K = range(0), as a step computes it (the
// output-only rows skipped).
void jet(benchmark::State& state, const std::string& model, bool generated) {
  const auto k = kernel(model, generated);
  const auto& info = k->info();
  const int order = static_cast<int>(state.range(0));
  std::vector<double> params = info.default_params;
  std::vector<double> x(static_cast<std::size_t>(info.n_states));
  k->initial_state(params.data(), x.data());
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars * (order + 1)));
  taylorc::StepInputs<double> in;
  in.params = params.data();
  in.skip_outputs = 1;  // what an integrator step computes
  for (auto _ : state) {
    for (int i = 0; i < info.n_states; ++i)
      tape[static_cast<std::size_t>(i * (order + 1))] = x[static_cast<std::size_t>(i)];
    k->jet(tape.data(), order, in);
    benchmark::DoNotOptimize(tape.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_coeff"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * (order + 1) * info.n_vars,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["aux_vars"] = info.n_vars - info.n_states;
}

// Kepler e = 0.5, 100 orbits at tol 1e-15 (the heyoka comparison), fixed order.
void kepler_orbits(benchmark::State& state, bool generated) {
  taylorc::bench::kepler_orbits(state, *kernel("kepler", generated), static_cast<int>(state.range(0)));
}

}  // namespace

BENCHMARK_CAPTURE(jet, kepler_cpp, "kepler", true)->Arg(10)->Arg(11)->Arg(19)->Arg(20)->Arg(30);
BENCHMARK_CAPTURE(jet, kepler_interp, "kepler", false)->Arg(10)->Arg(20)->Arg(30);
BENCHMARK_CAPTURE(jet, example13_cpp, "example13", true)->Arg(10)->Arg(20)->Arg(30);
BENCHMARK_CAPTURE(jet, example13_interp, "example13", false)->Arg(10)->Arg(20)->Arg(30);
BENCHMARK_CAPTURE(kepler_orbits, cpp, true)->Arg(11)->Arg(19)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(kepler_orbits, interp, false)->Arg(11)->Arg(19)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
