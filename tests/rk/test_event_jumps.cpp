// An event whose own action moves its function away from zero must still
// fire at its next crossing: x' = 1 from 0 with `cross: x - 1.25 up -> x =
// x - d` crosses at t_n = 1.25 + n d (analytic), in the Taylor integrator
// (whose cooldown must not outlast the jump) as in RKF5(6). The actions
// that leave the function on its root (`v = v`, a bounce) keep the cooldown
// that stops a root from firing twice: tests/gstop/test_pathological.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/rk/rkf_integrator.hpp"
#include "tests/rk/rk_support.hpp"

namespace taylorc::rk {
namespace {

struct Saw {
  std::string jump;  // d, as model text
  double d;
  double t_end;
  const char* direction = "up";
  double der = 1;  // x' (negative: the crossings go down)
};

std::string saw_model(const Saw& s) {
  const std::string sign = s.der > 0 ? "-" : "+";
  return "model saw\nstate x = 0\nder x = " + std::to_string(s.der) + "\nevent cross: x " + sign + " 1.25 " +
         s.direction + " -> x = x " + (s.der > 0 ? "-" : "+") + " " + s.jump + "\n";
}

// The analytic crossing times in (0, t_end].
std::vector<double> analytic_times(const Saw& s) {
  std::vector<double> out;
  const double rate = std::abs(s.der);
  for (int n = 0;; ++n) {
    const double t = (1.25 + n * s.d) / rate;
    if (t > s.t_end) break;
    out.push_back(t);
  }
  return out;
}

template <class I>
void expect_times(const I& in, const Saw& s, double tol, const char* who) {
  const std::vector<double> want = analytic_times(s);
  std::vector<double> got;
  for (const auto& r : in.event_log()) got.push_back(static_cast<double>(r.t));
  ASSERT_EQ(got.size(), want.size()) << who << ", jump " << s.jump << ": first firing at "
                                     << (got.empty() ? -1.0 : got[0]);
  double worst = 0;
  for (std::size_t n = 0; n < want.size(); ++n) worst = std::max(worst, std::abs(got[n] - want[n]));
  std::printf("  %s, jump %s: %zu crossings, worst |t - t_n| %.2e\n", who, s.jump.c_str(), got.size(), worst);
  EXPECT_LT(worst, tol) << who << ", jump " << s.jump;
}

const Saw kSaws[] = {
    {"1", 1.0, 5.5},                // one unit of time between the crossings
    {"0.001", 1e-3, 1.3},           // 50 crossings, each within a thousandth
    {"1", 1.0, 5.5, "any"},         // any direction
    {"0.5", 0.5, 4.0, "down", -1},  // x' = -1, crossing x = -1.25 downwards
};

TEST(EventJumps, TaylorFiresAtEveryCrossingAfterTheActionMovesItsFunction) {
  for (const Saw& s : kSaws) {
    const auto k = rk_test::kernel_from(saw_model(s));
    TaylorOptions<double> o;
    o.tol_abs = o.tol_rel = 1e-15;
    TaylorIntegrator<double> ti(*k, o);
    ASSERT_EQ(ti.propagate_until(s.t_end).status, IntegratorStatus::Success);
    expect_times(ti, s, 1e-13, "Taylor double");
  }
}

TEST(EventJumps, TaylorLongDoubleFiresAtEveryCrossing) {
  const Saw s = kSaws[0];
  const auto k = rk_test::kernel_from<long double>(saw_model(s));
  TaylorOptions<long double> o;
  o.tol_abs = o.tol_rel = 1e-19L;
  TaylorIntegrator<long double> ti(*k, o);
  ASSERT_EQ(ti.propagate_until(static_cast<long double>(s.t_end)).status, IntegratorStatus::Success);
  expect_times(ti, s, 1e-15, "Taylor long double");
}

TEST(EventJumps, RkfFiresAtEveryCrossing) {
  for (const Saw& s : kSaws) {
    const auto k = rk_test::kernel_from(saw_model(s));
    RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-13));
    ASSERT_EQ(rkf.propagate_until(s.t_end).status, IntegratorStatus::Success);
    expect_times(rkf, s, 1e-11, "RKF5(6)");
  }
}

}  // namespace
}  // namespace taylorc::rk
