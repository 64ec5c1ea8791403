// Root finders through the engine and the integrator: a dip inside one step
// (found by polynomial isolation, missed by the end-point sign test the
// paper's finders start from), and all four agreeing on event times.
#include <cmath>

#include "runtime/events/event_engine.hpp"
#include "runtime/events/find_root.hpp"
#include "tests/gstop/gstop_support.hpp"

namespace taylorc {
namespace {

using events::FinderKind;
using gstop_test::kernel_from;
using gstop_test::log_of;
using gstop_test::names;
using gstop_test::times_of;
using gstop_test::tolerance;

// A kernel-less engine: one state, one event on row 0.
KernelInfo one_event_info(events::Direction d, FinderKind finder) {
  KernelInfo info;
  info.model_name = "hand";
  info.n_states = 1;
  info.n_vars = 1;
  info.state_names = {"x"};
  info.der_var = {0};
  EventInfo e;
  e.name = "dip";
  e.var = 0;
  e.direction = d;
  e.has_finder = true;
  e.finder = finder;
  e.actions = {ActionInfo{ActionInfo::Kind::Record, -1, -1}};
  info.events = {e};
  return info;
}

TEST(Finders, DipInsideOneStepIsFoundByPolynomialIsolationOnly) {
  // g(s) = (s - 0.5)^2 - 0.01 over s in [0, 1]: g(0) = g(1) = 0.24 > 0,
  // negative on (0.4, 0.6).
  const int order = 4;
  const std::vector<double> tape = {0.24, -1.0, 1.0, 0.0, 0.0};
  for (FinderKind f : {FinderKind::polynomial, FinderKind::ratio, FinderKind::muller, FinderKind::newton}) {
    const KernelInfo info = one_event_info(events::Direction::any, f);
    EventEngine<double> engine;
    engine.prepare(info, order, EventOptions<double>{});
    const auto hit = engine.find(tape.data(), order, 1.0, 0.0);
    if (f == FinderKind::polynomial) {
      ASSERT_TRUE(hit.found);
      EXPECT_NEAR(hit.s, 0.4, 1e-15);
    } else {
      EXPECT_FALSE(hit.found) << events::to_string(f);
    }
  }
  // The end-point sign test is what misses it.
  const std::span<const double> g(tape.data(), tape.size());
  EXPECT_FALSE(events::end_point_bracket(g, 1.0, events::Direction::any).search);
  EXPECT_EQ(events::poly_roots(g, 1.0).roots.size(), 2u);
}

TEST(Finders, DipInsideOneStepThroughTheIntegrator) {
  // x' = 1 has a polynomial solution, so the first step spans [0, 1]: the
  // dip of g = (t - 0.5)^2 - 0.01 below zero lies inside it.
  const char* src = R"(model dip
state x = 0
der x = 1
event enter: (t - 0.5)^2 - 0.01 down -> record
event leave: (t - 0.5)^2 - 0.01 up -> record
)";
  const auto k = kernel_from(src);
  for (FinderKind f : {FinderKind::polynomial, FinderKind::newton, FinderKind::muller, FinderKind::ratio}) {
    TaylorOptions<double> o = tolerance(1e-15);
    o.events.default_finder = f;
    TaylorIntegrator<double> ti(*k, o);
    const auto r = ti.propagate_until(1.0);
    ASSERT_EQ(r.status, IntegratorStatus::Success);
    const auto log = log_of(ti);
    if (f == FinderKind::polynomial) {
      ASSERT_EQ(log.size(), 2u) << names(log);
      EXPECT_NEAR(log[0].t, 0.4, 1e-15);
      EXPECT_NEAR(log[1].t, 0.6, 1e-15);
    } else {
      EXPECT_TRUE(log.empty()) << events::to_string(f) << ": " << names(log);
      EXPECT_EQ(r.n_steps, 1);
    }
  }
}

// Non-polynomial event functions, one per finder by `using`, and the same
// events with the finder forced by the runtime option.
const char* kFinderModel = R"(model finders
state x = 1
state y = 0
der x = -x
der y = cos(y) + 0.5
event p: x - 0.3 down -> record using poly
event r: x - 0.3 down -> record using ratio
event m: x - 0.3 down -> record using muller
event n: x - 0.3 down -> record using newton
event sp: sin(3 * t) any -> record using poly
event sr: sin(3 * t) any -> record using ratio
event sm: sin(3 * t) any -> record using muller
event sn: sin(3 * t) any -> record using newton
event yp: y - 2 up -> record using poly
event yr: y - 2 up -> record using ratio
event ym: y - 2 up -> record using muller
event yn: y - 2 up -> record using newton
)";

TEST(Finders, AllFourAgreeOnEventTimes) {
  const auto k = kernel_from(kFinderModel);
  const double T = 4.0;
  TaylorIntegrator<double> ti(*k, tolerance(1e-15));
  ASSERT_EQ(ti.propagate_until(T).status, IntegratorStatus::Success);
  // Closed forms: x = e^-t; sin 3t = 0 at k pi / 3 (t = 0 fires at the start).
  const auto p = times_of(ti, "p");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(p[0], std::log(1 / 0.3), 1e-13);
  const auto sp = times_of(ti, "sp");
  ASSERT_EQ(sp.size(), 4u);  // 0, pi/3, 2pi/3, pi
  for (std::size_t i = 0; i < sp.size(); ++i) EXPECT_NEAR(sp[i], i * M_PI / 3, 1e-13) << i;
  const auto yp = times_of(ti, "yp");
  ASSERT_EQ(yp.size(), 1u);
  for (const char* base : {"", "s", "y"}) {
    const auto ref = times_of(ti, std::string(base) + "p");
    for (const char* f : {"r", "m", "n"}) {
      const auto t = times_of(ti, std::string(base) + f);
      ASSERT_EQ(t.size(), ref.size()) << base << f;
      for (std::size_t i = 0; i < t.size(); ++i)
        EXPECT_NEAR(t[i], ref[i], 1e-12 * std::max(1.0, std::abs(ref[i]))) << base << f << " " << i;
    }
  }
}

TEST(Finders, ForcedFinderGivesTheSameTimes) {
  const auto k = kernel_from(kFinderModel);
  std::vector<std::vector<double>> all;
  for (FinderKind f : {FinderKind::polynomial, FinderKind::ratio, FinderKind::muller, FinderKind::newton}) {
    TaylorOptions<double> o = tolerance(1e-15);
    o.events.default_finder = f;
    o.events.force_finder = true;
    TaylorIntegrator<double> ti(*k, o);
    ASSERT_EQ(ti.propagate_until(4.0).status, IntegratorStatus::Success);
    std::vector<double> t;
    for (const auto& e : ti.event_log()) t.push_back(e.t);
    all.push_back(t);
  }
  for (std::size_t f = 1; f < all.size(); ++f) {
    ASSERT_EQ(all[f].size(), all[0].size()) << f;
    for (std::size_t i = 0; i < all[f].size(); ++i) EXPECT_NEAR(all[f][i], all[0][i], 1e-12) << f << " " << i;
  }
}

TEST(Finders, BouncingBallWithEachFinder) {
  std::vector<double> ref;
  for (FinderKind f : {FinderKind::polynomial, FinderKind::ratio, FinderKind::muller, FinderKind::newton}) {
    const auto k = kernel_from(R"(model ball
param g = 9.81
state h = 10
state v = 0
der h = v
der v = -g
event bounce: h down -> v = -0.9 * v
)");
    TaylorOptions<double> o = tolerance(1e-15);
    o.events.default_finder = f;
    TaylorIntegrator<double> ti(*k, o);
    ASSERT_EQ(ti.propagate_until(15.0).status, IntegratorStatus::Success);
    const auto t = times_of(ti, "bounce");
    if (ref.empty()) ref = t;
    ASSERT_EQ(t.size(), ref.size()) << events::to_string(f);
    for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], ref[i], 1e-12 * ref[i]) << events::to_string(f);
  }
  EXPECT_GT(ref.size(), 5u);
}

}  // namespace
}  // namespace taylorc
