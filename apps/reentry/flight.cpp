#include "apps/reentry/flight.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "apps/reentry/flight_recorder.hpp"
#include "compiler/sensitivity/augment.hpp"
#include "runtime/tables/table_builders.hpp"

namespace taylorc::reentry {

namespace {

int param_offset(const KernelInfo& info, const std::string& name, int size) {
  for (const auto& p : info.params)
    if (p.name == name) {
      if (p.size != size)
        throw std::invalid_argument("model parameter '" + name + "' has " + std::to_string(p.size) +
                                    " elements, expected " + std::to_string(size));
      return p.offset;
    }
  throw std::invalid_argument("the model has no parameter '" + name + "'");
}

int table_index(const KernelInfo& info, const std::string& name) {
  for (std::size_t i = 0; i < info.tables.size(); ++i)
    if (info.tables[i].name == name) return static_cast<int>(i);
  return -1;
}

// The knot-value tables d(T)/d(T[k]) of an augmented kernel (T the alpha or
// sigma profile, k an ascending knot index): the pchip tables' derivatives.
void set_knot_tables(const KernelInfo& info, const Eigen::VectorXd& E, const Eigen::VectorXd& a,
                     const Eigen::VectorXd& s, std::vector<std::shared_ptr<const tables::Table>>& out) {
  if (!info.sensitivity.active()) return;
  for (const auto& [name, y] :
       {std::pair<const char*, const Eigen::VectorXd*>{"alpha_profile", &a}, {"sigma_profile", &s}})
    for (int k = 0; k < static_cast<int>(E.size()); ++k) {
      const int t = table_index(info, sensitivity::knot_table_name(name, k));
      if (t >= 0)
        out[static_cast<std::size_t>(t)] = std::make_shared<const tables::Table>(
            tables::knot_derivative_table(tables::Interpolation::pchip, E, *y, k));
    }
}

}  // namespace

Integrator parse_integrator(const std::string& name) {
  for (Integrator i :
       {Integrator::tsi, Integrator::rkf56, Integrator::rkf56_gstop, Integrator::dopri5, Integrator::rkf78})
    if (name == to_string(i)) return i;
  throw std::invalid_argument("unknown integrator '" + name + "' (tsi, rkf56, rkf56-gstop, dopri5 or rkf78)");
}

const char* to_string(Integrator i) {
  switch (i) {
    case Integrator::tsi: return "tsi";
    case Integrator::rkf56: return "rkf56";
    case Integrator::rkf56_gstop: return "rkf56-gstop";
    case Integrator::dopri5: return "dopri5";
    case Integrator::rkf78: return "rkf78";
  }
  return "?";
}

const char* describe(MaxMethod m) {
  switch (m) {
    case MaxMethod::step_polynomials:
      return "maximum of each step's Taylor polynomial (ends and interior critical points)";
    case MaxMethod::dense_points: return "step ends and 8 dense-output points per step";
    case MaxMethod::step_ends: return "step ends";
  }
  return "?";
}

void check_profile(const Profile& p) {
  for (int i = 0; i < 6; ++i) {
    const double a = p.alpha_deg[static_cast<std::size_t>(i)];
    if (!(a >= kAlphaMinDeg && a <= kAlphaMaxDeg))
      throw std::invalid_argument("alpha node " + std::to_string(i + 1) + " = " + std::to_string(a) +
                                  " deg is outside [15, 40] deg");
  }
  for (int i = 0; i < 6; ++i) {
    const double s = p.sigma_deg[static_cast<std::size_t>(i)];
    if (!(s >= kSigmaMinDeg && s <= kSigmaMaxDeg))
      throw std::invalid_argument("sigma node " + std::to_string(i + 1) + " = " + std::to_string(s) +
                                  " deg is outside [0, 90] deg (the nodes are bank-angle magnitudes |sigma|)");
  }
}

Profile reference_profile() {
  Profile p;
  p.alpha_deg = {37.6642, 40.0, 40.0, 40.0, 40.0, 20.1549};
  p.sigma_deg = {7.2243, 6.8335, 71.7467, 59.5625, 70.2355, 63.1416};
  return p;
}

// ---- Simulator ----------------------------------------------------------------

Simulator::Simulator(std::shared_ptr<const Kernel<double>> kernel) : kernel_(std::move(kernel)) {
  const KernelInfo& info = kernel_->info();
  // An augmented kernel (sensitivities wrt the control nodes, flight_gradient.hpp)
  // has the 7 states first.
  const int n_model = info.sensitivity.active() ? info.sensitivity.n_base : info.n_states;
  if (n_model != 7) throw std::invalid_argument("not a HORUS model: expected 7 states");
  // Spherical (r, tau, delta, V, gamma, chi, Q) or Cartesian states; the
  // latter report the spherical state from outputs of those names.
  const char* spherical[6] = {"r", "tau", "delta", "V", "gamma", "chi"};
  for (int i = 0; i < 6; ++i)
    if (info.state_names[static_cast<std::size_t>(i)] != spherical[i]) cartesian_ = true;
  if (cartesian_)
    for (int i = 0; i < 6; ++i) out_spherical_[static_cast<std::size_t>(i)] = output_index_of(info, spherical[i]);
  p_alpha_ = param_offset(info, "alpha_nodes", 6);
  p_sigma_ = param_offset(info, "sigma_nodes", 6);
  p_energy_ = param_offset(info, "E_nodes", 6);
  p_bank_ = param_offset(info, "bank_sign0", 1);
  t_alpha_ = table_index(info, "alpha_profile");
  t_sigma_ = table_index(info, "sigma_profile");
  if (t_alpha_ < 0 || t_sigma_ < 0) throw std::invalid_argument("not a HORUS model: no control tables");
  const char* wind[3] = {"wind_north", "wind_east", "wind_down"};
  for (int c = 0; c < 3; ++c) t_wind_[static_cast<std::size_t>(c)] = table_index(info, wind[c]);
  has_wind_ = t_wind_[0] >= 0 && t_wind_[1] >= 0 && t_wind_[2] >= 0;
  const char* limits[3] = {"q_c", "n_g", "q_bar"};
  for (int c = 0; c < 3; ++c) out_limit_[static_cast<std::size_t>(c)] = output_index_of(info, limits[c]);
  // A piecewise definition's G-stops are named by its argument (an output
  // of the model, e.g. H or Mach) and the breakpoint crossed, printed as
  // "%g" (an ostream's default).
  for (std::size_t p = 0; p < info.piecewise.size(); ++p) {
    const PiecewiseInfo& pw = info.piecewise[p];
    std::string arg = "argument";
    for (std::size_t i = 0; i < info.output_var.size(); ++i)
      if (info.output_var[i] == pw.arg_var) {
        arg = info.output_names[i];
        break;
      }
    const std::string tail = " (piecewise " + std::to_string(p) + ")";
    std::vector<std::string> names;
    for (double b : pw.breakpoints) {
      char value[32];
      std::snprintf(value, sizeof value, " = %g", b);
      names.push_back(arg + value + tail);
    }
    names.push_back(arg + tail);
    piecewise_gstops_.push_back(std::move(names));
  }
}

const std::string& Simulator::piecewise_gstop(int p, int lo) const {
  const std::vector<std::string>& names = piecewise_gstops_.at(static_cast<std::size_t>(p));
  return lo >= 0 && lo + 1 < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(lo)] : names.back();
}

Profile Simulator::default_profile() const {
  const auto& p = info().default_params;
  Profile out;
  for (int i = 0; i < 6; ++i) {
    out.alpha_deg[static_cast<std::size_t>(i)] = p[static_cast<std::size_t>(p_alpha_ + i)] / kDeg;
    out.sigma_deg[static_cast<std::size_t>(i)] = p[static_cast<std::size_t>(p_sigma_ + i)] / kDeg;
  }
  return out;
}

std::array<double, 6> Simulator::energy_nodes() const {
  std::array<double, 6> e{};
  for (int i = 0; i < 6; ++i)
    e[static_cast<std::size_t>(i)] = info().default_params[static_cast<std::size_t>(p_energy_ + i)];
  return e;
}

FlightStart Simulator::start(const FlightSpec& spec) const {
  check_profile(spec.profile);
  if (!(spec.tol > 0.0) || !std::isfinite(spec.tol)) throw std::invalid_argument("the tolerance must be positive");
  if (spec.wind && !has_wind_) throw std::invalid_argument("a wind profile needs the wind model (horus_wind.ode)");
  const KernelInfo& info = kernel_->info();
  FlightStart st;

  // Parameters: the model's defaults with the node values of the profile.
  st.params = info.default_params;
  for (int i = 0; i < 6; ++i) {
    st.params[static_cast<std::size_t>(p_alpha_ + i)] = spec.profile.alpha_deg[static_cast<std::size_t>(i)] * kDeg;
    st.params[static_cast<std::size_t>(p_sigma_ + i)] = spec.profile.sigma_deg[static_cast<std::size_t>(i)] * kDeg;
  }
  // Control tables: pchip in E, knots increasing (E_nodes is entry first).
  Eigen::VectorXd E(6), a(6), s(6);
  for (int i = 0; i < 6; ++i) {
    const auto j = static_cast<std::size_t>(5 - i);
    E[i] = st.params[static_cast<std::size_t>(p_energy_) + j];
    a[i] = st.params[static_cast<std::size_t>(p_alpha_) + j];
    s[i] = st.params[static_cast<std::size_t>(p_sigma_) + j];
  }
  st.tables.resize(info.tables.size());
  st.tables[static_cast<std::size_t>(t_alpha_)] = std::make_shared<const tables::Table>(tables::pchip_table(E, a));
  st.tables[static_cast<std::size_t>(t_sigma_)] = std::make_shared<const tables::Table>(tables::pchip_table(E, s));
  set_knot_tables(info, E, a, s, st.tables);
  if (has_wind_) {
    if (spec.wind) {
      auto w = wind_tables(*spec.wind);
      for (int c = 0; c < 3; ++c)
        st.tables[static_cast<std::size_t>(t_wind_[static_cast<std::size_t>(c)])] =
            std::make_shared<const tables::Table>(std::move(w[static_cast<std::size_t>(c)]));
    } else {
      Eigen::VectorXd x(2), y = Eigen::VectorXd::Zero(2);
      x << 0.0, 150000.0;
      for (int c = 0; c < 3; ++c)
        st.tables[static_cast<std::size_t>(t_wind_[static_cast<std::size_t>(c)])] =
            std::make_shared<const tables::Table>(tables::linear_table(x, y));
    }
  }
  for (std::size_t i = 0; i < st.tables.size(); ++i)
    if (!st.tables[i])
      throw std::invalid_argument("the model has a table the application does not know: " + info.tables[i].name);

  // Initial state (Table 1) and the initial bank sign: towards the target.
  st.x0.resize(static_cast<std::size_t>(info.n_states));
  kernel_->initial_state(st.params.data(), st.x0.data());
  st.modes = info.default_modes;
  OutputEvaluator ev(*kernel_);
  ev.set_tables(st.tables);
  ev.evaluate(0.0, st.x0.data(), st.params.data(), st.modes.data());
  st.bank_sign0 = ev.output(ev.output_index("chi_e")) > 0.0 ? 1 : -1;
  st.params[static_cast<std::size_t>(p_bank_)] = st.bank_sign0;
  return st;
}

FlightResult Simulator::fly(const FlightSpec& spec) const {
  const FlightStart st = start(spec);
  FlightResult out;
  out.bank_sign0 = st.bank_sign0;
  out.integrator = to_string(spec.integrator);
  if (spec.integrator == Integrator::tsi) detail::fly_taylor(*this, spec, st, out);
  else detail::fly_runge_kutta(*this, spec, st, out);
  return out;
}

// ---- FlightRecorder -------------------------------------------------------------

namespace detail {

FlightRecorder::FlightRecorder(const Simulator& sim, const FlightSpec& spec, const FlightStart& start,
                               FlightResult& out)
    : sim_(&sim), spec_(&spec), start_(&start), out_(&out), ev_(sim.kernel()), csv_dt_(spec.csv_dt) {
  ev_.set_tables(start.tables);
  o_H_ = ev_.output_index("H");
  o_mach_ = ev_.output_index("Mach");
  o_d_ = ev_.output_index("d");
  o_alpha_ = ev_.output_index("alpha");
  o_sigma_ = ev_.output_index("sigma");
}

double FlightRecorder::maximum(int c) const {
  const Maximum* m[3] = {&out_->q_c, &out_->n_g, &out_->q_bar};
  return m[c]->value;
}

void FlightRecorder::update_maximum(int c, double value, double t) {
  Maximum* m[3] = {&out_->q_c, &out_->n_g, &out_->q_bar};
  if (value > m[c]->value) {
    m[c]->value = value;
    m[c]->t = t;
  }
}

void FlightRecorder::update_maxima(double t, const double* x, const double* modes) {
  ev_.evaluate(t, x, params(), modes);
  for (int c = 0; c < 3; ++c) update_maximum(c, ev_.output(sim_->limit_output(c)), t);
}

void FlightRecorder::begin() {
  ev_.evaluate(0.0, start_->x0.data(), params(), start_->modes.data());
  for (int c = 0; c < 3; ++c) {
    start_value_[c] = ev_.output(sim_->limit_output(c));
    update_maximum(c, start_value_[c], 0.0);
  }
  if (sampling()) sample(0.0, start_->x0.data(), start_->modes.data());
}

void FlightRecorder::sample(double t, const double* x, const double* modes) {
  ev_.evaluate(t, x, params(), modes);
  const std::array<double, 7> s = sim_->spherical_state(x, ev_);
  out_->samples.push_back({t, ev_.output(o_H_), s[1], s[2], s[3], s[4], s[5], ev_.output(o_mach_), ev_.output(o_alpha_),
                           ev_.output(o_sigma_), ev_.output(sim_->limit_output(0)), ev_.output(sim_->limit_output(1)),
                           ev_.output(sim_->limit_output(2)), ev_.output(o_d_), s[6]});
  next_sample_ = csv_dt_ * static_cast<double>(out_->samples.size());
}

std::string FlightRecorder::describe_gstop(EventKind kind, int index, int from, int to) const {
  const int lo = std::min(from, to);
  if (kind == EventKind::table)
    return sim_->info().tables.at(static_cast<std::size_t>(index)).name + " knot " + std::to_string(lo + 1);
  return sim_->piecewise_gstop(index, lo);
}

void FlightRecorder::finish_at(double t, const double* x, const double* modes) {
  FlightResult& out = *out_;
  out.t = t;
  ev_.evaluate(t, x, params(), modes);
  out.state = sim_->spherical_state(x, ev_);
  out.H = ev_.output(o_H_);
  out.mach = ev_.output(o_mach_);
  out.d = ev_.output(o_d_);
  for (int c = 0; c < 3; ++c) update_maximum(c, ev_.output(sim_->limit_output(c)), t);
  if (sampling() && (out.samples.empty() || out.samples.back().t < t)) sample(t, x, modes);

  // Violation intervals from the constraint events (open at the start if
  // the constraint is violated there).
  struct Limit {
    const char* event;
    const char* constraint;
    double limit;
  };
  const Limit limits[3] = {{"heat_flux_limit", "q_c", kHeatFluxLimit},
                           {"load_limit", "n_g", kLoadLimit},
                           {"dynamic_pressure_limit", "q_bar", kDynPressureLimit}};
  double open[3];
  for (int c = 0; c < 3; ++c) open[c] = start_value_[c] > limits[c].limit ? 0.0 : -1.0;
  for (const LoggedEvent& e : out.events)
    for (int c = 0; c < 3; ++c) {
      if (e.name != limits[c].event) continue;
      if (e.crossing > 0 && open[c] < 0.0) {
        open[c] = e.t;
      } else if (e.crossing < 0 && open[c] >= 0.0) {
        out.violations.push_back({limits[c].constraint, open[c], e.t});
        open[c] = -1.0;
      }
    }
  for (int c = 0; c < 3; ++c)
    if (open[c] >= 0.0) out.violations.push_back({limits[c].constraint, open[c], t});
  std::stable_sort(out.violations.begin(), out.violations.end(),
                   [](const Violation& a, const Violation& b) { return a.t_start < b.t_start; });
}

}  // namespace detail

}  // namespace taylorc::reentry
