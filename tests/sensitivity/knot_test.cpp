// Sensitivities with respect to a runtime table's knot values ("T[k]"):
// the pchip slopes' Jacobian and the knot-derivative tables against central
// differences of the builders, and a flight through a pchip table's knots
// (with a terminal event) against central differences of long double
// flights; JIT against the interpreter bit for bit.
#include "compiler/backend/llvm/jit_api.hpp"
#include "runtime/tables/table_builders.hpp"
#include "tests/sensitivity/sensitivity_support.hpp"

namespace taylorc {
namespace {

using tables::Interpolation;

// Knots with every pchip branch: a harmonic-mean interior slope, a local
// extremum (slope 0), both end formulas (one limited to 3 delta).
Eigen::VectorXd knots() {
  Eigen::VectorXd x(6);
  x << 0.0, 0.5, 1.2, 2.0, 2.6, 4.0;
  return x;
}
Eigen::VectorXd values() {
  Eigen::VectorXd y(6);
  y << 0.3, 1.0, 1.3, 0.7, 0.1, 0.2;
  return y;
}

TEST(KnotSensitivities, PchipSlopeJacobianMatchesCentralDifferences) {
  const Eigen::VectorXd x = knots(), y = values();
  const Eigen::MatrixXd J = tables::pchip_slope_jacobian(x, y);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::VectorXd yp = y, ym = y;
    yp[k] += h;
    ym[k] -= h;
    const Eigen::VectorXd fd = (tables::pchip_slopes(x, yp) - tables::pchip_slopes(x, ym)) / (2 * h);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(J(i, k), fd[i], 1e-8) << "d" << i << "/dy" << k;
  }
  EXPECT_EQ(J.row(2).norm(), 0.0) << "y_2 is a local maximum: its slope is 0 whatever the neighbours";
}

TEST(KnotSensitivities, KnotDerivativeTablesMatchCentralDifferencesOfTheBuilders) {
  const Eigen::VectorXd x = knots(), y = values();
  const double h = 1e-6;
  for (Interpolation kind : {Interpolation::linear, Interpolation::natural_spline, Interpolation::pchip})
    for (int k = 0; k < 6; ++k) {
      const tables::Table dk = tables::knot_derivative_table(kind, x, y, k);
      Eigen::VectorXd yp = y, ym = y;
      yp[k] += h;
      ym[k] -= h;
      const tables::Table tp = tables::make_table(kind, x, yp), tm = tables::make_table(kind, x, ym);
      for (double u = -0.5; u <= 4.5; u += 0.0625) {
        EXPECT_NEAR(dk.evaluate(u), (tp.evaluate(u) - tm.evaluate(u)) / (2 * h), 1e-8) << k << " at " << u;
        EXPECT_NEAR(dk.derivative(u), (tp.derivative(u) - tm.derivative(u)) / (2 * h), 1e-7) << k << " at " << u;
      }
    }
  EXPECT_THROW(tables::knot_derivative_table(Interpolation::pchip, x, y, 6), std::invalid_argument);
}

// A damped oscillator whose stiffness is a pchip table of the position,
// swinging through the knots and stopped at a level of x (the stop time
// depends on every knot value).
const char* kTableModel = R"(model knots
param c = 0.2
state x = 0.1
state v = 1.6
table f(x)
der x = v
der v = -f(x) * x - c * v
event floor: x + 0.5 down -> stop
)";

template <class T>
Vector<T> knot_flight(const Kernel<T>& k, T tol, const Eigen::VectorXd& y, bool derived, T* t_end,
                      std::vector<double>* dtau = nullptr) {
  TaylorIntegrator<T> ti(k, sensitivity_test::tolerance<T>(tol));
  const Eigen::VectorXd x = knots().array() - 1.5;  // knots -1.5 .. 2.5
  ti.set_table("f", tables::pchip_table(x, y));
  if (derived)
    for (int j = 0; j < 6; ++j)
      ti.set_table(sensitivity::knot_table_name("f", j), tables::knot_derivative_table(Interpolation::pchip, x, y, j));
  std::vector<T> p;
  for (double d : k.info().default_params) p.push_back(T(d));
  ti.set_params(std::vector<T>(p));
  Vector<T> x0(k.info().n_states);
  k.initial_state(p.data(), x0.data());
  ti.set_state(x0);
  EXPECT_EQ(ti.propagate_until(T(30)).status, IntegratorStatus::Stopped);
  *t_end = ti.time();
  if (dtau)
    for (const auto& d : ti.events().last_jump().dtau) dtau->push_back(static_cast<double>(d));
  return ti.state();
}

std::vector<std::string> all_knots() {
  std::vector<std::string> w;
  for (int j = 0; j < 6; ++j) w.push_back("f[" + std::to_string(j) + "]");
  return w;
}

TEST(KnotSensitivities, FlightThroughPchipKnotsMatchesCentralDifferences) {
  const Eigen::VectorXd y = values();
  const auto k = sensitivity_test::interpreter<double>(kTableModel, all_knots());
  double t_end = 0;
  std::vector<double> dtau;
  const SensitivityMatrix<double> S =
      sensitivity_matrix<double>(k->info(), knot_flight<double>(*k, 1e-15, y, true, &t_end, &dtau));
  ASSERT_EQ(dtau.size(), 6u);
  EXPECT_GT(t_end, 1.0);
  const auto plain = sensitivity_test::interpreter<long double>(kTableModel);
  const double h = 1e-6;
  double worst = 0;
  for (int j = 0; j < 6; ++j) {
    Eigen::VectorXd yp = y, ym = y;
    yp[j] += h;
    ym[j] -= h;
    long double tp = 0, tm = 0;
    const Vector<long double> fp = knot_flight<long double>(*plain, 1e-19L, yp, false, &tp);
    const Vector<long double> fm = knot_flight<long double>(*plain, 1e-19L, ym, false, &tm);
    const double fd_t = static_cast<double>((tp - tm) / (2 * h));
    EXPECT_NEAR(dtau[static_cast<std::size_t>(j)], fd_t, 1e-7 * std::max(1.0, std::abs(fd_t))) << "t wrt f[" << j;
    worst = std::max(worst, std::abs(dtau[static_cast<std::size_t>(j)] - fd_t));
    for (int i = 0; i < 2; ++i) {
      const double fd = static_cast<double>((fp[i] - fm[i]) / (2 * h));
      EXPECT_NEAR(S(i, j), fd, 1e-7 * std::max(1.0, std::abs(fd))) << i << " wrt f[" << j << "]";
      worst = std::max(worst, std::abs(S(i, j) - fd));
    }
  }
  RecordProperty("worst_abs_error", sensitivity_test::sci(worst));
  // Without the knot tables' data the flight cannot start.
  EXPECT_THROW(knot_flight<double>(*k, 1e-15, y, false, &t_end), std::logic_error);
}

TEST(KnotSensitivities, JitMatchesTheInterpreterBitForBit) {
  const model::Model m = sensitivity_test::augmented(kTableModel, all_knots());
  const auto interp = make_interpreter<double>(m);
  JitOptions o;
  o.use_disk_cache = false;
  const auto jit = jit_compile(m, o);
  const Eigen::VectorXd y = values();
  double ta = 0, tb = 0;
  const Vector<double> a = knot_flight<double>(*interp, 1e-12, y, true, &ta);
  const Vector<double> b = knot_flight<double>(*jit, 1e-12, y, true, &tb);
  EXPECT_EQ(ta, tb);
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
}

}  // namespace
}  // namespace taylorc
