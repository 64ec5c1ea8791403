// One HORUS entry flight, from the initial state of the model (Table 1) to
// its terminal event, and what the application reports about it
// (horus-model.md §5-7). The integrator is a choice (FlightSpec::integrator):
// the Taylor integrator with its G-stop engine (default), RKF5(6) without or
// with G-stop, or boost::odeint's dopri5 / rkf78 (no G-stop), the paper's
// comparison (experiments.md E2-E5).
//
//   auto kernel = load_horus_kernel({.backend = Backend::jit}).kernel;
//   Simulator sim(kernel);
//   FlightSpec spec;
//   spec.profile = reference_profile();
//   FlightResult r = sim.fly(spec);           // r.outcome == "taem"
//
// What is tracked, per step of the integrator:
//   - maxima of q_c, n_g, q_bar: with the Taylor integrator the maximum of
//     the step's Taylor polynomial of each (its tape row): the step ends and
//     every interior critical point (sign changes of the derivative on 16
//     sub-intervals, refined by bisection), so a peak inside a step is found
//     to the accuracy of the polynomial, not of a sampling grid; with the
//     Runge-Kutta integrators the step ends (their steps are short);
//   - bank reversals: the steps at whose end the mode bank_flip changed;
//   - constraint violations: from the `record` events heat_flux_limit,
//     load_limit, dynamic_pressure_limit in the event log;
//   - optionally samples on a time grid: the Taylor integrator's dense
//     output (the step polynomial of the state, outputs by an order-0 jet
//     with the modes of that step); the Runge-Kutta integrators step onto
//     the grid times.
// The model is horus.ode, horus_wind.ode or horus_cartesian.ode (Earth-fixed
// Cartesian states): the report's state (r, tau, delta, V, gamma, chi, Q) is
// the spherical one in every case, from the Cartesian model's outputs.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/reentry/output_evaluator.hpp"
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

// The integrator of a flight (reentry simulate --integrator).
enum class Integrator {
  tsi,          // Taylor series, G-stop on every discontinuity
  rkf56,        // RKF5(6) without G-stop (the paper's baseline)
  rkf56_gstop,  // RKF5(6) with G-stop (Muller's method on the step)
  dopri5,       // boost::odeint runge_kutta_dopri5, no G-stop
  rkf78,        // boost::odeint runge_kutta_fehlberg78, no G-stop
};
// "tsi", "rkf56", "rkf56-gstop", "dopri5", "rkf78"; throws std::invalid_argument.
Integrator parse_integrator(const std::string& name);
const char* to_string(Integrator i);

struct FlightSpec {
  Profile profile;
  Integrator integrator = Integrator::tsi;
  // Wind samples (horus_wind kernels only; none: all-zero tables).
  std::optional<WindSamples> wind;
  double tol = 1e-10;  // relative = absolute tolerance
  int order = 0;       // Taylor order, 0: automatic (tsi only)
  double t_max = 1e4;  // safety bound on the flight time [s]
  std::int64_t max_steps = 1'000'000;
  double csv_dt = 0.0;  // > 0: samples every csv_dt seconds (and at the end)
  // false: only the end (outcome, state, steps, G-stops) -- the flight as a
  // plain propagate_until (Taylor) or step loop without the per-step
  // maxima (Runge-Kutta), for timing the integrator alone.
  bool track = true;
  // false: FlightResult::gstops stays empty (the counts are kept): a
  // campaign needs only the counts, and describing every G-stop costs a
  // string per switch.
  bool log_gstops = true;
};

struct Maximum {
  double value = -std::numeric_limits<double>::infinity();
  double t = 0.0;
};

enum class MaxMethod { step_polynomials, dense_points, step_ends };
const char* describe(MaxMethod m);

struct Violation {
  std::string constraint;  // "q_c", "n_g" or "q_bar"
  double t_start = 0.0, t_end = 0.0;
};

struct LoggedEvent {
  std::string name;
  double t = 0.0;
  int crossing = 0;  // +1 up, -1 down
};

// A G-stop of the flight: where a piecewise definition switched branch or a
// table its segment.
struct LoggedGStop {
  double t = 0.0;
  std::string what;  // e.g. "H = 86000 (piecewise 3)", "alpha_profile knot 4"
};

// One row of the trajectory CSV (SI, radians).
struct Sample {
  double t, H, tau, delta, V, gamma, chi, Mach, alpha, sigma, q_c, n_g, q_bar, d, Q;
};

struct FlightResult {
  std::string outcome;    // taem, miss, low_mach, skip_out, ground, or an integrator status
  std::string status;     // the integrator's status of the last step
  bool terminal = false;  // ended on a model's terminal event (a regular end)
  double t = 0.0;
  std::array<double, 7> state{};  // r, tau, delta, V, gamma, chi, Q
  double H = 0, mach = 0, d = 0;
  int bank_sign0 = 1;
  std::vector<double> reversals;  // times of bank reversals
  Maximum q_c, n_g, q_bar;
  // How the maxima were found: the step polynomials of the rows (Taylor,
  // exact to the integration), the Taylor step ends and 8 dense-output
  // points (rows not in the step tape), or the Runge-Kutta step ends.
  MaxMethod max_method = MaxMethod::step_ends;
  std::vector<Violation> violations;
  std::int64_t steps = 0;
  int order = 0;                    // the Taylor order; the method's order for the others
  std::string integrator;           // to_string(FlightSpec::integrator)
  std::int64_t rejected_steps = 0;  // Runge-Kutta integrators
  std::int64_t rhs_calls = 0;       // Runge-Kutta integrators: kernel calls
  std::int64_t gstops_piecewise = 0, gstops_table = 0;
  std::vector<LoggedEvent> events;  // model events (records, reversals, terminal)
  std::vector<LoggedGStop> gstops;  // G-stops in time order (G-stop integrators)
  std::vector<Sample> samples;
};

// What every flight starts from: parameters (the model's defaults with the
// profile's nodes and the bank sign towards the target), the tables (pchip
// controls, wind), the initial state (Table 1) and modes.
struct FlightStart {
  std::vector<double> params, x0, modes;
  std::vector<std::shared_ptr<const tables::Table>> tables;
  int bank_sign0 = 1;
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
  // The start of the flight `spec` describes (checked as fly() does).
  FlightStart start(const FlightSpec& spec) const;

  // The spherical state (r, tau, delta, V, gamma, chi, Q) of the model's
  // state x, by the evaluator's outputs for a Cartesian model (`ev` must
  // have evaluated x).
  template <class T>
  std::array<T, 7> spherical_state(const T* x, const OutputEvaluatorT<T>& ev) const {
    std::array<T, 7> s{};
    for (int i = 0; i < 6; ++i)
      s[static_cast<std::size_t>(i)] = cartesian_ ? ev.output(out_spherical_[static_cast<std::size_t>(i)]) : x[i];
    s[6] = x[6];
    return s;
  }
  bool cartesian() const { return cartesian_; }
  int limit_output(int c) const { return out_limit_[static_cast<std::size_t>(c)]; }
  // How a G-stop of piecewise definition p at breakpoint lo is logged
  // ("H = 86000 (piecewise 0)"; lo out of range: "H (piecewise 0)"), made
  // once here rather than per G-stop of every flight.
  const std::string& piecewise_gstop(int p, int lo) const;

 private:
  std::shared_ptr<const Kernel<double>> kernel_;
  bool has_wind_ = false;
  int p_alpha_ = -1, p_sigma_ = -1, p_energy_ = -1, p_bank_ = -1;
  std::array<int, 3> t_wind_{-1, -1, -1};
  int t_alpha_ = -1, t_sigma_ = -1;
  std::array<int, 3> out_limit_{-1, -1, -1};  // outputs q_c, n_g, q_bar
  bool cartesian_ = false;                    // states x, y, z, vx, vy, vz, Q
  std::array<int, 6> out_spherical_{};        // outputs r, tau, delta, V, gamma, chi
  // Per piecewise definition: its breakpoints' G-stop names, then the name
  // without a breakpoint.
  std::vector<std::vector<std::string>> piecewise_gstops_;
};

}  // namespace taylorc::reentry
