// Options and records of the event engine (event_engine.hpp): what the
// integrator's users set and what they get back.
#pragma once

#include <cstdint>

#include "runtime/events/root_types.hpp"

namespace taylorc {

// What produced a log entry: a model event, or an automatic G-stop at a
// piecewise breakpoint or a table knot.
enum class EventKind { user, piecewise, table };

inline const char* to_string(EventKind kind) {
  switch (kind) {
    case EventKind::user: return "event";
    case EventKind::piecewise: return "piecewise";
    case EventKind::table: return "table";
  }
  return "?";
}

template <class T>
struct EventOptions {
  // G-stop at piecewise breakpoints and table knots. false: each step
  // chooses the branches and segments from the state at its start and holds
  // them over the step, crossings inside it are ignored (for comparison).
  bool gstop = true;
  // Finder for events without `using`; with force_finder, for every event.
  events::FinderKind default_finder = events::FinderKind::polynomial;
  bool force_finder = false;
  // Finder of the breakpoint and knot functions.
  events::FinderKind gstop_finder = events::FinderKind::polynomial;
  // Shorten a step over which a function near a root (one the fast
  // exclusion test does not rule out) has a polynomial less accurate than
  // the integrator's tolerance in its own units: its last two coefficients
  // bound the step as Eq. 25 does for the states. The units: the larger of
  // |g|, its change over the step and its terms (a switch's argument x, not
  // x - b; an event's q_c, not q_c - 5.3e5: EventInfo::scale_vars), the
  // scale to which the states determine g. A switching function can
  // converge more slowly than the states (HORUS: Mach through the elliptic
  // US76 layer); without this its polynomial gives false or missed roots.
  bool control_functions = true;
  // Kernels with sensitivities (compiler/sensitivity): apply their jump at
  // every switch and event (runtime/discontinuity/saltation.hpp). false
  // only to show what a variational system without it gets wrong.
  bool sensitivity_jumps = true;
  // Iteration bound of the paper's finders (ratio, Muller, Newton).
  int max_iterations = 100;

  // Cooldown after an event fires, as a multiple of the time over which
  // the event function changes by its rounding error (see event_engine.hpp).
  T cooldown_factor = T(10);

  // Events (user events and G-stops) per propagate call; 0: unlimited.
  // Reaching it ends the call with IntegratorStatus::TooManyEvents.
  std::int64_t max_events = 0;
  // Zeno guard: this many consecutive event steps, each shorter than
  // zeno_step, end the call with IntegratorStatus::Zeno. 0: off.
  int zeno_steps = 100;
  // 0: automatic, 1024 eps max(1, |t|).
  T zeno_step = T(0);

  // Keep the event log (event_log()); the G-stop counts are kept anyway.
  bool log = true;
};

// One entry of the event log.
template <class T>
struct EventRecord {
  T t = T(0);
  EventKind kind = EventKind::user;
  int index = -1;  // the event, piecewise definition or table
  // +1: g went up through zero as t increased, -1: down; 0: a G-stop entry
  // for an argument that jumped across points (an event's assignment).
  int crossing = 0;
  // G-stops: the branch (piecewise) or segment (table, -1 below the first
  // knot, n above the last) before and after the switch; the crossed
  // breakpoint or knot is the one between them.
  int from = -1;
  int to = -1;
};

}  // namespace taylorc
