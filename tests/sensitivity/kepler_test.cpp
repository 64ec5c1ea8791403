// Kepler's state transition matrix (and the sensitivities to mu and e)
// against central differences of __float128 flights, and its symplectic
// structure Phi^T J Phi = J.
#include "tests/sensitivity/sensitivity_support.hpp"

namespace taylorc {
namespace {

using sensitivity_test::fly;
using sensitivity_test::interpreter;

constexpr const char* kKepler = R"(
model kepler
param mu = 1.0
param e = 0.5
state x = 1 - e
state y = 0
state vx = 0
state vy = sqrt(mu * (1 + e) / (1 - e))
let r = sqrt(x^2 + y^2)
der x = vx
der y = vy
der vx = -mu * x / r^3
der vy = -mu * y / r^3
)";

// Two and a half orbits (the period is 2 pi / (1 - e)^1.5 ~ 17.8).
constexpr double kT = 40.0;

#ifdef TAYLORC_HAS_FLOAT128
using Wide = __float128;
#else
using Wide = long double;
#endif

TEST(KeplerSensitivities, MatchCentralDifferencesOfHighPrecisionFlights) {
  const auto kern = interpreter<double>(kKepler, {"x", "y", "vx", "vy", "mu", "e"});
  const SensitivityMatrix<double> S = sensitivity_matrix<double>(kern->info(), fly<double>(*kern, kT, 1e-15));

  const auto plain = interpreter<Wide>(kKepler);
  const Wide tol = sizeof(Wide) == 16 ? Wide(1e-28) : Wide(1e-19);
  const Wide h = sizeof(Wide) == 16 ? Wide(1e-9) : Wide(1e-6);
  const std::vector<Wide> p0 = {Wide(1.0), Wide(0.5)};
  std::vector<Wide> x0(4);
  plain->initial_state(p0.data(), x0.data());
  double worst = 0;
  for (int j = 0; j < 6; ++j) {
    std::vector<Wide> pp = p0, pm = p0, xp = x0, xm = x0;
    if (j < 4) {
      xp[static_cast<std::size_t>(j)] += h;
      xm[static_cast<std::size_t>(j)] -= h;
    } else {
      pp[static_cast<std::size_t>(j - 4)] += h;
      pm[static_cast<std::size_t>(j - 4)] -= h;
      // The initial state follows the parameters.
      plain->initial_state(pp.data(), xp.data());
      plain->initial_state(pm.data(), xm.data());
    }
    const Vector<Wide> fp = fly<Wide>(*plain, Wide(kT), tol, pp, xp);
    const Vector<Wide> fm = fly<Wide>(*plain, Wide(kT), tol, pm, xm);
    for (int i = 0; i < 4; ++i) {
      const double fd = static_cast<double>((fp[i] - fm[i]) / (2 * h));
      const double err = std::abs(S(i, j) - fd) / std::max(1.0, std::abs(fd));
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-12) << "d" << i << "/d" << j << ": " << S(i, j) << " vs " << fd;
    }
  }
  RecordProperty("worst_relative_error", sensitivity_test::sci(worst));
}

TEST(KeplerSensitivities, TheTransitionMatrixIsSymplectic) {
  const auto kern = interpreter<double>(kKepler, {"x", "y", "vx", "vy"});
  const SensitivityMatrix<double> phi = sensitivity_matrix<double>(kern->info(), fly<double>(*kern, kT, 1e-15));
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  J.topRightCorner<2, 2>() = Eigen::Matrix2d::Identity();
  J.bottomLeftCorner<2, 2>() = -Eigen::Matrix2d::Identity();
  const Eigen::Matrix4d defect = phi.transpose() * J * phi - J;
  EXPECT_LT(defect.cwiseAbs().maxCoeff(), 1e-11 * phi.cwiseAbs().maxCoeff()) << defect;
  EXPECT_NEAR(phi.determinant(), 1.0, 1e-10);
}

}  // namespace
}  // namespace taylorc
