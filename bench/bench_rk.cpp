// RKF5(6) against boost::odeint's dopri5 and rkf78 and the Taylor
// integrator, all on the same generated Kepler kernel (models/kepler.ode,
// e = 0.5), 10 orbits at tolerances 1e-6, 1e-9, 1e-12 (abs = rel, Eq. 22;
// odeint with the Eq. 22 error checker of runtime/rk/odeint_adapter.hpp).
// The RK methods call the kernel's order-0 jet (the plain right-hand side);
// the Taylor integrator its jet at the automatic order (8, 12, 15, compiled
// unrolled for those orders here).
//
//   build/bench/bench_rk --benchmark_counters_tabular=true
//
// Counters per run: rhs (kernel calls; for Taylor: jets), steps, rejected,
// pos_err / energy_err against the analytic solution.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "bench_rk_model_kepler/kepler.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/rk/odeint_adapter.hpp"
#include "runtime/rk/rkf_integrator.hpp"
#include "tests/support/kepler_analytic.hpp"

namespace {

using namespace taylorc;

enum class Method { rkf56, dopri5, rkf78, taylor };

const Kernel<double>& kepler() {
  static const auto k = generated::kepler::make_kernel<double>();
  return *k;
}

constexpr double kE = 0.5;
const double kTEnd = 20.0 * M_PI;  // 10 orbits

struct Run {
  Vector<double> x;
  std::int64_t rhs = 0, steps = 0, rejected = 0;
};

Run run_once(Method m, double tol) {
  Run out;
  switch (m) {
    case Method::rkf56: {
      rk::RkOptions<double> o;
      o.tol_abs = o.tol_rel = tol;
      rk::RkfIntegrator<double> rkf(kepler(), o);
      const auto r = rkf.propagate_until(kTEnd);
      out.x = rkf.state();
      out.rhs = r.n_rhs;
      out.steps = r.n_steps;
      out.rejected = r.n_rejected;
      break;
    }
    case Method::dopri5:
    case Method::rkf78: {
      rk::OdeintOptions<double> o;
      o.tol_abs = o.tol_rel = tol;
      rk::OdeintIntegrator<double> ode(
          kepler(), m == Method::dopri5 ? rk::OdeintMethod::dopri5 : rk::OdeintMethod::fehlberg78, o);
      const auto r = ode.propagate_until(kTEnd);
      out.x = ode.state();
      out.rhs = r.n_rhs;
      out.steps = r.n_steps;
      out.rejected = r.n_rejected;
      break;
    }
    case Method::taylor: {
      TaylorOptions<double> o;
      o.tol_abs = o.tol_rel = tol;
      TaylorIntegrator<double> ti(kepler(), o);
      const auto r = ti.propagate_until(kTEnd);
      out.x = ti.state();
      out.rhs = r.n_steps;  // one jet per step
      out.steps = r.n_steps;
      break;
    }
  }
  return out;
}

void kepler_orbits(benchmark::State& state, Method m) {
  const double tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  Run last;
  for (auto _ : state) {
    last = run_once(m, tol);
    benchmark::DoNotOptimize(last.x.data());
  }
  using R = __float128;
  const auto ref = taylorc::testing::kepler_state<R>(R(kE), R(kTEnd));
  const auto x0 = taylorc::testing::kepler_initial_state<R>(R(kE));
  const R e0 = taylorc::testing::kepler_energy<R>(x0[0], x0[1], x0[2], x0[3]);
  const R e1 = taylorc::testing::kepler_energy<R>(R(last.x[0]), R(last.x[1]), R(last.x[2]), R(last.x[3]));
  const R dx = R(last.x[0]) - ref[0], dy = R(last.x[1]) - ref[1];
  state.counters["rhs"] = static_cast<double>(last.rhs);
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["rejected"] = static_cast<double>(last.rejected);
  state.counters["pos_err"] = static_cast<double>(math::sqrt(dx * dx + dy * dy));
  state.counters["energy_err"] = static_cast<double>(math::fabs((e1 - e0) / e0));
  state.counters["ns_per_rhs"] =
      benchmark::Counter(static_cast<double>(last.rhs) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The cost of one right-hand side: the kernel's order-0 jet alone, and
// through KernelRhs (what the RK integrators call).
void rhs_call(benchmark::State& state, bool through_rhs) {
  const Kernel<double>& k = kepler();
  const auto& info = k.info();
  std::vector<double> params = info.default_params;
  std::vector<double> x(static_cast<std::size_t>(info.n_states)), f(x.size());
  k.initial_state(params.data(), x.data());
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars));
  StepInputs<double> in;
  in.params = params.data();
  in.skip_outputs = 1;
  rk::KernelRhs<double> rhs(k);
  for (auto _ : state) {
    if (through_rhs) {
      rhs.eval_held(0.0, x.data(), f.data());
      benchmark::DoNotOptimize(f.data());
    } else {
      for (int i = 0; i < info.n_states; ++i) tape[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(i)];
      k.jet(tape.data(), 0, in);
      benchmark::DoNotOptimize(tape.data());
    }
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK_CAPTURE(rhs_call, kernel_jet0, false);
BENCHMARK_CAPTURE(rhs_call, kernel_rhs, true);
BENCHMARK_CAPTURE(kepler_orbits, rkf56, Method::rkf56)->Arg(6)->Arg(9)->Arg(12)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(kepler_orbits, dopri5, Method::dopri5)->Arg(6)->Arg(9)->Arg(12)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(kepler_orbits, rkf78, Method::rkf78)->Arg(6)->Arg(9)->Arg(12)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(kepler_orbits, taylor, Method::taylor)->Arg(6)->Arg(9)->Arg(12)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
