// Model events' actions, shared by every integrator that fires them
// (EventEngine for TaylorIntegrator, RkfIntegrator, OdeintIntegrator): the
// checks of a KernelInfo's events, the actions of one event, and the names
// of log entries. (The outcome string of a run: event_outcome,
// runtime/integrator/taylor_options.hpp.)
//
// An event's actions run in their listed order; the values of its
// assignments (and of every other event firing at the same point) all come
// from one Kernel::action_values call at the event state, made before any
// action is applied.
#pragma once

#include <stdexcept>
#include <string>

#include "runtime/events/event_options.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc {

inline bool event_stops(const EventInfo& e) {
  for (const ActionInfo& a : e.actions)
    if (a.kind == ActionInfo::Kind::Stop) return true;
  return false;
}

inline bool event_assigns(const EventInfo& e) {
  for (const ActionInfo& a : e.actions)
    if (a.kind == ActionInfo::Kind::AssignState || a.kind == ActionInfo::Kind::AssignMode) return true;
  return false;
}

// Throws std::invalid_argument ("<who>: event 'NAME': ...") unless every
// event's row, assignment targets and value indices are in range.
inline void check_event_actions(const KernelInfo& info, const char* who) {
  for (const EventInfo& e : info.events) {
    const auto require = [&](bool ok, const char* what) {
      if (!ok) throw std::invalid_argument(std::string(who) + ": event '" + e.name + "': " + what);
    };
    require(e.var >= 0 && e.var < info.n_vars, "row out of range");
    for (const ActionInfo& a : e.actions) {
      if (a.kind == ActionInfo::Kind::AssignState) {
        require(a.target >= 0 && a.target < info.n_states, "state out of range");
      } else if (a.kind == ActionInfo::Kind::AssignMode) {
        require(a.target >= 0 && a.target < static_cast<int>(info.mode_names.size()), "mode out of range");
      } else {
        continue;
      }
      require(a.value >= 0 && a.value < info.n_action_values, "value out of range");
    }
  }
}

// Applies e's actions in order: STATE = v into x (and zeroes its low part
// x_lo of a compensated state, if given), MODE = v into modes, with v from
// `values` (Kernel::action_values' output); record and stop change nothing.
// Returns whether e stops the integration; *moved (if given) becomes true
// when an assignment changed a state's or a mode's value.
template <class T>
bool apply_event_actions(const EventInfo& e, const T* values, T* x, T* x_lo, T* modes, bool* moved = nullptr) {
  bool stops = false, changed = false;
  for (const ActionInfo& a : e.actions) {
    switch (a.kind) {
      case ActionInfo::Kind::Stop: stops = true; break;
      case ActionInfo::Kind::Record: break;
      case ActionInfo::Kind::AssignState:
        changed = changed || !(x[a.target] == values[a.value]);
        x[a.target] = values[a.value];
        if (x_lo) x_lo[a.target] = T(0);
        break;
      case ActionInfo::Kind::AssignMode:
        changed = changed || !(modes[a.target] == values[a.value]);
        modes[a.target] = values[a.value];
        break;
    }
  }
  if (moved && changed) *moved = true;
  return stops;
}

// A log entry's name: the event's, the table's, or "piecewise <i>".
template <class T>
std::string event_record_name(const KernelInfo& info, const EventRecord<T>& r) {
  switch (r.kind) {
    case EventKind::user: return info.events.at(static_cast<std::size_t>(r.index)).name;
    case EventKind::table: return info.tables.at(static_cast<std::size_t>(r.index)).name;
    case EventKind::piecewise: return "piecewise " + std::to_string(r.index);
  }
  return "?";
}

}  // namespace taylorc
