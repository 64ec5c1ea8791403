// The event engine: G-stop over one Taylor step (taylor-method.md §3,
// design.md §3; user-level summary in docs/events.md). TaylorIntegrator
// drives it; it can be driven by hand too (tests/gstop/test_finders.cpp).
//
// Switching functions. Every function is a row of the kernel's tape, so
// over a step it is a known polynomial g(s) = sum_k g_k s^k in the offset s
// from the step start:
//   - a model event: its row (KernelInfo::events[i].var);
//   - a piecewise definition in branch j (b_{j-1} <= x < b_j): x - b_{j-1}
//     and x - b_j, x its argument row (the constant subtracted from g_0);
//   - a table in segment i: x - x_i and x - x_{i+1} (segment -1 below the
//     first knot, n above the last: one function each).
// Only the breakpoints next to the active branch are live: the argument is
// continuous, so it reaches one of them before any other. A G-stop only
// counts when the argument leaves the branch (crosses the upper point going
// up, the lower going down, in the direction of integration), which is what
// keeps the breakpoint just crossed from triggering again.
//
// A step: find() rules out most functions by the fast exclusion test
// |g_0| > sum_k |g_k| |h|^k; for the others it shortens the step if their
// polynomials are not accurate over it (EventOptions::control_functions),
// then gives the earliest root s* (each function with its finder: `using`,
// else EventOptions::default_finder); the
// integrator advances to s* and calls fire(), which, for everything whose
// root lies within rounding of s* (4 eps (|t| + |s*|)), in this order:
//   1. G-stops: piecewise definitions in index order, then tables; the
//      branch/segment switches (StepInputs::branches/table_segments);
//   2. model events in declaration order: all assignment values are
//      computed first, by one Kernel::action_values call at the event state
//      (after the switches of 1., before any assignment); then each event's
//      actions are applied in their listed order (STATE = v, MODE = v;
//      `stop` marks the call terminal, the first stopping event is the
//      outcome; `record` only logs). Every firing event is logged, once.
// After any event the branches and segments are checked at the next jet
// (the event may have reversed an argument's motion or made it jump): an
// argument on a point of its branch within rounding and moving out of it
// switches there (a G-stop at the event time: the search could miss it when
// rounding put the argument past the point already); one that jumped (by
// more than sqrt(eps) relative: less is the kernel's rounding in recomputing
// it) is looked up anew (logged with crossing 0).
//
// Cooldown: an event that fired ignores its own roots for a short time, the
// time in which its function changes by its rounding error, times
// EventOptions::cooldown_factor (10):
//     tau = (factor * e / |c_m|)^(1/m),
// c_m the first non-zero Taylor coefficient (m >= 1) about the event. It is
// taken as the larger of two estimates: from the event step's polynomial,
// e = 4 eps sum_k |g_k| |s*|^k; and from the next step's jet, e = |g_0|
// there, the actual amount by which the recomputed function misses zero
// (a cancellation the first estimate cannot see). So the event's own root
// is not found again, whether the action removes it or not (`h down -> v =
// v`); a real root within the window is within rounding of the event.
// The second estimate is dropped when an action moved g away: an
// assignment changed a state's or mode's value and |g_0| exceeds sqrt(eps)
// sum_k |g_k| |s*|^k (the jump rule of the switches' arguments); |g_0| is
// then the jump, and a window from it would hide the next crossing
// (`x - 1.25 up -> x = x - 1` with x' = 1 fires at 1.25, 2.25, ...).
//
// Also decided:
//   - A crossing exactly at the start of an integration (g(t0) = 0 with a
//     sign change in the event's direction) fires, with a zero-length step.
//   - A touching (double) root is not a crossing; g identically zero never
//     fires (poly_roots.hpp).
//   - A root exactly at the step end fires in that step.
//   - Initial branches/segments: from the arguments' values, at most
//     n_switches + 1 passes (arguments may depend on other piecewise
//     definitions); an argument exactly on a point goes by its direction of
//     motion (the first non-zero coefficient of its row and the direction of
//     integration), else branch j for b_{j-1} <= x (Table::segment).
//   - gstop = false: branches and segments chosen that way at the start of
//     every step and held over it.
//   - Zeno guard: EventOptions::zeno_steps consecutive event steps each
//     shorter than zeno_step end the call (IntegratorStatus::Zeno).
//
// What a crossing means -- the branches and segments, the order of the
// firings, the actions, the log, the counts, the Zeno guard -- is the
// discontinuity layer's (runtime/discontinuity/layer.hpp), shared with the
// Runge-Kutta integrators; this engine locates the roots on the Taylor
// polynomials and keeps the cooldowns. No allocation per step (the log
// grows per event); no virtual call but Kernel::action_values, once per
// event time that assigns.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "runtime/discontinuity/layer.hpp"
#include "runtime/events/event_options.hpp"
#include "runtime/events/root_types.hpp"
#include "runtime/kernel/kernel.hpp"
#include "runtime/kernel/scalar_math.hpp"
#include "runtime/tables/table.hpp"

namespace taylorc {

template <class T>
class EventEngine {
 public:
  struct Hit {
    bool found = false;    // something fires at s
    T s = T(0);            // signed offset of the cut from the step start
    bool limited = false;  // !found: take the shorter step s, nothing fires
  };
  // Where fire() applies the actions: the integrator's state at the event.
  struct Target {
    const Kernel<T>* kernel = nullptr;
    T t = T(0);  // time of the event
    T* x = nullptr;
    T* x_lo = nullptr;  // low parts of a compensated state (zeroed on assignment); may be null
    T* modes = nullptr;
    const T* params = nullptr;
  };
  // What fire() did (switches and events fired, the first stopping event).
  using Fired = discontinuity::Fired;

  // Sizes everything for a kernel (throws std::invalid_argument "<who>:
  // ..." if its KernelInfo is inconsistent); afterwards nothing allocates
  // but the log. `tolerance`: the integrator's (smallest) tolerance, for the
  // accuracy of the functions' polynomials (EventOptions::control_functions).
  void prepare(const KernelInfo& info, int order, const EventOptions<T>& options, T tolerance = math::epsilon<T>(),
               const char* who = "EventEngine");

  // Any live function to search in a step.
  bool has_functions() const { return !events_.empty() || (gstop_ && !state_.switches.empty()); }
  const EventOptions<T>& options() const { return options_; }

  // Tables (shared, immutable). Setting one makes the next step choose the
  // segments anew.
  void set_table(int i, std::shared_ptr<const tables::Table> table);
  const tables::Table* table(int i) const { return state_.tables.at(static_cast<std::size_t>(i)).get(); }
  int n_tables() const { return layer_.n_tables(); }
  // The first table without data, -1 if none.
  int missing_table() const { return layer_.missing_table(state_); }
  // std::logic_error for a table without data.
  void require_tables() const { layer_.require_tables(state_); }

  // The discrete state the kernel reads (null pointers when there is none).
  const std::int32_t* branches() const { return state_.branches.empty() ? nullptr : state_.branches.data(); }
  const T* table_segments() const { return state_.segment_data.empty() ? nullptr : state_.segment_data.data(); }
  int branch(int piecewise) const { return layer_.branch(state_, piecewise); }
  int segment(int table) const { return layer_.segment(state_, table); }  // -1 .. n
  void fill(StepInputs<T>& in) const { discontinuity::Layer<T>::fill(state_, in); }
  // The layer and this trajectory's state in it.
  const discontinuity::Layer<T>& layer() const { return layer_; }
  const discontinuity::State<T>& state() const { return state_; }

  // Choose every branch and segment anew at the next select() (a new
  // initial state, time, parameters, modes or direction).
  void request_fresh() { fresh_ = true; }
  // request_fresh(), and forget cooldowns and the Zeno count.
  void reset();

  // After a jet at the current state with the current branches: choose the
  // branches/segments that need it. True if one changed: recompute the jet
  // and call again (at most n_switches() + 1 times, then end_selection()).
  bool selecting() const { return fresh_ || check_jumps_ || (!gstop_ && !state_.switches.empty()); }
  // Switches made after an event are logged as G-stops at time t (crossing
  // 0 for an argument that jumped).
  bool select(const T* tape, int order, int direction, T t);
  void end_selection() {
    fresh_ = false;
    check_jumps_ = false;
  }
  int n_switches() const { return layer_.n_switches(); }

  // The earliest root over the step [0, h] (signed) starting at time t0.
  Hit find(const T* tape, int order, T h, T t0);
  // The integrator advanced by |h| (cooldowns run down).
  void elapse(T h_abs);
  // Applies what find() found, at the cut; `tape` is still the step's jet.
  Fired fire(const T* tape, int order, const Target& target);
  // Zeno guard, fed once per step (cut: the step ended on an event). True
  // when tripped.
  bool note_step(bool cut, T h_abs, T t);

  const std::vector<EventRecord<T>>& log() const { return state_.log; }
  void clear_log() { state_.log.clear(); }
  // Since prepare(): firings of a kind (G-stops of piecewise definitions or
  // tables, model events), and all.
  std::int64_t gstop_count(EventKind kind) const { return state_.counts[static_cast<std::size_t>(kind)]; }
  std::int64_t fired_count() const { return state_.fired; }
  // The sensitivities' last jump (its dtau/dw: of the final time after a stop).
  const discontinuity::JumpScratch<T>& last_jump() const { return state_.jump; }

 private:
  // A piecewise definition or a table (discontinuity::Switch): points
  // p_0 < ... < p_{m-1} (breakpoints, or knots); region r in [0, m] lies
  // between p_{r-1} and p_r (branch r; table segment r - 1).
  using Switch = discontinuity::Switch<T>;
  struct Event {
    int var = 0;
    std::array<int, 2> terms{-1, -1};  // EventInfo::scale_vars (-1: none)
    events::Direction direction = events::Direction::any;
    events::FinderKind finder = events::FinderKind::polynomial;
    bool assigns = false;
    T cool_left = T(0);  // cooldown still to run, in |s|
    T cool_old = T(0);   // the event step's estimate, until the next jet's
    T scale = T(0);      // sum_k |g_k| |s*|^k at the last firing
    bool just_fired = false;
    bool moved = false;  // an assignment at the last firing changed a value
  };
  struct Live {
    int source = 0;  // as Candidate
    int side = 0;
    // An earlier live entry with the same function (a switch on the same
    // argument row and point, e.g. three piecewise definitions on H with the
    // same breakpoints): its search result is taken, not searched again.
    int alias = -1;
    int var = -1;  // switches: the argument row, and the point
    T point = T(0);
    bool found = false;  // pass 2's result for this function
    T s = T(0);
    int crossing = 0;
  };
  struct Candidate {
    T s;
    int source;  // switch index, or n_switches + event index
    int side;    // switches: -1 lower point, +1 upper
    int crossing;
  };

  T convergence_limit(const T* row, int order, const T* powers, T scale) const;
  int live_alias(int n_live, int arg_var, int side, T point) const;
  T terms_scale(const Event& e, const T* tape, int stride) const;
  events::RootResult<T> search(events::FinderKind kind, std::span<const T> g, T h, events::Direction direction,
                               T window);
  T cooldown_at(const T* row, int order, T s);
  T window_from_start(const T* row, int order) const;
  void add_candidate(T s, int source, int side, events::Direction crossing);

  EventOptions<T> options_;
  events::RootOptions<T> root_options_;
  bool gstop_ = true;
  int n_vars_ = 0;
  discontinuity::Layer<T> layer_;
  discontinuity::State<T> state_;  // regions, branches, segments, tables, log, counts, Zeno run
  std::vector<Event> events_;
  // Per switch: the argument at the last event, and its rounding level.
  std::vector<T> ref_, ref_tol_;
  // Per switch: the first switch on the same argument row (itself if none),
  // and its sum_k |x_k| H^k in the current step (-1: not computed).
  std::vector<int> same_arg_;
  std::vector<T> tails_;
  std::vector<discontinuity::Firing> firing_;  // fire()'s list

  std::vector<T> g_;        // a function's coefficients, order + 1
  std::vector<T> shifted_;  // the same re-centred
  std::vector<T> powers_;   // |h|^k of the current step
  std::vector<Candidate> candidates_;
  std::vector<Live> live_;  // functions the fast test did not exclude
  T tolerance_ = math::epsilon<T>();
  int n_candidates_ = 0;
  T cut_ = T(0);

  bool fresh_ = true;
  bool check_jumps_ = false;
};

extern template class EventEngine<double>;
extern template class EventEngine<long double>;
#ifdef TAYLORC_HAS_FLOAT128
extern template class EventEngine<__float128>;
#endif

}  // namespace taylorc
