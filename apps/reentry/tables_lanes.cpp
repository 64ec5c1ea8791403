// reentry tables --batch: a Taylor cell in the lanes of a batch kernel (tables_lanes.hpp).
#include "apps/reentry/tables_lanes.hpp"

#include <optional>

#include "apps/reentry/flight_taylor.hpp"
#include "runtime/batch/batch_integrator.hpp"

namespace taylorc::reentry {

LaneCellFlights fly_cell_in_lanes(const Campaign& campaign, const std::vector<FlightSpec>& specs, double eps,
                                  int order) {
  const std::size_t n = specs.size();
  LaneCellFlights out;
  out.terminal.assign(n, 0);
  out.taem.assign(n, 0);
  FlightSpec options;  // what the integrator options depend on
  options.tol = eps;
  options.order = order;
  const double c0 = thread_cpu_seconds();
  // The starts first: a trajectory whose start throws is an error (neither
  // terminal nor taem, as Simulator::fly's throw in the scalar cells).
  std::vector<std::optional<FlightStart>> starts(n);
  std::vector<int> flown;
  for (std::size_t i = 0; i < n; ++i) {
    try {
      starts[i] = campaign.simulator().start(specs[i]);
      flown.push_back(static_cast<int>(i));
    } catch (const std::exception&) {}
  }
  BatchTaylorIntegrator<double> bi(*campaign.batch_kernel(), detail::taylor_options(options));
  bi.run(
      static_cast<int>(flown.size()),
      [&](int k, TaylorIntegrator<double>& ti) {
        const auto i = static_cast<std::size_t>(flown[static_cast<std::size_t>(k)]);
        detail::apply_start(ti, *starts[i]);
        return specs[i].t_max;
      },
      [&](int k, const TaylorIntegrator<double>& ti, const PropagateResult<double>& r) {
        const auto i = static_cast<std::size_t>(flown[static_cast<std::size_t>(k)]);
        out.terminal[i] = r.status == IntegratorStatus::Stopped;
        out.taem[i] = out.terminal[i] && ti.outcome(r) == "taem";
      });
  out.cpu_s = thread_cpu_seconds() - c0;
  return out;
}

}  // namespace taylorc::reentry
