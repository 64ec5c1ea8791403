// A linear system x' = A(k) x: its sensitivities are the matrix
// exponential, d x(T)/d x0 = exp(A T), and, for the parameter k,
// d x(T)/dk = the upper-right block of exp([[A, A_k], [0, A]] T) x0
// (Eigen's MatrixFunctions as the independent reference).
#include <unsupported/Eigen/MatrixFunctions>

#include "tests/sensitivity/sensitivity_support.hpp"

namespace taylorc {
namespace {

using sensitivity_test::fly;
using sensitivity_test::interpreter;

constexpr const char* kLinear = R"(
model linear
param k = 0.3
state x = 1
state y = 0.5
state z = -0.25
der x = -0.5 * x + k * y
der y = -x - 0.2 * y + 0.1 * z
der z = k^2 * x - z
)";

TEST(LinearSensitivities, MatchTheMatrixExponential) {
  const auto kern = interpreter<double>(kLinear, {"x", "y", "z", "k"});
  ASSERT_EQ(kern->info().n_states, 3 + 3 * 4);
  const double T = 2.5, k = 0.3;
  const Vector<double> xT = fly<double>(*kern, T, 1e-15);
  const SensitivityMatrix<double> S = sensitivity_matrix<double>(kern->info(), xT);

  Eigen::Matrix3d A, Ak;
  A << -0.5, k, 0, -1, -0.2, 0.1, k * k, 0, -1;
  Ak << 0, 1, 0, 0, 0, 0, 2 * k, 0, 0;
  const Eigen::Matrix3d phi = (A * T).exp();
  Eigen::Matrix<double, 6, 6> big = Eigen::Matrix<double, 6, 6>::Zero();
  big.topLeftCorner<3, 3>() = A;
  big.topRightCorner<3, 3>() = Ak;
  big.bottomRightCorner<3, 3>() = A;
  const Eigen::Matrix<double, 6, 6> e = (big * T).exp();
  const Eigen::Vector3d x0(1, 0.5, -0.25);
  const Eigen::Vector3d dk = e.topRightCorner<3, 3>() * x0;

  EXPECT_LT((S.leftCols(3) - phi).cwiseAbs().maxCoeff(), 1e-14) << S << "\n\n" << phi;
  EXPECT_LT((S.col(3) - dk).cwiseAbs().maxCoeff(), 1e-14) << S.col(3).transpose() << "\n" << dk.transpose();
  // And the state itself is unchanged by the augmentation.
  EXPECT_LT((xT.head(3) - phi * x0).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(LinearSensitivities, WrtAnInitialValueStartsAsTheUnitVector) {
  const auto kern = interpreter<double>(kLinear, {"y", "k"});
  const Vector<double> x0 = fly<double>(*kern, 0.0, 1e-15);
  const SensitivityMatrix<double> S = sensitivity_matrix<double>(kern->info(), x0);
  EXPECT_EQ(S.col(0), Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(S.col(1), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace taylorc
