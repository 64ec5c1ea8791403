// The gradient flight (apps/reentry/flight_gradient.hpp): HORUS augmented
// with the 12 control nodes, its derivatives of the final conditions and of
// the constraint maxima (envelope theorem) against central differences of
// plain flights; the gradient optimiser (SLSQP) against COBYLA's optimum.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#ifdef TAYLORC_HAS_NLOPT
#include <nlopt.h>
#endif

#include "apps/reentry/flight_gradient.hpp"
#include "apps/reentry/optimize.hpp"
#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "compiler/sensitivity/augment.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/tables/table_builders.hpp"
#include "tests/reentry/reentry_support.hpp"

namespace taylorc::reentry {
namespace {

const GradientSimulator& gradient_simulator() {
  static std::unique_ptr<GradientSimulator> g;
  if (!g) {
    KernelRequest r;
    r.backend = Backend::interp;  // no compile time; the JIT is the application's default
    r.models_dir = testing::kModels;
    request_gradients(r);
    g = std::make_unique<GradientSimulator>(load_horus_kernel(r).kernel);
  }
  return *g;
}

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

Profile nudged(Profile p, int node, double h) {
  (node < 6 ? p.alpha_deg[static_cast<std::size_t>(node)] : p.sigma_deg[static_cast<std::size_t>(node - 6)]) += h;
  return p;
}

// What the gradient flight differentiates, from a plain flight.
std::array<double, 8> quantities(const FlightResult& r) {
  return {r.state[6], r.t, r.H, r.mach, r.d, r.q_c.value, r.n_g.value, r.q_bar.value};
}
std::array<double, 8> gradient_column(const FlightGradient& g, int j) {
  const auto k = static_cast<std::size_t>(j);
  return {g.state[6][k], g.t[k], g.H[k], g.mach[k], g.d[k], g.maxima[0][k], g.maxima[1][k], g.maxima[2][k]};
}
const char* kNames[8] = {"Q", "t", "H", "Mach", "d", "max q_c", "max n_g", "max q_bar"};

TEST(GradientFlight, MatchesCentralDifferencesOfPlainFlights) {
  const GradientSimulator& gs = gradient_simulator();
  const Simulator& plain = testing::cached_simulator(Backend::cpp, testing::Model::plain);
  FlightSpec spec;
  spec.profile = plain.default_profile();  // inside the bounds (the reference has nodes at 40 deg)
  spec.tol = 1e-12;
  const FlightGradient g = gs.fly(spec);
  ASSERT_EQ(g.flight.outcome, "taem");
  // The maxima inside the flight: the envelope theorem, not an end point.
  for (const Maximum* m : {&g.flight.q_c, &g.flight.n_g, &g.flight.q_bar}) {
    EXPECT_GT(m->t, 0.0);
    EXPECT_LT(m->t, g.flight.t);
  }
  spec.tol = 1e-14;
  const double h = 1e-4;  // degrees
  double worst = 0;
  for (int j = 0; j < kNodes; ++j) {
    FlightSpec sp = spec, sm = spec;
    sp.profile = nudged(spec.profile, j, h);
    sm.profile = nudged(spec.profile, j, -h);
    const auto fp = quantities(plain.fly(sp)), fm = quantities(plain.fly(sm));
    const auto col = gradient_column(g, j);
    const auto ref = quantities(g.flight);
    for (std::size_t q = 0; q < fp.size(); ++q) {
      const double fd = (fp[q] - fm[q]) / (2 * h);
      // Relative to the quantity's own scale per degree (|x| / 100 deg).
      const double err = std::abs(col[q] - fd) / std::max(std::abs(fd), 1e-2 * std::abs(ref[q]));
      worst = std::max(worst, err);
      if (q >= 5) RecordProperty(std::string(kNames[q]) + " node " + std::to_string(j), sci(err));
      EXPECT_LT(err, 1e-4) << kNames[q] << " wrt node " << j << ": " << col[q] << " vs " << fd;
    }
  }
  RecordProperty("worst_relative_error", sci(worst));
}

// At the gradient optimum two peaks of n_g are at the limit together (t ~
// 920 s and ~1025 s): every local peak's gradient (FlightGradient::peaks,
// the constraints of optimize --gradient) against central differences of
// the same peak (the nearest in time) in the nudged gradient flights; and
// the constraints optimize builds from them.
TEST(GradientFlight, EveryPeakMatchesCentralDifferences) {
  const GradientSimulator& gs = gradient_simulator();
  FlightSpec spec;
  spec.profile.alpha_deg = {40, 40, 40, 40, 40, 20.1648};
  spec.profile.sigma_deg = {0, 0, 72.5487, 59.7877, 70.2336, 63.1673};
  spec.tol = 1e-10;
  const FlightGradient g = gs.fly(spec);
  ASSERT_EQ(g.flight.outcome, "taem");
  const std::vector<Peak>& ng = g.peaks[1];
  ASSERT_GE(ng.size(), 2u);
  EXPECT_NEAR(ng[0].value, g.flight.n_g.value, 1e-12);
  EXPECT_NEAR(ng[1].value, ng[0].value, 1e-3 * ng[0].value) << "two n_g peaks at the limit";
  EXPECT_GT(std::abs(ng[1].t - ng[0].t), 50.0);
  const auto nearest = [](const std::vector<Peak>& ps, double t) {
    const Peak* best = &ps.front();
    for (const Peak& p : ps)
      if (std::abs(p.t - t) < std::abs(best->t - t)) best = &p;
    EXPECT_LT(std::abs(best->t - t), 5.0);
    return best->value;
  };
  const double h = 1e-4;  // degrees
  double worst = 0;
  for (int j : {5, 11}) {  // alpha_6, sigma_6: inside their bounds
    FlightSpec sp = spec, sm = spec;
    sp.profile = nudged(spec.profile, j, h);
    sm.profile = nudged(spec.profile, j, -h);
    const FlightGradient gp = gs.fly(sp), gm = gs.fly(sm);
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < std::min<std::size_t>(2, g.peaks[c].size()); ++i) {
        const Peak& pk = g.peaks[c][i];
        const double fd = (nearest(gp.peaks[c], pk.t) - nearest(gm.peaks[c], pk.t)) / (2 * h);
        const double err =
            std::abs(pk.grad[static_cast<std::size_t>(j)] - fd) / std::max(std::abs(fd), 1e-2 * pk.value);
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-4) << "peak " << i << " of " << kNames[5 + c] << " at t = " << pk.t << " wrt node " << j
                             << ": " << pk.grad[static_cast<std::size_t>(j)] << " vs " << fd;
      }
  }
  RecordProperty("worst_relative_error", sci(worst));
  // optimize's constraints: the second n_g peak in n_g's first slot
  // (q_c's come first), relative to the limit with the margin.
  const std::vector<Peak> cs = secondary_peak_constraints(g, 0.02, 2);
  ASSERT_EQ(cs.size(), 6u);
  EXPECT_NEAR(cs[2].value, ng[1].value / (kLoadLimit * 0.98) - 1, 1e-14);
  EXPECT_NEAR(cs[2].grad[5], ng[1].grad[5] / (kLoadLimit * 0.98), 1e-14 * std::abs(ng[1].grad[5]));
  EXPECT_LT(std::abs(cs[2].value), 1e-3);
}

}  // namespace

#ifdef TAYLORC_HAS_NLOPT
// A small problem with the same machinery (knot-value sensitivities of a
// pchip control table, SLSQP on exact gradients) against COBYLA: the
// least control energy J = int u^2 to travel x(2) >= 1 with v <= 0.75 on a
// grid, u(t) pchip through 5 knots in time; both must find one optimum.
namespace {

const char* kControl = R"(model control
table u(t)
state x = 0
state v = 0
state J = 0
der x = v
der v = u(t) - 0.5 * v
der J = u(t)^2
)";
constexpr int kGrid = 21;
constexpr double kVmax = 0.75;

struct ControlProblem {
  std::shared_ptr<const Kernel<double>> plain, augmented;
  int evals = 0;
  Eigen::VectorXd knots = Eigen::VectorXd::LinSpaced(5, 0.0, 2.0);

  // J(2); c = [1 - x(2), v(t_k) - vmax]; their gradients if wanted.
  double fly(const double* y, double* c, double* grad, double* cgrad) {
    ++evals;
    const bool derive = grad || cgrad;
    const Kernel<double>& k = derive ? *augmented : *plain;
    TaylorOptions<double> o;
    o.tol_abs = o.tol_rel = 1e-12;
    TaylorIntegrator<double> ti(k, o);
    const Eigen::VectorXd yy = Eigen::Map<const Eigen::VectorXd>(y, 5);
    ti.set_table("u", tables::pchip_table(knots, yy));
    if (derive)
      for (int j = 0; j < 5; ++j)
        ti.set_table(sensitivity::knot_table_name("u", j),
                     tables::knot_derivative_table(tables::Interpolation::pchip, knots, yy, j));
    ti.set_params(std::vector<double>{});
    ti.set_state(Vector<double>::Zero(k.info().n_states));
    const SensitivityInfo& si = k.info().sensitivity;
    for (int g = 1; g <= kGrid; ++g) {
      ti.propagate_until(2.0 * g / kGrid);
      const Vector<double>& x = ti.state();
      c[g] = x[1] - kVmax;
      if (cgrad)
        for (int j = 0; j < 5; ++j) cgrad[g * 5 + j] = x[si.state(1, j)];
    }
    const Vector<double>& x = ti.state();
    c[0] = 1 - x[0];
    if (cgrad)
      for (int j = 0; j < 5; ++j) cgrad[j] = -x[si.state(0, j)];
    if (grad)
      for (int j = 0; j < 5; ++j) grad[j] = x[si.state(2, j)];
    return x[2];
  }
};

double control_objective(unsigned, const double* y, double* grad, void* data) {
  double c[kGrid + 1], cg[(kGrid + 1) * 5];
  return static_cast<ControlProblem*>(data)->fly(y, c, grad, grad ? cg : nullptr);
}
void control_constraints(unsigned, double* result, unsigned, const double* y, double* grad, void* data) {
  static_cast<ControlProblem*>(data)->fly(y, result, nullptr, grad);
}

std::pair<std::vector<double>, double> solve(ControlProblem& p, nlopt_algorithm alg) {
  nlopt_opt o = nlopt_create(alg, 5);
  std::vector<double> lb(5, 0.0), ub(5, 3.0), y(5, 1.0), tol(kGrid + 1, 1e-10);
  nlopt_set_lower_bounds(o, lb.data());
  nlopt_set_upper_bounds(o, ub.data());
  nlopt_set_min_objective(o, control_objective, &p);
  nlopt_add_inequality_mconstraint(o, kGrid + 1, control_constraints, &p, tol.data());
  nlopt_set_xtol_rel(o, 1e-9);
  nlopt_set_maxeval(o, 5000);
  double f = 0;
  EXPECT_GT(nlopt_optimize(o, y.data(), &f), 0);
  nlopt_destroy(o);
  return {y, f};
}

}  // namespace

TEST(GradientOptimisation, SlsqpReachesCobylasOptimumOnASmallProblem) {
  const model::Model m = load_model_string(kControl, "control.ode");
  std::vector<std::string> wrt;
  for (int j = 0; j < 5; ++j) wrt.push_back("u[" + std::to_string(j) + "]");
  ControlProblem cobyla{make_interpreter<double>(m), make_interpreter<double>(sensitivity::augment(m, wrt))};
  ControlProblem slsqp{cobyla.plain, cobyla.augmented};
  const auto [y_free, J_free] = solve(cobyla, NLOPT_LN_COBYLA);
  const auto [y_grad, J_grad] = solve(slsqp, NLOPT_LD_SLSQP);
  EXPECT_NEAR(J_grad, J_free, 1e-6 * J_free);
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(y_grad[j], y_free[j], 1e-3) << "knot " << j;
  EXPECT_LT(slsqp.evals * 5, cobyla.evals) << "the gradient run should need far fewer flights";
  RecordProperty("flights_cobyla", std::to_string(cobyla.evals));
  RecordProperty("flights_slsqp", std::to_string(slsqp.evals));
}
#endif

}  // namespace taylorc::reentry
