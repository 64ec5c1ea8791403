// Kepler e = 0.5, 100 orbits at tol 1e-15 with a fixed order: the per-step
// comparison with the heyoka anchor's kepler_heyoka (bench_kernels for the
// generated C++ and the interpreter, bench_jit for the JIT).
#pragma once

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

#include "runtime/integrator/taylor_integrator.hpp"

namespace taylorc::bench {

inline void kepler_orbits(benchmark::State& state, const Kernel<double>& k, int order) {
  TaylorOptions<double> opts;
  opts.order = order;
  opts.tol_abs = opts.tol_rel = 1e-15;
  std::int64_t steps = 0;
  for (auto _ : state) {
    TaylorIntegrator<double> ti(k, opts);
    const auto r = ti.propagate_until(200.0 * M_PI);
    steps += r.n_steps;
    benchmark::DoNotOptimize(ti.state().data());
  }
  state.counters["steps"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace taylorc::bench
