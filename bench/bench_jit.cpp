// The LLVM JIT: compile time (cold, from the disk cache, from memory) and ns
// per Taylor jet for both code shapes, against the interpreter.
//
//   build/bench/bench_jit --benchmark_counters_tabular=true
//
// Jets are timed as integrators call them (skip_outputs set).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/kernel_cache.hpp"
#include "compiler/check/load.hpp"
#include "kepler_orbits.hpp"

namespace {

using taylorc::JitCacheHit;
using taylorc::JitShape;

const taylorc::model::Model& model(const std::string& stem) {
  static std::map<std::string, taylorc::model::Model> models;
  auto it = models.find(stem);
  if (it == models.end())
    it = models.emplace(stem, taylorc::load_model_file(std::string(TAYLORC_MODELS_DIR) + "/" + stem + ".ode")).first;
  return it->second;
}

taylorc::JitOptions options(JitShape shape, int order, const std::string& cache_dir = "", bool quick = true) {
  taylorc::JitOptions o;
  o.quick_codegen = quick;
  o.shape = shape;
  o.order = order;
  o.use_disk_cache = !cache_dir.empty();
  o.cache_dir = cache_dir;
  return o;
}

void jet_loop(benchmark::State& state, const taylorc::Kernel<double>& k, int order) {
  const auto& info = k.info();
  std::vector<double> params = info.default_params;
  std::vector<double> modes = info.default_modes;
  std::vector<double> x(static_cast<std::size_t>(info.n_states));
  k.initial_state(params.data(), x.data());
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars * (order + 1)));
  // Tables and branches at their first segment / branch (zeros).
  std::vector<double> tables(info.table_names.size() * taylorc::kTableSegmentStride, 0.0);
  std::vector<std::int32_t> branches(static_cast<std::size_t>(info.n_piecewise), 0);
  taylorc::StepInputs<double> in;
  in.params = params.data();
  in.modes = modes.data();
  in.table_segments = tables.data();
  in.branches = branches.data();
  in.skip_outputs = 1;  // as an integrator calls it
  for (auto _ : state) {
    for (int i = 0; i < info.n_states; ++i)
      tape[static_cast<std::size_t>(i * (order + 1))] = x[static_cast<std::size_t>(i)];
    k.jet(tape.data(), order, in);
    benchmark::DoNotOptimize(tape.data());
    benchmark::ClobberMemory();
  }
}

// ns per jet at order range(0); backend: 0 the interpreter, 1 Unrolled JIT,
// 2 Compact, 3 Unrolled without quick_codegen (O3 throughout).
void jet(benchmark::State& state, const std::string& stem, int backend) {
  const int order = static_cast<int>(state.range(0));
  std::shared_ptr<const taylorc::Kernel<double>> k;
  if (backend == 0) k = taylorc::make_interpreter<double>(model(stem));
  else
    k = taylorc::JitCompiler::global().get<double>(
        model(stem), options(backend == 2 ? JitShape::Compact : JitShape::Unrolled, order, "", backend != 3));
  jet_loop(state, *k, order);
}

// ns per step of a whole integration on the JIT kernel (Unrolled at
// range(0), as Auto takes it): kepler_orbits.hpp.
void kepler_orbits(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  taylorc::bench::kepler_orbits(
      state, *taylorc::JitCompiler::global().get<double>(model("kepler"), options(JitShape::Unrolled, order)), order);
}

// Wall time of a compilation request. cache: 0 cold (fresh compiler, no
// disk), 1 disk (fresh compiler, warm disk cache), 2 memory.
// quick: JitOptions::quick_codegen.
void compile(benchmark::State& state, const std::string& stem, JitShape shape, int cache, bool quick = true) {
  const int order = static_cast<int>(state.range(0));
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("taylorc-bench-jit-" + std::to_string(::getpid()))).string();
  const auto opts = options(shape, order, cache == 1 ? dir : "", quick);
  taylorc::JitCompiler warm;
  if (cache == 1) taylorc::JitCompiler().get<double>(model(stem), opts);  // fills the disk cache
  if (cache == 2) warm.get<double>(model(stem), opts);
  double ms = 0;
  for (auto _ : state) {
    std::shared_ptr<const taylorc::JitKernel<double>> k;
    if (cache == 2) {
      k = warm.get<double>(model(stem), opts);
    } else {
      taylorc::JitCompiler fresh;
      k = fresh.get<double>(model(stem), opts);
    }
    if (k->stats().cache != (cache == 0 ? JitCacheHit::None : cache == 1 ? JitCacheHit::Disk : JitCacheHit::Memory))
      state.SkipWithError("unexpected cache outcome");
    ms += k->stats().compile_ms;
    state.counters["ir_instructions"] = static_cast<double>(k->stats().ir_instructions);
  }
  state.counters["ms"] = ms / static_cast<double>(state.iterations());
  std::filesystem::remove_all(dir);
}

}  // namespace

BENCHMARK_CAPTURE(jet, kepler_interp, "kepler", 0)->Arg(11)->Arg(19);
BENCHMARK_CAPTURE(jet, kepler_unrolled, "kepler", 1)->Arg(11)->Arg(19);
BENCHMARK_CAPTURE(jet, kepler_compact, "kepler", 2)->Arg(11)->Arg(19);
BENCHMARK_CAPTURE(jet, functions_interp, "functions", 0)->Arg(11)->Arg(19);
BENCHMARK_CAPTURE(jet, functions_unrolled, "functions", 1)->Arg(11)->Arg(19);
BENCHMARK_CAPTURE(jet, functions_compact, "functions", 2)->Arg(11)->Arg(19);
BENCHMARK_CAPTURE(jet, horus_interp, "horus", 0)->Arg(11)->Arg(19);
BENCHMARK_CAPTURE(jet, horus_compact, "horus", 2)->Arg(7)->Arg(11)->Arg(18)->Arg(19);
// compare.py's orders (tol 1e-5, 1e-8, 1e-14), quick code generation (as
// Auto and Unrolled compile them) and O3 throughout.
BENCHMARK_CAPTURE(jet, horus_unrolled, "horus", 1)->Arg(7)->Arg(11)->Arg(18);
BENCHMARK_CAPTURE(jet, horus_unrolled_o3, "horus", 3)->Arg(7)->Arg(11)->Arg(18);
BENCHMARK_CAPTURE(jet, horus_wind_compact, "horus_wind", 2)->Arg(13);
BENCHMARK_CAPTURE(jet, horus_wind_unrolled, "horus_wind", 1)->Arg(13);
BENCHMARK_CAPTURE(jet, horus_wind_unrolled_o3, "horus_wind", 3)->Arg(13);

BENCHMARK(kepler_orbits)->Arg(11)->Arg(19)->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(compile, kepler_unrolled_cold, "kepler", JitShape::Unrolled, 0)
    ->Arg(11)
    ->Arg(19)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(compile, kepler_compact_cold, "kepler", JitShape::Compact, 0)
    ->Arg(11)
    ->Arg(19)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(compile, kepler_unrolled_disk, "kepler", JitShape::Unrolled, 1)
    ->Arg(11)
    ->Arg(19)
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(compile, kepler_compact_disk, "kepler", JitShape::Compact, 1)
    ->Arg(11)
    ->Arg(19)
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(compile, kepler_unrolled_memory, "kepler", JitShape::Unrolled, 2)
    ->Arg(11)
    ->Arg(19)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(compile, kepler_compact_memory, "kepler", JitShape::Compact, 2)
    ->Arg(11)
    ->Arg(19)
    ->Unit(benchmark::kMicrosecond);

// HORUS at compare.py's loosest tolerance (1e-5: order 7): quick code
// generation (as Auto compiles it) and O3 throughout; quick also at 18
// (1e-14), the order whose estimate (kQuickTermsPerSecond) is closest to
// Auto's 1 s budget.
BENCHMARK_CAPTURE(compile, horus_unrolled_cold, "horus", JitShape::Unrolled, 0)
    ->Arg(7)
    ->Arg(18)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(compile, horus_unrolled_o3_cold, "horus", JitShape::Unrolled, 0, false)
    ->Arg(7)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond);

// horus_wind at reentry simulate's default order (tol 1e-10: 13).
BENCHMARK_CAPTURE(compile, horus_wind_unrolled_cold, "horus_wind", JitShape::Unrolled, 0)
    ->Arg(13)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(compile, horus_wind_unrolled_o3_cold, "horus_wind", JitShape::Unrolled, 0, false)
    ->Arg(13)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(compile, horus_wind_compact_cold, "horus_wind", JitShape::Compact, 0)
    ->Arg(13)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(compile, horus_wind_unrolled_disk, "horus_wind", JitShape::Unrolled, 1)
    ->Arg(13)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
