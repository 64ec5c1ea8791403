// One HORUS entry flight, from the initial state of the model (Table 1) to
// its terminal event, with the Taylor integrator and its G-stop engine, and
// what the application reports about it (horus-model.md §5-7).
//
//   auto kernel = make_horus_kernel(Backend::jit, /*wind=*/false, order);
//   Simulator sim(kernel);
//   FlightSpec spec;                          // the model's default profile
//   spec.profile = sim.default_profile();
//   FlightResult r = sim.fly(spec);           // r.outcome == "taem"
//
// What is tracked, per step of the integrator:
//   - maxima of q_c, n_g, q_bar: the maximum of the step's Taylor polynomial
//     of each (its tape row): the step ends and every interior critical
//     point (sign changes of the derivative on 16 sub-intervals, refined by
//     bisection), so a peak inside a step is found to the accuracy of the
//     polynomial, not of a sampling grid;
//   - bank reversals: the steps at whose end the mode bank_flip changed;
//   - constraint violations: from the `record` events heat_flux_limit,
//     load_limit, dynamic_pressure_limit in the event log (roots of the
//     step polynomials, so intervals inside one step are seen);
//   - optionally samples on a time grid (dense output: the step polynomial
//     of the state, outputs by an order-0 jet with the modes of that step).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/reentry/wind.hpp"
#include "runtime/kernel/kernel.hpp"
#include "runtime/tables/table.hpp"

namespace taylorc::reentry {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

// Path-constraint limits (horus-model.md §7).
inline constexpr double kHeatFluxLimit = 5.3e5;   // W/m^2
inline constexpr double kLoadLimit = 2.5;         // g
inline constexpr double kDynPressureLimit = 1e4;  // N/m^2

// Node-value bounds (horus-model.md §5), degrees.
inline constexpr double kAlphaMinDeg = 15.0, kAlphaMaxDeg = 40.0;
inline constexpr double kSigmaMinDeg = 0.0, kSigmaMaxDeg = 90.0;

// The control profile: node values at E_1..E_6 (entry first), degrees;
// sigma is the magnitude |sigma|.
struct Profile {
  std::array<double, 6> alpha_deg{};
  std::array<double, 6> sigma_deg{};
};

// Throws std::invalid_argument naming the first node out of its bounds.
void check_profile(const Profile& p);

// The reference profile: least heat load to `taem` with a 2 % margin on
// every path constraint, Mach >= 2.65 and H in 22.5-27.5 km at the end,
// found by `reentry optimize` (COBYLA, tol 1e-8, 1705 flights, 1.3 s) from
// the model's default nodes, rounded to 4 decimals. No wind: taem at
// t = 1190.0 s, H = 27.50 km, Mach 2.650, Q = 3.7280e8 J/m^2 (the model's
// default profile: 3.9198e8), max q_c 519.4 kW/m^2, n_g 2.450, q_bar 9763 Pa,
// 4 bank reversals, no violation at tol 1e-6 ... 1e-15.
Profile reference_profile();

struct FlightSpec {
  Profile profile;
  // Wind samples (horus_wind kernels only; none: all-zero tables).
  std::optional<WindSamples> wind;
  double tol = 1e-10;  // relative = absolute tolerance
  int order = 0;       // 0: automatic
  double t_max = 1e4;  // safety bound on the flight time [s]
  std::int64_t max_steps = 1'000'000;
  double csv_dt = 0.0;  // > 0: samples every csv_dt seconds (and at the end)
  // false: only the end (outcome, state, steps, G-stops) -- the flight as a
  // plain propagate_until, for timing the integrator alone.
  bool track = true;
};

struct Maximum {
  double value = -std::numeric_limits<double>::infinity();
  double t = 0.0;
};

struct Violation {
  std::string constraint;  // "q_c", "n_g" or "q_bar"
  double t_start = 0.0, t_end = 0.0;
};

struct LoggedEvent {
  std::string name;
  double t = 0.0;
  int crossing = 0;  // +1 up, -1 down
};

// One row of the trajectory CSV (SI, radians).
struct Sample {
  double t, H, tau, delta, V, gamma, chi, Mach, alpha, sigma, q_c, n_g, q_bar, d, Q;
};

struct FlightResult {
  std::string outcome;  // taem, miss, low_mach, skip_out, ground, or an integrator status
  std::string status;   // the integrator's status of the last step
  bool terminal = false;  // ended on a model's terminal event (a regular end)
  double t = 0.0;
  std::array<double, 7> state{};  // r, tau, delta, V, gamma, chi, Q
  double H = 0, mach = 0, d = 0;
  int bank_sign0 = 1;
  std::vector<double> reversals;  // times of bank reversals
  Maximum q_c, n_g, q_bar;
  // true: maxima from the step polynomials of the rows (exact to the
  // integration); false (rows not in the step tape): step ends + 8 points.
  bool max_from_polynomials = false;
  std::vector<Violation> violations;
  std::int64_t steps = 0;
  int order = 0;
  std::int64_t gstops_piecewise = 0, gstops_table = 0;
  std::vector<LoggedEvent> events;  // model events (records, reversals, terminal)
  std::vector<Sample> samples;
};

// Output values at a state, from an order-0 jet, the branch of every
// piecewise definition and the segment of every table chosen from the
// values (iterated: some switching arguments depend on other branches).
class OutputEvaluator {
 public:
  explicit OutputEvaluator(const Kernel<double>& kernel);
  void set_tables(std::vector<std::shared_ptr<const tables::Table>> tables);
  // Evaluates all rows at (t, x); outputs then available by index.
  void evaluate(double t, const double* x, const double* params, const double* modes);
  int output_index(const std::string& name) const;  // throws if absent
  double output(int index) const;

 private:
  const Kernel<double>* kernel_;
  std::vector<std::shared_ptr<const tables::Table>> tables_;
  std::vector<double> tape_, segments_;
  std::vector<std::int32_t> branches_;
};

class Simulator {
 public:
  explicit Simulator(std::shared_ptr<const Kernel<double>> kernel);
  const KernelInfo& info() const { return kernel_->info(); }
  const Kernel<double>& kernel() const { return *kernel_; }
  bool has_wind() const { return has_wind_; }

  // The node values the model declares as defaults (E_nodes, alpha_nodes,
  // sigma_nodes), in degrees.
  Profile default_profile() const;
  std::array<double, 6> energy_nodes() const;  // J/kg, E_1 (entry) first

  // Throws std::invalid_argument for an invalid spec (profile out of
  // bounds, wind on a kernel without wind tables, bad tolerance).
  FlightResult fly(const FlightSpec& spec) const;

 private:
  std::shared_ptr<const Kernel<double>> kernel_;
  bool has_wind_ = false;
  int p_alpha_ = -1, p_sigma_ = -1, p_energy_ = -1, p_bank_ = -1;
  std::array<int, 3> t_wind_{-1, -1, -1};
  int t_alpha_ = -1, t_sigma_ = -1;
  std::array<int, 3> out_limit_{-1, -1, -1};  // outputs q_c, n_g, q_bar
};

}  // namespace taylorc::reentry
