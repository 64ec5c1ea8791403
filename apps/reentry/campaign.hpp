// A Monte Carlo campaign of HORUS flights (reentry montecarlo, reentry
// tables): what trajectory i of a campaign is, and its row of results.
//
// Trajectory i is a pure function of (CampaignOptions, seed S, index i): its
// random stream is std::mt19937_64 (PortableNormal, wind.hpp: fixed by the
// standard, portable) seeded with stream_seed(S, i), so a row re-flies
// alone, on any thread, rank or machine, and the campaign's file does not
// depend on how it was split. Draw order: 6 uniforms for the alpha nodes,
// 6 for the sigma nodes, then (with wind) one for the wind seed.
//
//   Campaign c(options);                 // loads the kernel once
//   CampaignRow row = c.fly(i);          // thread-safe (the kernel is read-only)
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/reentry/flight.hpp"
#include "apps/reentry/kernels.hpp"
#include "runtime/kernel/batch_kernel.hpp"

namespace taylorc::reentry {

enum class ControlDraw { dispersed, uniform };
ControlDraw parse_control_draw(const std::string& name);  // throws std::invalid_argument
const char* to_string(ControlDraw c);

// Everything that decides the trajectories and how they are flown (the
// manifest of a campaign; `reentry simulate` flies a row with the same
// integrator, backend, order and tolerance).
struct CampaignOptions {
  std::int64_t n = 100;
  std::uint64_t seed = 1;
  bool wind = false;
  ControlDraw controls = ControlDraw::dispersed;
  double alpha_spread_deg = 2.0;   // dispersed: node +- spread, clipped to [15, 40]
  double sigma_spread_deg = 10.0;  // dispersed: node +- spread, clipped to [0, 90]
  double tol = 1e-10;
  int order = 0;  // 0: automatic (tsi only)
  Integrator integrator = Integrator::tsi;
  Backend backend = Backend::jit;
  bool cartesian = false;
  std::string jit_shape = "auto";  // auto | unrolled | compact (the code only: the results are the same)
  std::string models_dir;          // empty: default_models_dir()
  double t_max = 1e4;
  // Trajectories per kernel call (docs/batch.md): 0 auto (the host's widest
  // with tsi on jit, else 1), 1 (the scalar integrator), 2, 4, 8. The rows
  // are the same for every value (cpu_us aside).
  int batch = 0;
};

// Throws std::invalid_argument (one line, naming the option) for options
// no campaign can fly.
void check_campaign_options(const CampaignOptions& o);

// The seed of trajectory i's random stream: splitmix64(splitmix64(S) + i).
std::uint64_t stream_seed(std::uint64_t seed, std::int64_t index);

// What is random about trajectory i.
struct TrajectoryDraw {
  Profile profile;
  std::optional<std::uint64_t> wind_seed;  // < 2^53
};
TrajectoryDraw draw_trajectory(const CampaignOptions& o, std::int64_t index);

// One row of a campaign (campaign_csv.hpp writes and reads it).
struct CampaignRow {
  std::int64_t index = 0;
  std::array<double, 6> alpha_deg{}, sigma_deg{};
  std::int64_t wind_seed = -1;  // -1: no wind
  std::string outcome, status;  // a flight that threw: outcome "error", status its message
  double t = 0, H = 0, mach = 0, d_deg = 0;
  std::array<double, 7> state{};  // r, tau, delta, V, gamma, chi, Q
  double q_c_max = 0, n_g_max = 0, q_bar_max = 0;
  std::int64_t violations = 0, steps = 0, gstops = 0;
  double cpu_us = 0;      // CPU time of the flight (thread clock): the only non-deterministic column
  bool terminal() const;  // ended on a model event (not an integrator failure)
};

// CPU time of the calling thread [s].
double thread_cpu_seconds();

// A campaign ready to fly: the kernel compiled once, shared read-only by
// every thread; the wind statistics read once.
class Campaign {
 public:
  explicit Campaign(const CampaignOptions& o);
  const CampaignOptions& options() const { return o_; }
  const Simulator& simulator() const { return *sim_; }
  std::string model() const;

  // The flight of trajectory i (its wind generated here), as simulate flies it.
  FlightSpec spec(std::int64_t index) const;
  // The same from its draw (draw_trajectory(options(), index)), drawn once.
  FlightSpec spec(const TrajectoryDraw& draw) const;
  // Flies trajectory i. Never throws for a failing flight: its row says so.
  CampaignRow fly(std::int64_t index) const;
  // Flies trajectories first .. first+count-1: batch_width() at a time in
  // the lanes of a batch kernel (campaign_batch.cpp), or one by one with
  // fly(). Each row is the one fly() gives, but for cpu_us, which a batch
  // splits evenly over its trajectories. Thread-safe.
  std::vector<CampaignRow> fly_rows(std::int64_t first, std::int64_t count) const;
  int batch_width() const { return batch_width_; }
  // The batch kernel of batch_width() lanes (null when it is 1).
  const BatchKernel<double>* batch_kernel() const { return batch_.get(); }

 private:
  CampaignOptions o_;
  std::unique_ptr<Simulator> sim_;
  std::shared_ptr<const WindStatistics> wind_stats_;
  int batch_width_ = 1;
  std::shared_ptr<const BatchKernel<double>> batch_;  // batch_width_ > 1
  std::vector<CampaignRow> fly_batch(std::int64_t first, std::int64_t count) const;
};

// The row of a flight already flown (cpu_us not set).
CampaignRow make_row(std::int64_t index, const FlightSpec& spec, std::optional<std::uint64_t> wind_seed,
                     const FlightResult& r);

}  // namespace taylorc::reentry
