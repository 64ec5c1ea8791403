// Flies the consumer's own model with the kernel generated at build time by
// the installed taylorc, checks it against the closed form, and checks that
// the JIT-compiled kernel of the same file and a shipped model agree.
#include <cmath>
#include <cstdio>
#include <taylorc/taylorc.hpp>

#include "damped_oscillator/oscillator.hpp"

namespace {

// x(t) of x'' + 2 zeta w x' + w^2 x = 0, x(0) = 1, x'(0) = 0 (underdamped).
double closed_form(double t, double w, double zeta) {
  const double wd = w * std::sqrt(1 - zeta * zeta);
  return std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t));
}

int failures = 0;
void check(bool ok, const char* what, double value) {
  std::printf("%-52s %.3e %s\n", what, value, ok ? "ok" : "FAILED");
  if (!ok) ++failures;
}

}  // namespace

int main() {
  const double w = 2.0, zeta = 0.1, t_end = 20.0;
  auto kernel = taylorc::generated::oscillator::make_kernel<double>();
  taylorc::TaylorOptions<double> opts;
  opts.tol_abs = opts.tol_rel = 1e-14;
  taylorc::TaylorIntegrator<double> ti(*kernel, opts);
  const auto r = ti.propagate_until(t_end);
  check(r.status == taylorc::IntegratorStatus::Success, "generated kernel: propagate_until(20) succeeded", t_end);
  check(std::fabs(ti.state()[0] - closed_form(t_end, w, zeta)) < 1e-12, "generated kernel: |x(20) - closed form|",
        std::fabs(ti.state()[0] - closed_form(t_end, w, zeta)));
  // Downward zero crossings of x: where wd t + phi = pi/2 + 2 pi n.
  const double wd = w * std::sqrt(1 - zeta * zeta), phi = -std::atan(zeta * w / wd);
  int n = 0;
  double worst = 0.0;
  for (const auto& e : ti.event_log()) {
    if (e.kind != taylorc::EventKind::user) continue;
    const double expected = (M_PI / 2 + 2 * M_PI * n - phi) / wd;
    worst = std::fmax(worst, std::fabs(e.t - expected));
    ++n;
  }
  const int expected_events = static_cast<int>(std::floor((t_end * wd + phi - M_PI / 2) / (2 * M_PI))) + 1;
  check(n == expected_events, "generated kernel: down crossings found", n);
  check(worst < 1e-12, "generated kernel: |t_event - closed form|", worst);

  // The JIT's kernel of the same file: the same numbers, bit for bit.
  auto jit = taylorc::jit_compile_file(OSCILLATOR_MODEL);
  taylorc::TaylorIntegrator<double> tj(*jit, opts);
  tj.propagate_until(t_end);
  check((tj.state() - ti.state()).norm() == 0.0, "jit kernel: |x_jit - x_generated|", (tj.state() - ti.state()).norm());

  // A shipped model from the installed share/taylorc/models.
  auto kepler = taylorc::jit_compile_file(std::string(TAYLORC_MODELS) + "/kepler.ode");
  taylorc::TaylorIntegrator<double> tk(*kepler, opts);
  tk.propagate_until(2 * M_PI);  // one period (a = 1)
  const double dx = std::fabs(tk.state()[0] - 0.5), dy = std::fabs(tk.state()[1]);
  check(dx < 1e-11 && dy < 1e-11, "installed kepler.ode: |x(T) - x(0)| after one orbit", std::fmax(dx, dy));
  return failures == 0 ? 0 : 1;
}
