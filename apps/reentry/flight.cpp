#include "apps/reentry/flight.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "runtime/integrator/taylor_integrator.hpp"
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

int output_index_of(const KernelInfo& info, const std::string& name) {
  for (std::size_t i = 0; i < info.output_names.size(); ++i)
    if (info.output_names[i] == name) return static_cast<int>(i);
  throw std::invalid_argument("the model has no output '" + name + "'");
}

// Maximum of p(s) = sum_k c_k s^k over s between 0 and h (h != 0): the ends
// and the interior critical points (sign changes of p' on `n` sub-intervals,
// then bisection). Returns {value, s}.
std::pair<double, double> polynomial_max(const double* c, int order, double h) {
  constexpr int n = 16;
  // q_k = c_k h^k: p in the unit variable u = s / h.
  double q[128];
  const int K = std::min(order, 127);
  double hk = 1.0;
  for (int k = 0; k <= K; ++k) {
    q[k] = c[k] * hk;
    hk *= h;
  }
  const auto value = [&](double u) {
    double s = q[K];
    for (int k = K - 1; k >= 0; --k) s = s * u + q[k];
    return s;
  };
  const auto slope = [&](double u) {
    double s = K * q[K];
    for (int k = K - 1; k >= 1; --k) s = s * u + k * q[k];
    return s;
  };
  double best_u = 0.0, best = value(0.0);
  const double end = value(1.0);
  if (end > best) {
    best = end;
    best_u = 1.0;
  }
  double u0 = 0.0, d0 = slope(0.0);
  for (int j = 1; j <= n; ++j) {
    const double u1 = static_cast<double>(j) / n, d1 = slope(u1);
    if (d0 > 0.0 && d1 <= 0.0) {  // a local maximum in [u0, u1]
      double a = u0, b = u1;
      for (int it = 0; it < 60 && b - a > 1e-16; ++it) {
        const double m = 0.5 * (a + b);
        (slope(m) > 0.0 ? a : b) = m;
      }
      const double um = 0.5 * (a + b), vm = value(um);
      if (vm > best) {
        best = vm;
        best_u = um;
      }
    }
    u0 = u1;
    d0 = d1;
  }
  return {best, best_u * h};
}

void update(Maximum& m, double value, double t) {
  if (value > m.value) {
    m.value = value;
    m.t = t;
  }
}

}  // namespace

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

// ---- OutputEvaluator ---------------------------------------------------------

OutputEvaluator::OutputEvaluator(const Kernel<double>& kernel) : kernel_(&kernel) {
  const KernelInfo& info = kernel.info();
  tape_.assign(static_cast<std::size_t>(info.n_vars), 0.0);
  segments_.assign(info.tables.size() * kTableSegmentStride, 0.0);
  branches_.assign(static_cast<std::size_t>(info.n_piecewise), 0);
  tables_.resize(info.tables.size());
}

void OutputEvaluator::set_tables(std::vector<std::shared_ptr<const tables::Table>> tables) {
  if (tables.size() != kernel_->info().tables.size()) throw std::invalid_argument("OutputEvaluator: table count");
  tables_ = std::move(tables);
  for (std::size_t i = 0; i < tables_.size(); ++i) tables_[i]->write_segment(0, segments_.data() + i * kTableSegmentStride);
}

void OutputEvaluator::evaluate(double t, const double* x, const double* params, const double* modes) {
  const KernelInfo& info = kernel_->info();
  StepInputs<double> in;
  in.t = t;
  in.params = params;
  in.modes = modes;
  in.table_segments = segments_.empty() ? nullptr : segments_.data();
  in.branches = branches_.empty() ? nullptr : branches_.data();
  std::vector<int> seg(tables_.size(), 0);
  const int passes = info.n_piecewise + static_cast<int>(tables_.size()) + 2;
  for (int pass = 0; pass < passes; ++pass) {
    for (int i = 0; i < info.n_states; ++i) tape_[static_cast<std::size_t>(i)] = x[i];
    kernel_->jet(tape_.data(), 0, in);
    bool changed = false;
    for (int p = 0; p < info.n_piecewise; ++p) {
      const PiecewiseInfo& pw = info.piecewise[static_cast<std::size_t>(p)];
      const double a = tape_[static_cast<std::size_t>(pw.arg_var)];
      if (std::isnan(a)) continue;
      const auto b = static_cast<std::int32_t>(std::upper_bound(pw.breakpoints.begin(), pw.breakpoints.end(), a) -
                                               pw.breakpoints.begin());
      if (b != branches_[static_cast<std::size_t>(p)]) {
        branches_[static_cast<std::size_t>(p)] = b;
        changed = true;
      }
    }
    for (std::size_t i = 0; i < tables_.size(); ++i) {
      const double a = tape_[static_cast<std::size_t>(info.tables[i].arg_var)];
      if (std::isnan(a)) continue;
      const int s = tables_[i]->segment(a);
      if (pass == 0 || s != seg[i]) {
        seg[i] = s;
        tables_[i]->write_segment(s, segments_.data() + i * kTableSegmentStride);
        changed = true;
      }
    }
    if (!changed) return;
  }
}

int OutputEvaluator::output_index(const std::string& name) const { return output_index_of(kernel_->info(), name); }

double OutputEvaluator::output(int index) const {
  return tape_[static_cast<std::size_t>(kernel_->info().output_var[static_cast<std::size_t>(index)])];
}

// ---- Simulator ----------------------------------------------------------------

Simulator::Simulator(std::shared_ptr<const Kernel<double>> kernel) : kernel_(std::move(kernel)) {
  const KernelInfo& info = kernel_->info();
  if (info.n_states != 7) throw std::invalid_argument("not a HORUS model: expected 7 states");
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
  for (int i = 0; i < 6; ++i) e[static_cast<std::size_t>(i)] = info().default_params[static_cast<std::size_t>(p_energy_ + i)];
  return e;
}

FlightResult Simulator::fly(const FlightSpec& spec) const {
  check_profile(spec.profile);
  if (!(spec.tol > 0.0) || !std::isfinite(spec.tol)) throw std::invalid_argument("the tolerance must be positive");
  if (spec.wind && !has_wind_) throw std::invalid_argument("a wind profile needs the wind model (horus_wind.ode)");
  const KernelInfo& info = kernel_->info();

  // Parameters: the model's defaults with the node values of the profile.
  std::vector<double> params = info.default_params;
  for (int i = 0; i < 6; ++i) {
    params[static_cast<std::size_t>(p_alpha_ + i)] = spec.profile.alpha_deg[static_cast<std::size_t>(i)] * kDeg;
    params[static_cast<std::size_t>(p_sigma_ + i)] = spec.profile.sigma_deg[static_cast<std::size_t>(i)] * kDeg;
  }
  // Control tables: pchip in E, knots increasing (E_nodes is entry first).
  Eigen::VectorXd E(6), a(6), s(6);
  for (int i = 0; i < 6; ++i) {
    const auto j = static_cast<std::size_t>(5 - i);
    E[i] = params[static_cast<std::size_t>(p_energy_) + j];
    a[i] = params[static_cast<std::size_t>(p_alpha_) + j];
    s[i] = params[static_cast<std::size_t>(p_sigma_) + j];
  }
  std::vector<std::shared_ptr<const tables::Table>> tabs(info.tables.size());
  tabs[static_cast<std::size_t>(t_alpha_)] = std::make_shared<const tables::Table>(tables::pchip_table(E, a));
  tabs[static_cast<std::size_t>(t_sigma_)] = std::make_shared<const tables::Table>(tables::pchip_table(E, s));
  if (has_wind_) {
    if (spec.wind) {
      auto w = wind_tables(*spec.wind);
      for (int c = 0; c < 3; ++c)
        tabs[static_cast<std::size_t>(t_wind_[static_cast<std::size_t>(c)])] =
            std::make_shared<const tables::Table>(std::move(w[static_cast<std::size_t>(c)]));
    } else {
      Eigen::VectorXd x(2), y = Eigen::VectorXd::Zero(2);
      x << 0.0, 150000.0;
      for (int c = 0; c < 3; ++c)
        tabs[static_cast<std::size_t>(t_wind_[static_cast<std::size_t>(c)])] =
            std::make_shared<const tables::Table>(tables::linear_table(x, y));
    }
  }
  for (std::size_t i = 0; i < tabs.size(); ++i)
    if (!tabs[i]) throw std::invalid_argument("the model has a table the application does not know: " + info.tables[i].name);

  // Initial state (Table 1) and the initial bank sign: towards the target.
  std::vector<double> x0(7);
  kernel_->initial_state(params.data(), x0.data());
  std::vector<double> modes = info.default_modes;
  OutputEvaluator ev(*kernel_);
  ev.set_tables(tabs);
  const int o_chi_e = ev.output_index("chi_e"), o_H = ev.output_index("H"), o_mach = ev.output_index("Mach"),
            o_d = ev.output_index("d"), o_alpha = ev.output_index("alpha"), o_sigma = ev.output_index("sigma");
  ev.evaluate(0.0, x0.data(), params.data(), modes.data());
  FlightResult out;
  out.bank_sign0 = ev.output(o_chi_e) > 0.0 ? 1 : -1;
  params[static_cast<std::size_t>(p_bank_)] = out.bank_sign0;

  TaylorOptions<double> opts;
  opts.tol_abs = opts.tol_rel = spec.tol;
  opts.order = spec.order;
  opts.max_steps = 0;
  TaylorIntegrator<double> ti(*kernel_, opts);
  ti.set_params(params);
  ti.set_state(Eigen::Map<const Vector<double>>(x0.data(), 7));
  for (std::size_t i = 0; i < tabs.size(); ++i) ti.set_table(static_cast<int>(i), tabs[i]);
  out.order = ti.order();

  // Rows of q_c, n_g, q_bar in the tape: step rows if an event reads them.
  std::array<int, 3> rows{};
  bool rows_ok = true;
  for (int c = 0; c < 3; ++c) {
    rows[static_cast<std::size_t>(c)] = info.output_var[static_cast<std::size_t>(out_limit_[static_cast<std::size_t>(c)])];
    rows_ok = rows_ok && rows[static_cast<std::size_t>(c)] < info.n_step_vars;
  }
  out.max_from_polynomials = rows_ok;
  Maximum* maxima[3] = {&out.q_c, &out.n_g, &out.q_bar};
  const auto sample = [&](double t, const double* x, const double* m) {
    ev.evaluate(t, x, params.data(), m);
    out.samples.push_back({t, ev.output(o_H), x[1], x[2], x[3], x[4], x[5], ev.output(o_mach), ev.output(o_alpha),
                           ev.output(o_sigma), ev.output(out_limit_[0]), ev.output(out_limit_[1]),
                           ev.output(out_limit_[2]), ev.output(o_d), x[6]});
  };
  // The start: maxima and the first sample.
  ev.evaluate(0.0, x0.data(), params.data(), modes.data());
  double start_value[3];
  for (int c = 0; c < 3; ++c) {
    start_value[c] = ev.output(out_limit_[static_cast<std::size_t>(c)]);
    update(*maxima[c], start_value[c], 0.0);
  }
  double next_sample = 0.0;
  if (spec.csv_dt > 0.0) {
    sample(0.0, x0.data(), modes.data());
    next_sample = spec.csv_dt;
  }

  std::vector<double> x(7);
  std::vector<double> modes_before;
  IntegratorStatus status = IntegratorStatus::Success;
  int stop_event = -1;
  if (!spec.track) {
    const PropagateResult<double> pr = ti.propagate_until(spec.t_max);
    status = pr.status;
    stop_event = pr.stop_event;
    out.steps = pr.n_steps;
    if (status == IntegratorStatus::Success) out.outcome = "t_max";
  }
  for (; spec.track;) {
    if (ti.time() >= spec.t_max) {
      out.outcome = "t_max";
      break;
    }
    if (out.steps >= spec.max_steps) {
      status = IntegratorStatus::MaxSteps;
      break;
    }
    modes_before.assign(ti.modes().data(), ti.modes().data() + ti.modes().size());
    const double t0 = ti.time();
    const StepResult<double> r = ti.step(spec.t_max - t0);
    status = r.status;
    if (r.h != 0.0 && (r.status == IntegratorStatus::Success || r.status == IntegratorStatus::Stopped ||
                       r.status == IntegratorStatus::Zeno)) {
      ++out.steps;
      const double t1 = ti.time();
      // Maxima over the step's polynomials.
      const int K = ti.order(), stride = K + 1;
      if (rows_ok) {
        for (int c = 0; c < 3; ++c) {
          const auto [v, s] = polynomial_max(ti.tape() + rows[static_cast<std::size_t>(c)] * stride, K, r.h);
          update(*maxima[c], v, t0 + s);
        }
      } else {  // not step rows: the step end and 8 points inside
        const StepPolynomial<double> p = ti.dense();
        for (int j = 1; j <= 8; ++j) {
          const double tj = t0 + r.h * j / 8.0;
          p.evaluate(tj, x.data());
          ev.evaluate(tj, x.data(), params.data(), modes_before.data());
          for (int c = 0; c < 3; ++c) update(*maxima[c], ev.output(out_limit_[static_cast<std::size_t>(c)]), tj);
        }
      }
      // Samples on the grid inside this step, with the modes of the step.
      if (spec.csv_dt > 0.0) {
        const StepPolynomial<double> p = ti.dense();
        while (next_sample <= t1) {
          p.evaluate(next_sample, x.data());
          sample(next_sample, x.data(), modes_before.data());
          next_sample = spec.csv_dt * static_cast<double>(out.samples.size());
        }
      }
    }
    for (Eigen::Index i = 0; i < ti.modes().size(); ++i)
      if (ti.modes()[i] != modes_before[static_cast<std::size_t>(i)]) {
        out.reversals.push_back(ti.time());
        break;
      }
    if (r.status == IntegratorStatus::Stopped) {
      stop_event = r.stop_event;
      break;
    }
    if (r.status != IntegratorStatus::Success) break;
  }
  if (out.outcome.empty()) out.outcome = ti.outcome(status, stop_event);
  out.status = to_string(status);
  out.terminal = status == IntegratorStatus::Stopped;

  // The end.
  out.t = ti.time();
  for (int i = 0; i < 7; ++i) out.state[static_cast<std::size_t>(i)] = ti.state()[i];
  ev.evaluate(out.t, out.state.data(), params.data(), ti.modes().data());
  out.H = ev.output(o_H);
  out.mach = ev.output(o_mach);
  out.d = ev.output(o_d);
  for (int c = 0; c < 3; ++c) update(*maxima[c], ev.output(out_limit_[static_cast<std::size_t>(c)]), out.t);
  if (spec.csv_dt > 0.0 && (out.samples.empty() || out.samples.back().t < out.t))
    sample(out.t, out.state.data(), ti.modes().data());

  // Events, G-stops and violation intervals.
  out.gstops_piecewise = ti.gstop_count(EventKind::piecewise);
  out.gstops_table = ti.gstop_count(EventKind::table);
  struct Limit {
    const char* event;
    const char* constraint;
    double limit;
    double start_value;
  };
  const Limit limits[3] = {{"heat_flux_limit", "q_c", kHeatFluxLimit, start_value[0]},
                           {"load_limit", "n_g", kLoadLimit, start_value[1]},
                           {"dynamic_pressure_limit", "q_bar", kDynPressureLimit, start_value[2]}};
  double open[3];
  for (int c = 0; c < 3; ++c) open[c] = limits[c].start_value > limits[c].limit ? 0.0 : -1.0;
  for (const auto& e : ti.event_log()) {
    if (e.kind != EventKind::user) continue;
    const std::string name = ti.event_name(e);
    out.events.push_back({name, e.t, e.crossing});
    for (int c = 0; c < 3; ++c) {
      if (name != limits[c].event) continue;
      if (e.crossing > 0 && open[c] < 0.0) {
        open[c] = e.t;
      } else if (e.crossing < 0 && open[c] >= 0.0) {
        out.violations.push_back({limits[c].constraint, open[c], e.t});
        open[c] = -1.0;
      }
    }
  }
  for (int c = 0; c < 3; ++c)
    if (open[c] >= 0.0) out.violations.push_back({limits[c].constraint, open[c], out.t});
  std::stable_sort(out.violations.begin(), out.violations.end(),
                   [](const Violation& a, const Violation& b) { return a.t_start < b.t_start; });
  return out;
}

}  // namespace taylorc::reentry
