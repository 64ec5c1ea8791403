#include "apps/reentry/simulate_run.hpp"

#include <chrono>
#include <stdexcept>

#include "runtime/integrator/step_control.hpp"

namespace taylorc::reentry {

SimulateRun run_simulate(const SimulateRequest& o) {
  // Everything that can be checked before the (possibly slow) kernel.
  const Backend backend = parse_backend(o.backend);
  const Integrator integrator = parse_integrator(o.integrator);
  SimulateRun run;
  run.wind = load_wind(o.wind, o.models_dir);
  if (!o.alpha.empty()) (void)parse_nodes(o.alpha, "--alpha");
  if (!o.sigma.empty()) (void)parse_nodes(o.sigma, "--sigma");
  if (o.profile == "reference") {  // checkable before the kernel
    Profile p = reference_profile();
    if (!o.alpha.empty()) p.alpha_deg = parse_nodes(o.alpha, "--alpha");
    if (!o.sigma.empty()) p.sigma_deg = parse_nodes(o.sigma, "--sigma");
    check_profile(p);
  }

  KernelRequest req;
  req.backend = backend;
  req.wind = run.wind.has_value();
  req.cartesian = o.cartesian;
  if (req.wind && req.cartesian) throw std::invalid_argument("--cartesian flies the model without wind");
  if (integrator != Integrator::tsi && o.order != 0)
    throw std::invalid_argument("--order is the Taylor order (tsi only)");
  req.order = o.order > 0 ? o.order : automatic_order(o.tol);
  req.models_dir = o.models_dir;
  req.jit_shape = o.jit_shape;
  run.kernel = load_horus_kernel(req);
  const Simulator sim(run.kernel.kernel);

  FlightSpec spec;
  spec.profile = choose_profile(sim, o.profile, o.alpha, o.sigma);
  spec.wind = run.wind;
  spec.integrator = integrator;
  spec.tol = o.tol;
  spec.order = o.order;
  spec.t_max = o.t_max;
  spec.csv_dt = o.samples_dt;

  const auto start = std::chrono::steady_clock::now();
  run.result = sim.fly(spec);
  run.flight_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  RunContext& ctx = run.context;
  ctx.model = model_name(req);
  ctx.integrator = o.integrator;
  ctx.backend = o.backend;
  ctx.tol = o.tol;
  ctx.wind_seed = o.wind.seed;
  ctx.wind_file = o.wind.file;
  ctx.profile = spec.profile;
  ctx.energy_nodes = sim.energy_nodes();
  return run;
}

}  // namespace taylorc::reentry
