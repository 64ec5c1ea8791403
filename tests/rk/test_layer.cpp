// The discontinuity layer (runtime/discontinuity/layer.hpp): its rules by
// hand on a hand-made KernelInfo, and the same meaning of a crossing in
// every integrator that uses it (Taylor, RKF5(6) with and without G-stop,
// odeint) on a model whose crossing times are known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/discontinuity/layer.hpp"
#include "runtime/integrator/taylor_integrator.hpp"
#include "runtime/rk/odeint_adapter.hpp"
#include "runtime/rk/rkf_integrator.hpp"
#include "tests/rk/rk_support.hpp"

namespace taylorc {
namespace {

using discontinuity::Firing;
using discontinuity::Layer;
using discontinuity::State;

// Two states, rows 0, 1; a piecewise definition of row 0 with breakpoints 1
// and 2; a table of row 1; events: 0 assigns state 1 = value 0 (up), 1 and
// 2 stop (down, any); mode m.
KernelInfo layer_info() {
  KernelInfo info;
  info.model_name = "layer";
  info.n_states = 2;
  info.n_vars = 2;
  info.state_names = {"x", "y"};
  info.der_var = {0, 1};
  info.mode_names = {"m"};
  info.default_modes = {0.0};
  info.n_piecewise = 1;
  info.piecewise = {PiecewiseInfo{0, {1.0, 2.0}}};
  info.table_names = {"w"};
  info.tables = {TableInfo{"w", 1}};
  using K = ActionInfo::Kind;
  info.events = {EventInfo{"assign",
                           0,
                           events::Direction::up,
                           false,
                           events::FinderKind::polynomial,
                           {ActionInfo{K::AssignState, 1, 0}, ActionInfo{K::AssignMode, 0, 1}},
                           {}},
                 EventInfo{"first_stop",
                           1,
                           events::Direction::down,
                           false,
                           events::FinderKind::polynomial,
                           {ActionInfo{K::Record, -1, -1}, ActionInfo{K::Stop, -1, -1}},
                           {}},
                 EventInfo{"second_stop",
                           1,
                           events::Direction::any,
                           false,
                           events::FinderKind::polynomial,
                           {ActionInfo{K::Stop, -1, -1}},
                           {}}};
  info.n_action_values = 2;
  return info;
}

// action_values: value 0 = 10 x + the branch it sees, value 1 = 7; counts
// its calls.
class LayerKernel final : public Kernel<double> {
 public:
  LayerKernel() : info_(layer_info()) {}
  const KernelInfo& info() const override { return info_; }
  void jet(double*, int, const StepInputs<double>&) const override {}
  void initial_state(const double*, double* x) const override { x[0] = x[1] = 0.0; }
  void action_values(const double* x, const StepInputs<double>& in, double* out) const override {
    ++calls;
    out[0] = 10.0 * x[0] + in.branches[0];
    out[1] = 7.0;
  }
  mutable int calls = 0;

 private:
  KernelInfo info_;
};

TEST(DiscontinuityLayer, RegionOfAValueOnAPointGoesByItsMotion) {
  const LayerKernel k;
  const Layer<double> layer(k.info(), "test");
  State<double> s;
  layer.init(s);
  EXPECT_EQ(layer.region_for(s, 0, 1.5), 1);
  EXPECT_EQ(layer.region_for(s, 0, 1.0, +1), 1);
  EXPECT_EQ(layer.region_for(s, 0, 1.0, -1), 0);
  EXPECT_EQ(layer.region_for(s, 0, 1.0, 0), 1);  // b_{j-1} <= x
  EXPECT_EQ(layer.region_for(s, 0, 2.5), 2);
  EXPECT_EQ(layer.region_for(s, 0, std::nan("")), 0);  // NaN keeps the region
  // A table at rest on its last knot is in its last segment, moving up it
  // is above it.
  layer.set_table(s, 0,
                  std::make_shared<const tables::Table>(
                      tables::linear_table(Eigen::VectorXd::LinSpaced(3, 0.0, 2.0), Eigen::VectorXd::Zero(3))));
  EXPECT_EQ(layer.region_for(s, 1, 2.0, 0), 2);   // segment 1 of 0..1
  EXPECT_EQ(layer.region_for(s, 1, 2.0, +1), 3);  // segment 2: above the last knot
  EXPECT_EQ(layer.region_for(s, 1, -1.0), 0);     // segment -1: below the first
  layer.set_region(s, 1, 3);
  EXPECT_EQ(layer.segment(s, 0), 2);
  EXPECT_EQ(s.segment_data[0], 2.0);  // the record the kernel reads: x_i of the held end
}

TEST(DiscontinuityLayer, CrossingsCountInTheirDirectionInTime) {
  const LayerKernel k;
  const Layer<double> layer(k.info(), "test");
  // Event 0 is `up`: from negative to positive forward, from positive to
  // negative backward (where g increases with t as well).
  EXPECT_EQ(layer.event_crossing(0, -1, 0.5, +1), 1);
  EXPECT_EQ(layer.event_crossing(0, +1, -0.5, -1), 1);
  EXPECT_EQ(layer.event_crossing(0, +1, -0.5, +1), 0);  // down: not this event's
  EXPECT_EQ(layer.event_crossing(0, -1, -0.5, +1), 0);  // no sign change
  EXPECT_EQ(layer.event_crossing(0, 0, 0.5, +1), 0);    // no sign known
  EXPECT_EQ(layer.event_crossing(2, +1, -0.5, +1), -1);
  EXPECT_EQ(layer.event_crossing(2, +1, std::nan(""), +1), 0);
}

TEST(DiscontinuityLayer, FiresSwitchesThenEventsWithOneValueCall) {
  LayerKernel k;
  const Layer<double> layer(k.info(), "test");
  State<double> s;
  layer.init(s);
  std::vector<double> x = {1.25, 3.0}, x_lo = {1e-17, 2e-17}, modes = {0.0};
  const std::vector<Firing> firings = {Firing{0, +1, 2}, Firing{2, +1, 0}, Firing{3, -1, 0}, Firing{4, -1, 0}};
  discontinuity::FireAt<double> at;
  at.kernel = &k;
  at.t_log = 4.0;
  at.t_eval = 4.0;
  at.x = x.data();
  at.x_lo = x_lo.data();
  at.modes = modes.data();
  const discontinuity::Fired f = layer.fire(s, firings, at);
  EXPECT_EQ(k.calls, 1);
  EXPECT_EQ(x[1], 10.0 * 1.25 + 2);  // the values after the switch to branch 2
  EXPECT_EQ(x_lo[1], 0.0);           // an assigned state's low part is cleared
  EXPECT_EQ(x_lo[0], 1e-17);
  EXPECT_EQ(modes[0], 7.0);
  EXPECT_EQ(f.stop_event, 1);  // the first stopping event is the outcome
  EXPECT_TRUE(f.assigned);
  EXPECT_EQ(f.n, 4);
  ASSERT_EQ(s.log.size(), 4u);
  EXPECT_EQ(s.log[0].kind, EventKind::piecewise);
  EXPECT_EQ(s.log[0].from, 0);
  EXPECT_EQ(s.log[0].to, 2);
  EXPECT_EQ(s.log[1].index, 0);
  EXPECT_EQ(s.log[3].index, 2);
  EXPECT_EQ(s.counts[static_cast<std::size_t>(EventKind::piecewise)], 1);
  EXPECT_EQ(s.counts[static_cast<std::size_t>(EventKind::user)], 3);
  EXPECT_EQ(layer.branch(s, 0), 2);
  EXPECT_EQ(layer.name(s.log[2]), "first_stop");
  EXPECT_EQ(layer.outcome(IntegratorStatus::Stopped, f.stop_event), "first_stop");
}

TEST(DiscontinuityLayer, ZenoAfterARunOfTinyEventSteps) {
  State<double> s;
  const discontinuity::ZenoRule<double> rule{3, 1e-6};
  EXPECT_FALSE(Layer<double>::note_step(s, rule, true, 1e-7, 0.0));
  EXPECT_FALSE(Layer<double>::note_step(s, rule, true, 1e-6, 0.0));   // at most zeno_step counts
  EXPECT_FALSE(Layer<double>::note_step(s, rule, false, 1e-7, 0.0));  // a step without an event ends the run
  EXPECT_FALSE(Layer<double>::note_step(s, rule, true, 1e-7, 0.0));
  EXPECT_FALSE(Layer<double>::note_step(s, rule, true, 0.0, 0.0));
  EXPECT_TRUE(Layer<double>::note_step(s, rule, true, 1e-7, 0.0));
}

TEST(DiscontinuityLayer, TablesWithoutDataAreNamed) {
  const LayerKernel k;
  const Layer<double> layer(k.info(), "SomeIntegrator");
  State<double> s;
  layer.init(s);
  try {
    layer.require_tables(s);
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "SomeIntegrator: table 'w' has no data (set_table)");
  }
  EXPECT_THROW(layer.table_index("nope"), std::out_of_range);
}

// x' = 1 from 0: x = t. A piecewise rate with a breakpoint at 0.5 (G-stop);
// x = x - 1 at t = 1.25 and 2.25 (the argument jumps back below the
// breakpoint), `never` only down (the jumps are no crossing), `end` stops
// at t = 3.
const char* kLine = R"(model line
state x = 0
state y = 0
der x = 1
der y = piecewise(x) {
    < 0.5 : 1
    else  : 2
}
event drop: t - 1.25 up -> x = x - 1, record
event drop_again: t - 2.25 up -> x = x - 1
event never: x - 0.75 down -> stop
event end: t - 3 up -> stop
)";

struct Entry {
  EventKind kind;
  int index;
  int crossing;
  double t;
};

template <class I>
std::vector<Entry> entries(const I& integ) {
  std::vector<Entry> out;
  for (const auto& e : integ.event_log()) out.push_back(Entry{e.kind, e.index, e.crossing, e.t});
  return out;
}

void expect_user_events(const std::vector<Entry>& log, const std::string& who) {
  std::vector<Entry> user;
  for (const Entry& e : log)
    if (e.kind == EventKind::user) user.push_back(e);
  ASSERT_EQ(user.size(), 3u) << who;
  const double times[] = {1.25, 2.25, 3.0};
  const int index[] = {0, 1, 3};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(user[static_cast<std::size_t>(i)].index, index[i]) << who;
    EXPECT_EQ(user[static_cast<std::size_t>(i)].crossing, 1) << who;
    EXPECT_NEAR(user[static_cast<std::size_t>(i)].t, times[i], 1e-9) << who;
  }
}

TEST(DiscontinuityLayer, EveryIntegratorGivesACrossingTheSameMeaning) {
  const auto k = testing::kernel_from(kLine);
  TaylorOptions<double> to;
  to.tol_abs = to.tol_rel = 1e-13;
  TaylorIntegrator<double> tsi(*k, to);
  const auto rt = tsi.propagate_until(10.0);
  EXPECT_EQ(tsi.outcome(rt), "end");
  expect_user_events(entries(tsi), "tsi");
  // G-stops: the breakpoint at t = 0.5, 1.5 and 2.5, and the jumps back
  // below it by the assignments at t = 1.25 and 2.25 -- each once, in every
  // integrator with G-stop.
  EXPECT_EQ(tsi.gstop_count(EventKind::piecewise), 5);
  EXPECT_EQ(tsi.gstop_count(EventKind::user), 3);
  EXPECT_NEAR(tsi.state()[1], 0.5 + 2 * 0.75 + 0.25 + 2 * 0.75 + 0.25 + 2 * 0.5, 1e-11);

  rk::RkfIntegrator<double> rkf(*k, rk_test::tolerance(1e-12));
  const auto rr = rkf.propagate_until(10.0);
  EXPECT_EQ(rkf.outcome(rr), "end");
  expect_user_events(entries(rkf), "rkf56-gstop");
  EXPECT_EQ(rkf.gstop_count(EventKind::piecewise), 5);
  EXPECT_EQ(rkf.gstop_count(EventKind::user), 3);
  EXPECT_NEAR(rkf.state()[1], tsi.state()[1], 1e-9);

  rk::RkOptions<double> no = rk_test::tolerance(1e-12, false);
  no.locate_events = true;
  rk::RkfIntegrator<double> plain(*k, no);
  EXPECT_EQ(plain.outcome(plain.propagate_until(10.0)), "end");
  expect_user_events(entries(plain), "rkf56");
  EXPECT_EQ(plain.gstop_count(EventKind::piecewise), 0);

  rk::OdeintOptions<double> oo;
  oo.tol_abs = oo.tol_rel = 1e-12;
  rk::OdeintIntegrator<double> ode(*k, rk::OdeintMethod::dopri5, oo);
  EXPECT_EQ(ode.outcome(ode.propagate_until(10.0)), "end");
  const std::vector<Entry> log = entries(ode);
  // Events at the step ends (the stop located): the same events, in order.
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0].index, 0);
  EXPECT_EQ(log[1].index, 1);
  EXPECT_EQ(log[2].index, 3);
  EXPECT_NEAR(log[2].t, 3.0, 1e-9);
  EXPECT_EQ(ode.gstop_count(EventKind::user), 3);
}

}  // namespace
}  // namespace taylorc
