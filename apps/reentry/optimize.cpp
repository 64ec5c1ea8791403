#include "apps/reentry/optimize.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#ifdef TAYLORC_HAS_NLOPT
#include <nlopt.h>
#endif

namespace taylorc::reentry {

namespace {

constexpr double kTaemDistance = 0.75 * kDeg;
constexpr double kLowMach = 2.5;
// COBYLA ends on the active constraints within ~1e-7: count that as feasible
// (the margin is 2 %).
constexpr double kFeasibilityTolerance = 1e-6;
constexpr double kObjectiveScale = 4e8;  // Q of the reference flight ~ 3.9e8 J/m^2

Profile from_scaled(const double* u) {
  Profile p;
  for (int i = 0; i < 6; ++i) {
    const double a = std::min(1.0, std::max(0.0, u[i])), s = std::min(1.0, std::max(0.0, u[6 + i]));
    p.alpha_deg[static_cast<std::size_t>(i)] = kAlphaMinDeg + a * (kAlphaMaxDeg - kAlphaMinDeg);
    p.sigma_deg[static_cast<std::size_t>(i)] = kSigmaMinDeg + s * (kSigmaMaxDeg - kSigmaMinDeg);
  }
  return p;
}

void to_scaled(const Profile& p, double* u) {
  for (int i = 0; i < 6; ++i) {
    u[i] = (p.alpha_deg[static_cast<std::size_t>(i)] - kAlphaMinDeg) / (kAlphaMaxDeg - kAlphaMinDeg);
    u[6 + i] = (p.sigma_deg[static_cast<std::size_t>(i)] - kSigmaMinDeg) / (kSigmaMaxDeg - kSigmaMinDeg);
  }
}

#ifdef TAYLORC_HAS_NLOPT
struct Problem {
  const Simulator* sim;
  const GradientSimulator* gsim = nullptr;  // gradient runs
  FlightGradient last_gradient;
  const OptimizeOptions* opts;
  FlightSpec spec;
  std::vector<double> last_u;
  FlightResult last;
  int evals = 0;
  bool have_best = false;
  double best_q = 0;
  Profile best;
  FlightResult best_flight;
  bool best_feasible = false;
  double best_violation = 0;

  const FlightResult& evaluate(const double* u) {
    if (!last_u.empty() && std::equal(last_u.begin(), last_u.end(), u)) return last;
    last_u.assign(u, u + 12);
    spec.profile = from_scaled(u);
    if (gsim) {
      last_gradient = gsim->fly(spec);
      last = last_gradient.flight;
    } else {
      last = sim->fly(spec);
    }
    ++evals;
    const auto c = constraint_values(last, opts->margin, opts->h_end_min, opts->h_end_max, opts->mach_end_min);
    const double worst = *std::max_element(c.begin(), c.end());
    const bool feasible = worst <= kFeasibilityTolerance;
    const double q = last.state[6];
    // Any feasible point beats any infeasible one; among feasible ones the
    // least Q, among infeasible ones the least violation.
    const bool better = !have_best || (feasible && !best_feasible) || (feasible && best_feasible && q < best_q) ||
                        (!feasible && !best_feasible && worst < best_violation);
    if (better) {
      have_best = true;
      best_q = q;
      best_violation = worst;
      best = spec.profile;
      best_flight = last;
      best_feasible = feasible;
    }
    if (opts->progress) opts->progress(evals, spec.profile, last, feasible);
    return last;
  }
};

double objective(unsigned, const double* u, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  return p->evaluate(u).state[6] / kObjectiveScale;
}

double penalised(unsigned, const double* u, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  const FlightResult& r = p->evaluate(u);
  double pen = 0;
  for (double c : constraint_values(r, p->opts->margin, p->opts->h_end_min, p->opts->h_end_max, p->opts->mach_end_min))
    if (c > 0) pen += c * c;
  return r.state[6] / kObjectiveScale + p->opts->penalty * pen;
}

void constraints(unsigned m, double* result, unsigned, const double* u, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  const auto c =
      constraint_values(p->evaluate(u), p->opts->margin, p->opts->h_end_min, p->opts->h_end_max, p->opts->mach_end_min);
  for (unsigned i = 0; i < m && i < c.size(); ++i) result[i] = c[i];
}

// d/du of a node gradient: the scaled variables' ranges (from_scaled).
double node_range(int j) { return j < 6 ? kAlphaMaxDeg - kAlphaMinDeg : kSigmaMaxDeg - kSigmaMinDeg; }

double objective_with_gradient(unsigned n, const double* u, double* grad, void* data) {
  auto* p = static_cast<Problem*>(data);
  const double q = p->evaluate(u).state[6] / kObjectiveScale;
  if (grad)
    for (unsigned j = 0; j < n; ++j)
      grad[j] = p->last_gradient.state[6][j] * node_range(static_cast<int>(j)) / kObjectiveScale;
  return q;
}

// The gradient runs constrain the next kPeakSlots largest peaks of q_c,
// n_g and q_bar too (FlightGradient::peaks): at an optimum two peaks of n_g
// are at the limit together, which one max constraint, whose gradient
// jumps between them, does not describe to a linearisation.
constexpr int kPeakSlots = 2;
constexpr int kGradientConstraints = kConstraints + 3 * kPeakSlots;

void constraints_with_gradient(unsigned m, double* result, unsigned n, const double* u, double* grad, void* data) {
  constraints(kConstraints, result, n, u, nullptr, data);
  auto* p = static_cast<Problem*>(data);
  const auto peaks = secondary_peak_constraints(p->last_gradient, p->opts->margin, kPeakSlots);
  for (unsigned i = kConstraints; i < m; ++i) result[i] = peaks[i - kConstraints].value;
  if (!grad) return;
  const auto g = constraint_gradients(p->last_gradient, p->opts->margin, p->opts->h_end_min, p->opts->h_end_max,
                                      p->opts->mach_end_min);
  for (unsigned i = 0; i < m; ++i)
    for (unsigned j = 0; j < n; ++j) {
      const double d = i < kConstraints ? g[i][j] : peaks[i - kConstraints].grad[j];
      grad[i * n + j] = d * node_range(static_cast<int>(j));
    }
}

const char* result_name(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "success";
    case NLOPT_STOPVAL_REACHED: return "stopval reached";
    case NLOPT_FTOL_REACHED: return "ftol reached";
    case NLOPT_XTOL_REACHED: return "xtol reached";
    case NLOPT_MAXEVAL_REACHED: return "maxeval reached";
    case NLOPT_MAXTIME_REACHED: return "maxtime reached";
    case NLOPT_FAILURE: return "failure";
    case NLOPT_INVALID_ARGS: return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY: return "out of memory";
    case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited";
    case NLOPT_FORCED_STOP: return "forced stop";
    default: return "?";
  }
}
#endif

}  // namespace

std::array<double, kConstraints> constraint_values(const FlightResult& r, double m, double h_lo, double h_hi,
                                                   double mach_min) {
  const double m_min = mach_min > 0 ? mach_min : kLowMach * (1 + m);
  std::array<double, kConstraints> c{};
  c[0] = r.q_c.value / (kHeatFluxLimit * (1 - m)) - 1;
  c[1] = r.n_g.value / (kLoadLimit * (1 - m)) - 1;
  c[2] = r.q_bar.value / (kDynPressureLimit * (1 - m)) - 1;
  const double mm = (m_min - kLowMach) / kLowMach;  // the margin at the boundary
  if (r.outcome == "taem") c[3] = (m_min - r.mach) / kLowMach;
  else if (r.outcome == "low_mach" || r.outcome == "miss") c[3] = mm + (r.d - kTaemDistance) / kTaemDistance;
  else c[3] = 10.0;
  c[4] = std::max(r.H - h_hi, h_lo - r.H) / 25000.0;
  return c;
}

std::array<NodeGradient, kConstraints> constraint_gradients(const FlightGradient& g, double m, double h_lo, double h_hi,
                                                            double mach_min) {
  const FlightResult& r = g.flight;
  (void)mach_min;  // c_reach's constant part
  std::array<NodeGradient, kConstraints> d{};
  const double limits[3] = {kHeatFluxLimit, kLoadLimit, kDynPressureLimit};
  const bool taem = r.outcome == "taem", near = r.outcome == "low_mach" || r.outcome == "miss";
  const double h_sign = r.H - h_hi >= h_lo - r.H ? 1.0 : -1.0;
  for (std::size_t j = 0; j < kNodes; ++j) {
    for (std::size_t c = 0; c < 3; ++c) d[c][j] = g.maxima[c][j] / (limits[c] * (1 - m));
    d[3][j] = taem ? -g.mach[j] / kLowMach : near ? g.d[j] / kTaemDistance : 0.0;
    d[4][j] = h_sign * g.H[j] / 25000.0;
  }
  return d;
}

std::vector<Peak> secondary_peak_constraints(const FlightGradient& g, double m, int slots) {
  const double limits[3] = {kHeatFluxLimit, kLoadLimit, kDynPressureLimit};
  const Maximum* maxima[3] = {&g.flight.q_c, &g.flight.n_g, &g.flight.q_bar};
  std::vector<Peak> out;
  for (std::size_t c = 0; c < 3; ++c) {
    // The peaks but the largest (the maximum's constraint), largest first.
    const double t_max = maxima[c]->t;
    bool skipped = false;
    int filled = 0;
    for (const Peak& pk : g.peaks[c]) {
      if (filled == slots) break;
      if (!skipped && std::abs(pk.t - t_max) <= 1e-9 * (1 + std::abs(t_max))) {
        skipped = true;
        continue;
      }
      Peak& o = out.emplace_back();
      o.t = pk.t;
      o.value = pk.value / (limits[c] * (1 - m)) - 1;
      for (std::size_t j = 0; j < kNodes; ++j) o.grad[j] = pk.grad[j] / (limits[c] * (1 - m));
      ++filled;
    }
    // Fewer peaks: a slot far from active (q = 0), no gradient.
    for (; filled < slots; ++filled) out.emplace_back().value = -1.0;
  }
  return out;
}

bool nlopt_available() {
#ifdef TAYLORC_HAS_NLOPT
  return true;
#else
  return false;
#endif
}

#ifdef TAYLORC_HAS_NLOPT
namespace {

OptimizeResult run(Problem& prob, const Profile& start, const OptimizeOptions& opts) {
  check_profile(start);
  prob.opts = &opts;
  prob.spec.tol = opts.tol;
  prob.spec.wind = opts.wind;
  const bool gradient = prob.gsim != nullptr;
  nlopt_algorithm alg;
  if (gradient) {
    if (opts.algorithm == "slsqp" || opts.algorithm == "cobyla") alg = NLOPT_LD_SLSQP;
    else if (opts.algorithm == "mma") alg = NLOPT_LD_MMA;
    else throw std::invalid_argument("unknown gradient algorithm '" + opts.algorithm + "' (slsqp, mma)");
  } else if (opts.algorithm == "cobyla") alg = NLOPT_LN_COBYLA;
  else if (opts.algorithm == "sbplx") alg = NLOPT_LN_SBPLX;
  else if (opts.algorithm == "neldermead") alg = NLOPT_LN_NELDERMEAD;
  else throw std::invalid_argument("unknown algorithm '" + opts.algorithm + "' (cobyla, sbplx, neldermead)");
  nlopt_opt o = nlopt_create(alg, 12);
  if (!o) throw std::runtime_error("nlopt_create failed");
  std::vector<double> lb(12, 0.0), ub(12, 1.0), step(12, opts.initial_step), u(12);
  nlopt_set_lower_bounds(o, lb.data());
  nlopt_set_upper_bounds(o, ub.data());
  nlopt_set_initial_step(o, step.data());
  nlopt_set_maxeval(o, opts.max_evals);
  nlopt_set_xtol_rel(o, opts.xtol_rel);
  if (gradient) {
    nlopt_set_min_objective(o, objective_with_gradient, &prob);
    std::vector<double> tol(kGradientConstraints, 1e-9);
    nlopt_add_inequality_mconstraint(o, kGradientConstraints, constraints_with_gradient, &prob, tol.data());
  } else if (alg == NLOPT_LN_COBYLA) {
    nlopt_set_min_objective(o, objective, &prob);
    std::vector<double> tol(kConstraints, 1e-9);
    nlopt_add_inequality_mconstraint(o, kConstraints, constraints, &prob, tol.data());
  } else {
    nlopt_set_min_objective(o, penalised, &prob);
  }
  to_scaled(start, u.data());
  double f = 0;
  const nlopt_result res = nlopt_optimize(o, u.data(), &f);
  nlopt_destroy(o);
  if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED && res != NLOPT_FORCED_STOP && !prob.have_best)
    throw std::runtime_error(std::string("NLopt failed: ") + result_name(res));
  OptimizeResult out;
  out.best = prob.best;
  out.flight = prob.best_flight;
  out.feasible = prob.best_feasible;
  out.evals = prob.evals;
  out.stop_reason = result_name(res);
  return out;
}

}  // namespace
#endif

namespace {

// gsim: the gradient flights (null: derivative-free).
OptimizeResult optimize(const Simulator& sim, const GradientSimulator* gsim, const Profile& start,
                        const OptimizeOptions& opts) {
#ifndef TAYLORC_HAS_NLOPT
  (void)sim;
  (void)gsim;
  (void)start;
  (void)opts;
  throw std::runtime_error("reentry was built without NLopt (install libnlopt-cxx-dev and reconfigure)");
#else
  Problem prob;
  prob.sim = &sim;
  prob.gsim = gsim;
  return run(prob, start, opts);
#endif
}

}  // namespace

OptimizeResult optimize_profile(const Simulator& sim, const Profile& start, const OptimizeOptions& opts) {
  return optimize(sim, nullptr, start, opts);
}

OptimizeResult optimize_profile_gradient(const Simulator& plain, const GradientSimulator& sim, const Profile& start,
                                         const OptimizeOptions& opts) {
  // The pre-phase (optional): COBYLA on plain flights from `start`,
  // opts.prephase_evals of them; its best point (feasible, else the least
  // violation) starts the gradient run.
  OptimizeResult out;
  Profile from = start;
  if (opts.prephase_evals > 0) {
    OptimizeOptions o = opts;
    o.algorithm = "cobyla";
    o.max_evals = opts.prephase_evals;
    out = optimize(plain, nullptr, start, o);
    out.prephase_evals = out.evals;
    from = out.best;
  }
  // The gradient runs, each from the best point of the one before: a fresh
  // start resets SLSQP's quasi-Newton matrix, which the reach constraint
  // spoils (Mach at taem falls off steeply towards low_mach: the steps
  // there are cut back over and over, and the run stalls where it is,
  // infeasible or not at a minimum). Until a run finds nothing better.
  OptimizeOptions o = opts;
  for (int run = 0; run <= opts.restarts; ++run) {
    const int before = out.evals;
    if (opts.progress)
      o.progress = [&](int n, const Profile& p, const FlightResult& r, bool f) { opts.progress(before + n, p, r, f); };
    const OptimizeResult res = optimize(plain, &sim, from, o);
    // Without a pre-phase, `out` has no point before the first run.
    const bool no_point_yet = run == 0 && out.prephase_evals == 0;
    const double q_old = out.flight.state[6], q_new = res.flight.state[6];
    const bool better = no_point_yet || (res.feasible && !out.feasible) ||
                        (res.feasible == out.feasible && q_new < q_old);
    const bool progress = better && (!out.feasible || q_new < q_old * (1 - opts.restart_gain));
    out.evals += res.evals;
    out.stop_reason = res.stop_reason;
    ++out.gradient_runs;
    if (better) {
      out.best = res.best;
      out.flight = res.flight;
      out.feasible = res.feasible;
    }
    if (!progress && out.feasible) break;
    from = res.best;
  }
  return out;
}

}  // namespace taylorc::reentry
