// Cost of sensitivities (docs/sensitivities.md): a HORUS flight (the
// default profile, no wind, tolerance 1e-10, to the terminal event) with
// 12 first-order sensitivities against the plain flight, JIT and
// interpreter. The 12: the entry state (H0, tau0, delta0, V0, gamma0,
// chi0), mass, S_ref, R_N, the target (tau_T, delta_T) and Q's initial value.
//
//   build/bench/bench_sensitivity --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/check/load.hpp"
#include "compiler/sensitivity/augment.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/tables/table_builders.hpp"

namespace {

using namespace taylorc;

const std::vector<std::string> kWrt = {"H0",   "tau0",  "delta0", "V0",    "gamma0",  "chi0",
                                       "mass", "S_ref", "R_N",    "tau_T", "delta_T", "Q"};

std::shared_ptr<const Kernel<double>> kernel(bool sens, bool jit) {
  static std::map<std::pair<bool, bool>, std::shared_ptr<const Kernel<double>>> cache;
  auto& k = cache[{sens, jit}];
  if (!k) {
    model::Model m = load_model_file(std::string(TAYLORC_MODELS_DIR) + "/horus.ode");
    if (sens) m = sensitivity::augment(m, kWrt);
    if (jit) {
      JitOptions o;
      o.use_disk_cache = false;
      k = jit_compile(m, o);
    } else {
      k = make_interpreter<double>(m);
    }
  }
  return k;
}

int param_offset(const KernelInfo& info, const std::string& name) {
  for (const auto& p : info.params)
    if (p.name == name) return p.offset;
  return -1;
}

void flight(benchmark::State& state, bool sens, bool jit) {
  const auto k = kernel(sens, jit);
  const KernelInfo& info = k->info();
  std::vector<double> p = info.default_params;
  // The application's control tables: pchip through the nodes, E increasing.
  Eigen::VectorXd E(6), a(6), s(6);
  const int pe = param_offset(info, "E_nodes"), pa = param_offset(info, "alpha_nodes"),
            ps = param_offset(info, "sigma_nodes");
  for (int i = 0; i < 6; ++i) {
    E[i] = p[static_cast<std::size_t>(pe + 5 - i)];
    a[i] = p[static_cast<std::size_t>(pa + 5 - i)];
    s[i] = p[static_cast<std::size_t>(ps + 5 - i)];
  }
  const auto alpha = std::make_shared<const tables::Table>(tables::pchip_table(E, a));
  const auto sigma = std::make_shared<const tables::Table>(tables::pchip_table(E, s));
  std::vector<double> x0(static_cast<std::size_t>(info.n_states));
  k->initial_state(p.data(), x0.data());
  std::int64_t steps = 0, events = 0;
  double t_end = 0;
  for (auto _ : state) {
    TaylorOptions<double> o;
    o.tol_abs = o.tol_rel = 1e-10;
    o.max_steps = 0;
    TaylorIntegrator<double> ti(*k, o);
    ti.set_params(p);
    ti.set_state(Eigen::Map<const Vector<double>>(x0.data(), info.n_states));
    ti.set_table("alpha_profile", tables::Table(*alpha));
    ti.set_table("sigma_profile", tables::Table(*sigma));
    const auto r = ti.propagate_until(5000.0);
    steps = r.n_steps;
    events = r.n_events;
    t_end = ti.time();
    benchmark::DoNotOptimize(ti.state().data());
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["events"] = static_cast<double>(events);
  state.counters["t_end"] = t_end;
  state.counters["states"] = info.n_states;
  state.counters["rows"] = info.n_vars;
}

BENCHMARK_CAPTURE(flight, plain_jit, false, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(flight, sens12_jit, true, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(flight, plain_interp, false, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(flight, sens12_interp, true, false)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
