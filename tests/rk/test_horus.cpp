// RKF5(6) on the HORUS reentry model (models/horus.ode, no wind) through the
// interpreter, against the Taylor integrator on the same kernel: with G-stop
// the same discontinuities in the same order and final states that agree to
// the RKF's tolerance level (paper Table 4's experiment, here at 1e-12);
// without G-stop the layer changes and bank reversals are stepped over and
// the end conditions differ by orders of magnitude more (Table 3, Fig. 4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/rk/rkf_integrator.hpp"
#include "runtime/tables/table_builders.hpp"
#include "tests/rk/rk_support.hpp"

namespace taylorc::rk {
namespace {

struct Horus {
  std::unique_ptr<Kernel<double>> kernel;
  std::shared_ptr<const tables::Table> alpha, sigma;
  std::vector<double> params;
};

std::vector<double> param_values(const KernelInfo& info, const std::string& name) {
  for (const auto& p : info.params)
    if (p.name == name)
      return {info.default_params.begin() + p.offset, info.default_params.begin() + p.offset + p.size};
  ADD_FAILURE() << "no parameter " << name;
  return {};
}

// The default control profile (pchip tables through the model's nodes) and
// the initial bank sign towards the target, as tests/horus does it.
Horus horus() {
  Horus h;
  h.kernel = make_interpreter<double>(load_model_file(std::string(TAYLORC_MODELS_DIR) + "/horus.ode"));
  const KernelInfo& info = h.kernel->info();
  auto E = param_values(info, "E_nodes"), a = param_values(info, "alpha_nodes"), s = param_values(info, "sigma_nodes");
  std::reverse(E.begin(), E.end());
  std::reverse(a.begin(), a.end());
  std::reverse(s.begin(), s.end());
  const auto vec = [](const std::vector<double>& v) {
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  h.alpha = std::make_shared<const tables::Table>(tables::pchip_table(vec(E), vec(a)));
  h.sigma = std::make_shared<const tables::Table>(tables::pchip_table(vec(E), vec(s)));
  h.params = info.default_params;
  // chi_e at the initial state (an output: a full order-0 jet).
  std::vector<double> x(static_cast<std::size_t>(info.n_states)), f(x.size());
  h.kernel->initial_state(h.params.data(), x.data());
  KernelRhs<double> rhs(*h.kernel);
  rhs.set_table("alpha_profile", h.alpha);
  rhs.set_table("sigma_profile", h.sigma);
  rhs.eval_selected(0.0, x.data(), f.data());
  std::vector<double> tape(static_cast<std::size_t>(info.n_vars));
  std::copy(x.begin(), x.end(), tape.begin());
  h.kernel->jet(tape.data(), 0, rhs.inputs(0.0));
  int chi_e = -1;
  for (std::size_t i = 0; i < info.output_names.size(); ++i)
    if (info.output_names[i] == "chi_e") chi_e = info.output_var[i];
  EXPECT_GE(chi_e, 0);
  for (const auto& p : info.params)
    if (p.name == "bank_sign0") h.params[static_cast<std::size_t>(p.offset)] = tape[static_cast<std::size_t>(chi_e)] > 0 ? 1.0 : -1.0;
  return h;
}

template <class I>
void setup(I& in, const Horus& h) {
  in.set_table(0, h.alpha);
  in.set_table(1, h.sigma);
  in.set_params(h.params);
}

double max_relative_difference(const Vector<double>& a, const Vector<double>& b) {
  double worst = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1e-3, std::abs(b[i])));
  return worst;
}

TEST(RkfHorus, GstopAgreesWithTheTaylorIntegratorWithoutGstopItDoesNot) {
  const Horus h = horus();
  ASSERT_EQ(h.kernel->info().tables.size(), 2u);
  TaylorOptions<double> to;
  to.tol_abs = to.tol_rel = 1e-14;
  TaylorIntegrator<double> ti(*h.kernel, to);
  setup(ti, h);
  const auto rt = ti.propagate_until(1e4);
  ASSERT_EQ(rt.status, IntegratorStatus::Stopped);
  ASSERT_EQ(ti.outcome(rt), "taem");

  double diff[2] = {0, 0};
  for (bool gstop : {true, false}) {
    RkfIntegrator<double> rkf(*h.kernel, rk_test::tolerance(1e-12, gstop));
    setup(rkf, h);
    const auto r = rkf.propagate_until(1e4);
    ASSERT_EQ(r.status, IntegratorStatus::Stopped) << gstop;
    diff[gstop] = max_relative_difference(rkf.state(), ti.state());
    std::printf("  HORUS RKF5(6) tol 1e-12 %s: %s at t = %.9f (Taylor 1e-14: %.9f), %lld steps, %lld rejected, %lld RHS "
                "(%lld locating), %zu log entries (Taylor %zu); max relative state difference %.2e\n",
                gstop ? "G-stop   " : "no G-stop", rkf.outcome(r).c_str(), r.t, rt.t, static_cast<long long>(r.n_steps),
                static_cast<long long>(r.n_rejected), static_cast<long long>(r.n_rhs),
                static_cast<long long>(r.n_locate_rhs), rkf.event_log().size(), ti.event_log().size(), diff[gstop]);
    if (!gstop) continue;
    EXPECT_EQ(rkf.outcome(r), "taem");
    EXPECT_NEAR(r.t, rt.t, 1e-6);
    ASSERT_EQ(rkf.event_log().size(), ti.event_log().size());
    for (std::size_t i = 0; i < ti.event_log().size(); ++i) {
      const auto &a = ti.event_log()[i], &b = rkf.event_log()[i];
      EXPECT_EQ(ti.event_name(a), rkf.event_name(b)) << i;
      EXPECT_EQ(a.crossing, b.crossing) << i;
      EXPECT_EQ(a.from, b.from) << i;
      EXPECT_EQ(a.to, b.to) << i;
      EXPECT_NEAR(a.t, b.t, 1e-5) << i;
    }
  }
  EXPECT_LT(diff[1], 1e-7);
  EXPECT_GT(diff[0], 100 * diff[1]);
}

}  // namespace
}  // namespace taylorc::rk
