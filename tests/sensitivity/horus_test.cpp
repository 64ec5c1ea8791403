// HORUS (models/horus.ode, default profile, no wind) to its terminal
// event: the final conditions' and the final time's sensitivities to the
// entry state and the mass against central differences of long double
// flights. The flight crosses the pchip control tables' knots, the US76
// layers (piecewise), the bank reversals (mode events) and stops on an
// event whose time depends on every w.
#include <algorithm>

#include "runtime/tables/table_builders.hpp"
#include "tests/sensitivity/sensitivity_support.hpp"

namespace taylorc {
namespace {

using sensitivity_test::sci;

const std::vector<std::string> kWrt = {"H0", "V0", "gamma0", "chi0", "mass"};

int offset_of(const KernelInfo& info, const std::string& name) {
  for (const auto& p : info.params)
    if (p.name == name) return p.offset;
  ADD_FAILURE() << "no param " << name;
  return 0;
}

// The application's control tables (apps/reentry/flight.cpp): pchip in E
// through the default nodes.
void set_controls(const KernelInfo& info, const std::vector<double>& p, auto& ti) {
  Eigen::VectorXd E(6), a(6), s(6);
  const int pe = offset_of(info, "E_nodes"), pa = offset_of(info, "alpha_nodes"), ps = offset_of(info, "sigma_nodes");
  for (int i = 0; i < 6; ++i) {
    E[i] = p[static_cast<std::size_t>(pe + 5 - i)];
    a[i] = p[static_cast<std::size_t>(pa + 5 - i)];
    s[i] = p[static_cast<std::size_t>(ps + 5 - i)];
  }
  ti.set_table("alpha_profile", tables::pchip_table(E, a));
  ti.set_table("sigma_profile", tables::pchip_table(E, s));
  // An augmented kernel wrt the knot values: their derivative tables.
  for (const auto& [name, y] : {std::pair<std::string, Eigen::VectorXd>{"alpha_profile", a}, {"sigma_profile", s}})
    for (int k = 0; k < 6; ++k)
      if (std::any_of(info.tables.begin(), info.tables.end(),
                      [&](const TableInfo& t) { return t.name == sensitivity::knot_table_name(name, k); }))
        ti.set_table(sensitivity::knot_table_name(name, k),
                     tables::knot_derivative_table(tables::Interpolation::pchip, E, y, k));
}

template <class T>
Vector<T> horus_flight(const Kernel<T>& k, T tol, const std::vector<T>& p, T* t_end, int* events = nullptr,
                       std::vector<double>* dtau = nullptr) {
  TaylorIntegrator<T> ti(k, sensitivity_test::tolerance<T>(tol));
  std::vector<double> pd;
  for (T v : p) pd.push_back(static_cast<double>(v));
  set_controls(k.info(), pd, ti);
  ti.set_params(std::vector<T>(p));
  Vector<T> x(k.info().n_states);
  k.initial_state(p.data(), x.data());
  ti.set_state(x);
  const auto r = ti.propagate_until(T(5000));
  EXPECT_EQ(r.status, IntegratorStatus::Stopped);
  *t_end = ti.time();
  if (events) *events = static_cast<int>(ti.event_log().size());
  if (dtau)
    for (const auto& d : ti.events().last_jump().dtau) dtau->push_back(static_cast<double>(d));
  return ti.state();
}

// S and dt/dw of a flight of HORUS augmented with `wrt` against central
// differences of long double flights in parameter `param` (its element
// `element[j]` for w_j; h = 1e-8 max(|w_j|, w_floor)); returns the worst
// relative error.
double check_against_differences(const std::vector<std::string>& wrt, const std::vector<std::string>& param,
                                 const std::vector<int>& element, long double w_floor) {
  const std::string path = std::string(TAYLORC_MODELS_DIR) + "/horus.ode";
  const model::Model m = load_model_file(path);
  const auto k = make_interpreter<double>(sensitivity::augment(m, wrt));
  const auto plain = make_interpreter<long double>(m);
  const KernelInfo& info = k->info();
  double t_end = 0;
  int events = 0;
  std::vector<double> dtau;
  const Vector<double> xT = horus_flight<double>(*k, 1e-13, info.default_params, &t_end, &events, &dtau);
  EXPECT_EQ(dtau.size(), wrt.size());
  EXPECT_GT(events, 20) << "knots, layers, reversals and the stop";
  const SensitivityMatrix<double> S = sensitivity_matrix<double>(info, xT);

  std::vector<long double> p0;
  for (double v : info.default_params) p0.push_back(v);
  double worst = 0;
  for (std::size_t j = 0; j < wrt.size() && j < dtau.size(); ++j) {
    const auto o = static_cast<std::size_t>(offset_of(info, param[j]) + element[j]);
    // The differences' truncation error scales as h^2 (V0: 3.5e-3, 3.5e-5,
    // 3.5e-7 at h = 1e-5, 1e-6, 1e-7 relative); at 1e-8 the rest is ~1e-7.
    double worst_j = 0;  // this column's worst (the docs' table)
    const long double w0 = std::max(std::abs(p0[o]), w_floor);
    const long double h = 1e-8L * w0;
    std::vector<long double> pp = p0, pm = p0;
    pp[o] += h;
    pm[o] -= h;
    long double tp = 0, tm = 0;
    const Vector<long double> fp = horus_flight<long double>(*plain, 1e-18L, pp, &tp);
    const Vector<long double> fm = horus_flight<long double>(*plain, 1e-18L, pm, &tm);
    const double fd_t = static_cast<double>((tp - tm) / (2 * h));
    const double err_t = std::abs(dtau[j] - fd_t) / std::max(std::abs(fd_t), 1e-6 * t_end / static_cast<double>(w0));
    worst_j = std::max(worst_j, err_t);
    ::testing::Test::RecordProperty("t_" + wrt[j], sci(err_t));
    EXPECT_LT(err_t, 1e-6) << "t_end wrt " << wrt[j] << ": " << dtau[j] << " vs " << fd_t;
    for (int i = 0; i < 7; ++i) {
      const double fd = static_cast<double>((fp[i] - fm[i]) / (2 * h));
      // Relative to the column's scale in this state's units: |x_i| / |w_j|.
      const double scale =
          std::max(std::abs(fd), 1e-6 * std::abs(static_cast<double>(fp[i])) / static_cast<double>(w0));
      const double err = std::abs(S(i, static_cast<Eigen::Index>(j)) - fd) / scale;
      worst_j = std::max(worst_j, err);
      if (i == 6) ::testing::Test::RecordProperty("Q_" + wrt[j], sci(err));
      EXPECT_LT(err, 1e-6) << info.state_names[static_cast<std::size_t>(i)] << " wrt " << wrt[j] << ": "
                           << S(i, static_cast<Eigen::Index>(j)) << " vs " << fd;
    }
    ::testing::Test::RecordProperty("state_and_t_" + wrt[j], sci(worst_j));
    worst = std::max(worst, worst_j);
  }
  return worst;
}

TEST(HorusSensitivities, FinalConditionsMatchCentralDifferencesOfLongDoubleFlights) {
  const double worst = check_against_differences(kWrt, kWrt, {0, 0, 0, 0, 0}, 0.0L);
  RecordProperty("worst_relative_error", sci(worst));
}

// The control nodes: the knot values of the pchip tables (T[k], knots in
// increasing E: node n of alpha_nodes, entry first, is alpha_profile[5 - n]).
void check_nodes(const std::string& table, const std::string& param) {
  std::vector<std::string> wrt, params;
  std::vector<int> element;
  for (int k = 0; k < 6; ++k) {
    wrt.push_back(table + "[" + std::to_string(k) + "]");
    params.push_back(param);
    element.push_back(5 - k);
  }
  // h = 1e-8 rad at least: the tables are built in double, whose rounding
  // of the coefficients (1e-16 rad) must stay small against h (sigma_1 is
  // 0.0021 deg).
  const double worst = check_against_differences(wrt, params, element, 1.0L);
  ::testing::Test::RecordProperty("worst_relative_error", sci(worst));
}

TEST(HorusSensitivities, AlphaNodesMatchCentralDifferencesOfLongDoubleFlights) {
  check_nodes("alpha_profile", "alpha_nodes");
}

TEST(HorusSensitivities, SigmaNodesMatchCentralDifferencesOfLongDoubleFlights) {
  check_nodes("sigma_profile", "sigma_nodes");
}

}  // namespace
}  // namespace taylorc
