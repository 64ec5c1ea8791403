// Cost of the event engine on steps where nothing fires.
//
// One adaptive Taylor step of the planar Kepler problem (e = 0.5, tol
// 1e-15, automatic order 19; hand-written kernel, tests/support), with n
// model events or n piecewise definitions registered on the same kernel.
// The kernel is identical in every case (the event functions are its
// existing row r = |x|, never zero; the breakpoints lie far outside the
// orbit), so the difference to `none` is the engine's own work per step:
// one fast exclusion test per function.
//
//   step/none              no events: the integrator skips the engine
//   step/events/N          N model events on r (direction any)
//   step/piecewise/N       N piecewise definitions of r, 2 breakpoints each
//                          (both live: 2 exclusion tests, one shared tail)
//   find/events/N          the engine's find() alone on a fixed tape
//
// Time per iteration = one step (or one find()).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "runtime/events/event_engine.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "tests/support/kepler_kernel.hpp"

namespace {

using taylorc::KernelInfo;
using taylorc::TaylorIntegrator;

constexpr int kRadiusRow = 7;  // r = sqrt(x^2 + y^2) in KeplerKernel's tape

// KeplerKernel with extra event or piecewise descriptions in its info.
class KeplerWithEvents final : public taylorc::Kernel<double> {
 public:
  KeplerWithEvents(int n_events, int n_piecewise) : info_(kepler_.info()) {
    for (int i = 0; i < n_events; ++i) {
      taylorc::EventInfo e;
      e.name = "e" + std::to_string(i);
      e.var = kRadiusRow;
      e.actions = {taylorc::ActionInfo{taylorc::ActionInfo::Kind::Record, -1, -1}};
      info_.events.push_back(e);
    }
    for (int i = 0; i < n_piecewise; ++i)
      info_.piecewise.push_back(taylorc::PiecewiseInfo{kRadiusRow, {0.001 * (i + 1), 10.0 + i}});
    info_.n_piecewise = n_piecewise;
  }
  const KernelInfo& info() const override { return info_; }
  void jet(double* tape, int order, const taylorc::StepInputs<double>& in) const override {
    kepler_.jet(tape, order, in);
  }
  void initial_state(const double* p, double* x) const override { kepler_.initial_state(p, x); }

 private:
  taylorc::testing::KeplerKernel<double> kepler_;
  KernelInfo info_;
};

taylorc::Vector<double> periapsis(double e) {
  taylorc::Vector<double> x(4);
  x << 1.0 - e, 0.0, 0.0, std::sqrt((1.0 + e) / (1.0 - e));
  return x;
}

void step(benchmark::State& state, int n_events, int n_piecewise) {
  const KeplerWithEvents k(n_events, n_piecewise);
  taylorc::TaylorOptions<double> o;
  o.tol_abs = o.tol_rel = 1e-15;
  TaylorIntegrator<double> ti(k, o);
  ti.set_state(periapsis(0.5));
  for (auto _ : state) {
    const auto r = ti.step();
    if (r.status != taylorc::IntegratorStatus::Success || r.n_events != 0) {
      state.SkipWithError("a step failed or fired");
      break;
    }
    benchmark::DoNotOptimize(r.h);
  }
  state.counters["events"] = static_cast<double>(ti.event_log().size());
}

void find(benchmark::State& state, int n_events) {
  const KeplerWithEvents k(n_events, 0);
  taylorc::TaylorOptions<double> o;
  o.tol_abs = o.tol_rel = 1e-15;
  TaylorIntegrator<double> ti(k, o);
  ti.set_state(periapsis(0.5));
  const double h = ti.step().h;  // a typical step and its tape
  std::vector<double> tape(ti.tape(), ti.tape() + k.info().n_vars * (ti.order() + 1));
  taylorc::EventEngine<double> engine;
  engine.prepare(k.info(), ti.order(), o.events);
  for (auto _ : state) {
    const auto hit = engine.find(tape.data(), ti.order(), h, 0.0);
    benchmark::DoNotOptimize(hit.found);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("step/none", [](benchmark::State& s) { step(s, 0, 0); });
  for (int n : {1, 10, 50}) {
    benchmark::RegisterBenchmark(("step/events/" + std::to_string(n)).c_str(),
                                 [n](benchmark::State& s) { step(s, n, 0); });
    benchmark::RegisterBenchmark(("step/piecewise/" + std::to_string(n)).c_str(),
                                 [n](benchmark::State& s) { step(s, 0, n); });
  }
  for (int n : {1, 10, 50})
    benchmark::RegisterBenchmark(("find/events/" + std::to_string(n)).c_str(),
                                 [n](benchmark::State& s) { find(s, n); });
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
