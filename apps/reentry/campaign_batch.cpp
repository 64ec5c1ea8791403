// Campaign::fly_batch: the trajectories of a chunk in the lanes of a
// BatchTaylorIntegrator (docs/batch.md). Each lane flies exactly
// Simulator::fly's Taylor flight (TaylorFlight, flight_taylor.hpp) on its own
// TaylorIntegrator, the jets of all lanes computed in one batch kernel call
// per round, so every row equals the one Campaign::fly gives (the batch
// kernel's lanes are the scalar kernel bit for bit).
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "apps/reentry/campaign.hpp"
#include "apps/reentry/flight_taylor.hpp"
#include "runtime/batch/batch_integrator.hpp"

namespace taylorc::reentry {

namespace {

// What one lane keeps while it flies a trajectory.
struct LaneFlight {
  std::int64_t index = 0;
  TrajectoryDraw draw;
  FlightSpec spec;
  FlightStart start;
  FlightResult result;
  std::optional<detail::TaylorFlight> flight;
  std::string error;  // the flight threw: its message
};

// A trajectory drawn ahead of the lanes.
struct DrawnFlight {
  TrajectoryDraw draw;
  FlightSpec spec;
  std::string error;  // Campaign::spec threw: its message
};

// Trajectories drawn at a time: the draws and winds are not flight time (as
// in Campaign::fly), and timing them one by one cost two clock reads
// (system calls) per trajectory.
constexpr std::int64_t kDrawBlock = 32;

}  // namespace

std::vector<CampaignRow> Campaign::fly_batch(std::int64_t first, std::int64_t count) const {
  const double c0 = thread_cpu_seconds();
  std::vector<CampaignRow> rows(static_cast<std::size_t>(count));
  std::vector<LaneFlight> lanes(static_cast<std::size_t>(batch_width_));
  FlightSpec options;  // what the integrator options depend on: the same for every trajectory
  options.tol = o_.tol;
  options.order = o_.order;
  BatchTaylorIntegrator<double> bi(*batch_, detail::taylor_options(options));
  // The recorder's maxima read the rows of q_c, n_g and q_bar (TaylorFlight).
  std::vector<int> recorded;
  for (int c = 0; c < 3; ++c)
    recorded.push_back(sim_->info().output_var[static_cast<std::size_t>(sim_->limit_output(c))]);
  bi.read_rows(recorded);

  double spec_cpu = 0;  // drawing the trajectories and their winds
  std::vector<DrawnFlight> drawn;
  std::int64_t drawn_first = 0;  // chunk position of drawn[0]
  const auto drawn_flight = [&](std::int64_t k) -> DrawnFlight& {
    if (k >= drawn_first + static_cast<std::int64_t>(drawn.size())) {
      const double s0 = thread_cpu_seconds();
      drawn_first = k;
      drawn.assign(static_cast<std::size_t>(std::min(kDrawBlock, count - k)), DrawnFlight{});
      for (std::size_t i = 0; i < drawn.size(); ++i) {
        DrawnFlight& d = drawn[i];
        d.draw = draw_trajectory(o_, first + k + static_cast<std::int64_t>(i));
        try {
          d.spec = spec(d.draw);
        } catch (const std::exception& e) {
          d.error = e.what();
          if (d.error.empty()) d.error = "error";
        }
      }
      spec_cpu += thread_cpu_seconds() - s0;
    }
    return drawn[static_cast<std::size_t>(k - drawn_first)];
  };
  const auto fail = [](LaneFlight& f, const std::exception& e) {
    f.flight.reset();
    f.error = e.what();
    if (f.error.empty()) f.error = "error";
  };
  bi.run_steps(
      static_cast<int>(count),
      [&](int k, int lane, TaylorIntegrator<double>& ti) {
        LaneFlight& f = lanes[static_cast<std::size_t>(lane)];
        f.flight.reset();
        f.error.clear();
        f.result = FlightResult{};
        f.index = first + k;
        DrawnFlight& d = drawn_flight(k);
        f.draw = std::move(d.draw);
        if (!d.error.empty()) {
          f.error = std::move(d.error);
          return false;
        }
        try {
          f.spec = std::move(d.spec);
          f.start = sim_->start(f.spec);
          f.result.bank_sign0 = f.start.bank_sign0;
          f.result.integrator = to_string(f.spec.integrator);
          f.flight.emplace(*sim_, f.spec, f.start, f.result, ti);
          return true;
        } catch (const std::exception& e) {
          fail(f, e);
          return false;
        }
      },
      [&](int, int lane, TaylorIntegrator<double>&) {
        LaneFlight& f = lanes[static_cast<std::size_t>(lane)];
        try {
          return f.flight->step();
        } catch (const std::exception& e) {
          fail(f, e);
          return false;
        }
      },
      [&](int k, int lane, TaylorIntegrator<double>&) {
        LaneFlight& f = lanes[static_cast<std::size_t>(lane)];
        CampaignRow& row = rows[static_cast<std::size_t>(k)];
        if (f.flight) {
          try {
            f.flight->finish();
            row = make_row(f.index, f.spec, f.draw.wind_seed, f.result);
            return;
          } catch (const std::exception& e) {
            fail(f, e);
          }
        }
        // As Campaign::fly: a flight that throws is a row too.
        row.index = f.index;
        row.alpha_deg = f.draw.profile.alpha_deg;
        row.sigma_deg = f.draw.profile.sigma_deg;
        row.wind_seed = f.draw.wind_seed ? static_cast<std::int64_t>(*f.draw.wind_seed) : -1;
        row.outcome = "error";
        row.status = f.error;
      });
  // A batch's CPU time is shared: each row gets its even part.
  const double cpu_us = 1e6 * (thread_cpu_seconds() - c0 - spec_cpu) / static_cast<double>(count > 0 ? count : 1);
  for (CampaignRow& row : rows) row.cpu_us = cpu_us;
  return rows;
}

}  // namespace taylorc::reentry
