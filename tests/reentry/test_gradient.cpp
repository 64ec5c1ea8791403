// The gradient flight (apps/reentry/flight_gradient.hpp): HORUS augmented
// with the 12 control nodes, its derivatives of the final conditions and of
// the constraint maxima (envelope theorem) against central differences of
// plain flights; the gradient optimiser (SLSQP) against COBYLA's optimum.
#include <gtest/gtest.h>

#include <cmath>

#include "apps/reentry/flight_gradient.hpp"
#include "apps/reentry/optimize.hpp"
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
      EXPECT_LT(err, 1e-4) << kNames[q] << " wrt node " << j << ": " << col[q] << " vs " << fd;
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

}  // namespace
}  // namespace taylorc::reentry
