// Cost of event detection per Taylor step: n event functions (1, 10, 50),
// each given as its order-20 step polynomial, searched by each finder.
//
//   none  no event function has a root in the step and all are clearly away
//         from zero (the common step: the fast exclusion test decides)
//   near  no root, but one function comes close to zero inside the step
//         (exclusion fails, so the polynomial finder runs one Descartes test)
//   one   one function crosses zero once in the step, the others as in none
//
// Time per iteration = the whole step's detection (all n functions).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "runtime/events/find_root.hpp"

namespace {

using taylorc::events::Direction;
using taylorc::events::FinderKind;

constexpr int kOrder = 20;
constexpr double kStep = 0.5;

// Taylor polynomial of offset + amplitude sin(omega s + phase).
std::vector<double> sine_polynomial(double offset, double amplitude, double omega, double phase) {
  std::vector<double> c(kOrder + 1);
  double factor = amplitude;
  for (int k = 0; k <= kOrder; ++k) {
    c[k] = factor * std::sin(phase + k * M_PI / 2);
    factor *= omega / (k + 1);
  }
  c[0] += offset;
  return c;
}

enum class Case { none, near, one };

std::vector<std::vector<double>> step_polynomials(int n, Case c) {
  std::vector<std::vector<double>> g;
  for (int i = 0; i < n; ++i)  // 1 + 0.3 sin(...): at least 0.7 everywhere
    g.push_back(sine_polynomial(1.0 + 0.01 * i, 0.3, 1.0 + 0.01 * i, 0.2 * i));
  // near: 1.05 - cos(2 s - 0.5), minimum 0.05 at s = 0.25
  // one:  sin(s - 0.3), a single up-crossing at s = 0.3
  if (c == Case::near) g[0] = sine_polynomial(1.05, -1.0, 2.0, M_PI / 2 - 0.5);
  if (c == Case::one) g[0] = sine_polynomial(0.0, 1.0, 1.0, -0.3);
  return g;
}

void detect(benchmark::State& state, FinderKind kind, int n, Case c) {
  const auto g = step_polynomials(n, c);
  int found = 0;
  for (auto _ : state) {
    found = 0;
    for (const auto& p : g) {
      const auto r = taylorc::events::find_root(kind, std::span<const double>(p), kStep, Direction::any);
      found += r.found;
      benchmark::DoNotOptimize(r.s);
    }
  }
  if (found != (c == Case::one ? 1 : 0)) state.SkipWithError("unexpected number of roots");
  state.counters["per_function_ns"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  const std::pair<FinderKind, const char*> finders[] = {{FinderKind::polynomial, "poly"},
                                                        {FinderKind::ratio, "ratio"},
                                                        {FinderKind::muller, "muller"},
                                                        {FinderKind::newton, "newton"}};
  const std::pair<Case, const char*> cases[] = {{Case::none, "none"}, {Case::near, "near"}, {Case::one, "one"}};
  for (const auto& [c, case_name] : cases)
    for (const auto& [kind, finder_name] : finders)
      for (int n : {1, 10, 50})
        benchmark::RegisterBenchmark((std::string(case_name) + "/" + finder_name + "/" + std::to_string(n)).c_str(),
                                     [=](benchmark::State& s) { detect(s, kind, n, c); });
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
