// The issue-3 ball (piecewise drag, a natural-spline wind table, bounces
// resetting v and a mode, a terminal timeout) through several breakpoints,
// knots and bounces: every sensitivity against central differences of
// long double flights; without the jumps they are far off.
#include "tests/sensitivity/sensitivity_support.hpp"
#include "tests/support/discontinuous_models.hpp"

namespace taylorc {
namespace {

using sensitivity_test::rel;

// Past the second bounce (the first is at ~1.5 s).
constexpr double kT = 4.0;

template <class T>
Vector<T> ball_flight(const Kernel<T>& k, T tol, const std::vector<T>& p, const std::vector<T>& x0, bool jumps,
                      int* n_gstops = nullptr) {
  TaylorOptions<T> o = sensitivity_test::tolerance<T>(tol);
  o.events.sensitivity_jumps = jumps;
  TaylorIntegrator<T> ti(k, o);
  ti.set_table("wind", testing::issue_ball_wind());
  ti.set_params(std::vector<T>(p));
  Vector<T> x(k.info().n_states);
  k.initial_state(p.data(), x.data());
  for (std::size_t i = 0; i < x0.size(); ++i) x[static_cast<Eigen::Index>(i)] = x0[i];
  ti.set_state(x);
  EXPECT_EQ(ti.propagate_until(T(kT)).status, IntegratorStatus::Success);
  if (n_gstops) *n_gstops = static_cast<int>(ti.gstop_count(EventKind::piecewise) + ti.gstop_count(EventKind::table));
  return ti.state();
}

TEST(DiscontinuousSensitivities, IssueBallMatchesCentralDifferences) {
  const auto k = sensitivity_test::interpreter<double>(testing::kIssueBall, {"h", "v", "g", "c"});
  int gstops = 0;
  const std::vector<double> p = {9.81, 0.9};
  const SensitivityMatrix<double> S =
      sensitivity_matrix<double>(k->info(), ball_flight<double>(*k, 1e-15, p, {}, true, &gstops));
  EXPECT_GE(gstops, 6) << "the flight should cross breakpoints and knots";
  const SensitivityMatrix<double> naive =
      sensitivity_matrix<double>(k->info(), ball_flight<double>(*k, 1e-15, p, {}, false));

  const auto plain = sensitivity_test::interpreter<long double>(testing::kIssueBall);
  const long double h = 1e-6L;
  const std::vector<long double> p0 = {9.81L, 0.9L};
  const std::vector<long double> x0 = {10.0L, 0.0L};
  double worst = 0, worst_naive = 0;
  for (int j = 0; j < 4; ++j) {
    std::vector<long double> pp = p0, pm = p0, xp = x0, xm = x0;
    if (j < 2) {
      xp[static_cast<std::size_t>(j)] += h;
      xm[static_cast<std::size_t>(j)] -= h;
    } else {
      pp[static_cast<std::size_t>(j - 2)] += h;
      pm[static_cast<std::size_t>(j - 2)] -= h;
    }
    const Vector<long double> fp = ball_flight<long double>(*plain, 1e-19L, pp, xp, true);
    const Vector<long double> fm = ball_flight<long double>(*plain, 1e-19L, pm, xm, true);
    for (int i = 0; i < 2; ++i) {
      const double fd = static_cast<double>((fp[i] - fm[i]) / (2 * h));
      const double err = std::abs(S(i, j) - fd) / std::max(1.0, std::abs(fd));
      worst = std::max(worst, err);
      worst_naive = std::max(worst_naive, std::abs(naive(i, j) - fd) / std::max(1.0, std::abs(fd)));
      EXPECT_LT(err, 1e-9) << "d" << i << "/d" << j << ": " << S(i, j) << " vs " << fd;
    }
  }
  EXPECT_GT(worst_naive, 1e-2);
  RecordProperty("worst_relative_error", sensitivity_test::sci(worst));
  RecordProperty("worst_relative_error_without_jumps", sensitivity_test::sci(worst_naive));
}

}  // namespace
}  // namespace taylorc
