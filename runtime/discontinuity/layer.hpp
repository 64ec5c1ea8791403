// The discontinuity layer: what a crossing means, for every integrator
// (TaylorIntegrator through EventEngine, RkfIntegrator, OdeintIntegrator;
// the batch integrator of issue 12 with one State per lane).
//
// Division of labour. An integrator *locates*: it knows its solution over
// a step (the Taylor polynomial, RKF sub-steps, odeint steps) and finds
// where a switching function or an event function crosses (polynomial
// isolation, Muller, Illinois), and it keeps what its own locator needs
// not to find a root twice (the Taylor cooldown, the RKF "hair"). The layer
// *decides*, the same way for all of them:
//   - the switching functions: a piecewise definition or a table is a
//     Switch, a sorted set of points (breakpoints, knots); region r lies
//     between points r-1 and r (branch r; table segment r - 1, -1 below the
//     first knot, n above the last); region_for() is the one choice of a
//     region from an argument's value (a value on a point goes by its
//     motion), set_region() writes the branch / segment record the kernel
//     reads (fill());
//   - events: which crossings count (an event's direction, in time;
//     event_crossing()), which stop and which assign;
//   - firing (fire()): at a cut, the switches in function order (logged as
//     G-stops), then the model events in declaration order: every
//     assignment value from one Kernel::action_values call at the event
//     state after the switches, then each event's actions in their listed
//     order (STATE = v, MODE = v, record, stop); the first stopping event is
//     the outcome. Every firing is logged and counted once;
//   - the Zeno guard (note_step), the event limit and terminal statuses of
//     a propagate loop (count_step, continues), tables without data
//     (require_tables), names and outcome strings.
//
// Layer<T> is immutable after construction (the model's description, from
// KernelInfo: shared by every trajectory of a kernel); State<T> is a plain
// per-trajectory object (regions, branch and segment records, tables, the
// event log and counts, the Zeno run). Nothing allocates after init() and
// set_table() but the log (one entry per firing).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "runtime/discontinuity/saltation.hpp"
#include "runtime/events/event_options.hpp"
#include "runtime/integrator/taylor_options.hpp"
#include "runtime/kernel/kernel.hpp"
#include "runtime/tables/table.hpp"

namespace taylorc::discontinuity {

// A piecewise definition or a table as a sorted set of switching points.
template <class T>
struct Switch {
  EventKind kind = EventKind::piecewise;
  int index = 0;     // the piecewise definition or table in KernelInfo
  int arg_var = -1;  // tape row of the argument (-1: a table declared, not used)
  std::vector<T> points;
  int region = 0;  // 0 .. points.size()
};

// What a model event does, from KernelInfo once.
struct EventTraits {
  int var = 0;  // tape row of its function
  events::Direction direction = events::Direction::any;
  bool stops = false;
  bool assigns = false;  // STATE = v or MODE = v
};

// The discontinuity state of one trajectory.
template <class T>
struct State {
  std::vector<Switch<T>> switches;  // piecewise definitions (index order), then tables
  std::vector<std::int32_t> branches;
  std::vector<T> segment_data;  // kTableSegmentStride per table
  std::vector<std::shared_ptr<const tables::Table>> tables;
  std::vector<T> values;  // Kernel::action_values' output
  std::vector<EventRecord<T>> log;
  bool keep_log = true;
  std::array<std::int64_t, 3> counts{};  // firings by EventKind (user events, piecewise and table G-stops)
  std::int64_t fired = 0;                // all firings
  int zeno_run = 0;                      // consecutive tiny event steps
  JumpScratch<T> jump;                   // sensitivities' jumps (augmented kernels only)
};

// One thing that fires at a cut: function fn (a switch for fn <
// n_switches(), else model event fn - n_switches()), its crossing (+1 up,
// -1 down in time; 0 for a switch whose argument jumped), a switch's new
// region.
struct Firing {
  int fn = 0;
  int crossing = 0;
  int to = 0;
};

// Where fire() applies the actions: the integrator's state at the event.
template <class T>
struct FireAt {
  const Kernel<T>* kernel = nullptr;
  T t_log = T(0);   // the time logged
  T t_eval = T(0);  // the time Kernel::action_values sees
  T* x = nullptr;
  T* x_lo = nullptr;  // low parts of a compensated state (zeroed on assignment); may be null
  T* modes = nullptr;
  const T* params = nullptr;
};

struct Fired {
  int n = 0;            // switches and events fired
  int stop_event = -1;  // first event with `stop`, -1 if none
  bool assigned = false;
  // An assignment changed a state's or a mode's value: an event function
  // may have jumped (else it is the same function of the same state).
  bool moved = false;
};

// The Zeno guard's rule: `steps` consecutive event steps each at most
// `step` long (0: 1024 eps max(1, |t|)) end the call; steps = 0: off.
template <class T>
struct ZenoRule {
  int steps = 100;
  T step = T(0);
};

template <class T>
class Layer {
 public:
  Layer() = default;
  // Checks the KernelInfo's piecewise definitions, tables and events
  // (std::invalid_argument "<who>: ..."); `who` names the integrator in
  // every error message (a string literal).
  Layer(const KernelInfo& info, const char* who);

  const KernelInfo& info() const { return *info_; }
  int n_piecewise() const { return n_piecewise_; }
  int n_tables() const { return n_tables_; }
  int n_switches() const { return n_piecewise_ + n_tables_; }
  int n_events() const { return static_cast<int>(events_.size()); }
  const EventTraits& event(int j) const { return events_[static_cast<std::size_t>(j)]; }

  // A fresh state: every region 0, no table data, empty log and counts.
  void init(State<T>& s, bool keep_log = true) const;

  // Table data (shared, immutable); its region is reset to 0.
  // std::out_of_range for an unknown index or name.
  void set_table(State<T>& s, int i, std::shared_ptr<const tables::Table> table) const;
  int table_index(const std::string& name) const;
  int missing_table(const State<T>& s) const;  // -1 if none
  // std::logic_error "<who>: table 'NAME' has no data (set_table)".
  void require_tables(const State<T>& s) const;

  // The region argument value x of switch i lies in; a value exactly on a
  // point goes to the side of its motion (> 0 up, < 0 down; 0: the kernel's
  // convention, b_{j-1} <= x for a branch, Table::segment for a table: x_n
  // in the last segment). NaN keeps the region.
  static int region_for(const Switch<T>& sw, T x, int motion);
  int region_for(const State<T>& s, int i, T x, int motion = 0) const {
    return region_for(s.switches[static_cast<std::size_t>(i)], x, motion);
  }
  void set_region(State<T>& s, int i, int region) const;
  // The branch (piecewise) or segment (table) of a region, as logged.
  static int log_value(const Switch<T>& sw, int region) { return sw.kind == EventKind::table ? region - 1 : region; }
  int branch(const State<T>& s, int piecewise) const;
  int segment(const State<T>& s, int table) const;
  // The branch and segment records for a kernel call (null when none).
  static void fill(const State<T>& s, StepInputs<T>& in) {
    in.branches = s.branches.empty() ? nullptr : s.branches.data();
    in.table_segments = s.segment_data.empty() ? nullptr : s.segment_data.data();
  }

  // The crossing in time (+1 up, -1 down) of a function whose sign was
  // `sign_before` (in the direction of integration) when it changes sign.
  static int time_crossing(int sign_before, int direction) { return (sign_before < 0) == (direction > 0) ? 1 : -1; }
  // Whether event j fires on a crossing (+1 up, -1 down in time).
  bool accepts(int j, int crossing) const;
  // Event j's crossing from sign `sign_before` (0: unknown) to value v, 0
  // when none that counts (same sign, NaN, or not in its direction).
  int event_crossing(int j, int sign_before, T v, int direction) const;

  // Applies the firings (switches first, in function order, then events)
  // at `at` and logs them.
  Fired fire(State<T>& s, std::span<const Firing> firings, const FireAt<T>& at) const;
  // A switch made outside fire() (after an event the argument turned out to
  // be past a point, or jumped): logged and counted as a G-stop at time t.
  void record_switch(State<T>& s, int i, int from, int crossing, T t) const;

  // The Zeno guard, once per step (cut: the step ended on a firing, not
  // stopped). True when tripped.
  static bool note_step(State<T>& s, const ZenoRule<T>& rule, bool cut, T h_abs, T t);

  std::string name(const EventRecord<T>& r) const;
  std::string outcome(IntegratorStatus status, int stop_event) const;

 private:
  const KernelInfo* info_ = nullptr;
  const char* who_ = "";
  int n_piecewise_ = 0;
  int n_tables_ = 0;
  std::vector<EventTraits> events_;
};

// The propagate loops' bookkeeping of one step s: count_step adds it to r
// (its |h| in the step bounds when it moved, its firings); continues says
// whether the loop goes on after it, else sets r's status (s's own and its
// stop event, or TooManyEvents once max_events, 0 = unlimited, is reached).
template <class Result, class T>
void count_step(Result& r, const StepResult<T>& s) {
  if (s.h != T(0)) {
    ++r.n_steps;
    const T h = math::fabs(s.h);
    if (h < r.min_h) r.min_h = h;
    if (h > r.max_h) r.max_h = h;
  }
  r.n_events += s.n_events;
}

template <class Result, class T>
bool continues(Result& r, const StepResult<T>& s, std::int64_t max_events) {
  if (s.status != IntegratorStatus::Success) {
    r.status = s.status;
    r.stop_event = s.stop_event;
    return false;
  }
  if (max_events != 0 && r.n_events >= max_events) {
    r.status = IntegratorStatus::TooManyEvents;
    return false;
  }
  return true;
}

extern template class Layer<double>;
extern template class Layer<long double>;
#ifdef TAYLORC_HAS_FLOAT128
extern template class Layer<__float128>;
#endif

}  // namespace taylorc::discontinuity
