// Stage modes: the modes that hold at each stage of a Runge-Kutta step
// without G-stop, for the Runge-Kutta integrators that step over a mode
// change (RkfIntegrator with gstop = false, OdeintIntegrator; their option
// stage_modes). An event whose actions only assign modes (a bank reversal:
// no `stop`, no STATE = v) then applies its assignments at every stage whose
// state has crossed its root, as guidance logic evaluated inside a
// right-hand side does; the integrator still fires the event at the end of
// the step that crossed (logged there), which sets the modes the next step
// starts from.
//
// Per stage (eval): one KernelRhs::eval_selected call with the modes of the
// previous stage; each of these events whose function (its tape row from
// that call) has crossed -- the integrator's own test against the event's
// sign at the step start, so a stage and the step end agree -- assigns its
// modes, the values from one Kernel::action_values call at the stage's
// (t, x) with the step's modes (in event order, the later event winning);
// the other modes are the step's. A second call when these modes differ
// from those of the first: at most two kernel calls per stage, one on
// almost every stage of a step.
//
//     StageModes<T> sm(info, enabled);           // the events, once
//     sm.begin_step(rhs);                        // at every step start
//     sm.begin_attempt();                        // at every try of a step
//     sm.eval(rhs, t, x, f, 0, [&](int j, T g) { return crossing(j, g); });
//     sm.crossed_in_attempt(j);                  // a stage of the try crossed
//     sm.restore(rhs);                           // the step's modes back
//
// The record of the crossings a stage saw (crossed_in_attempt) is what both
// integrators latch: a mode-only event whose root a stage crossed fires with
// the step even when the step end is back on its side (a sliding surface).
//
// The modes live in the KernelRhs (modes_data()): between begin_step and
// restore they are the last stage's. No allocation after construction.
#pragma once

#include <cstddef>
#include <vector>

#include "runtime/kernel/kernel.hpp"
#include "runtime/rk/kernel_rhs.hpp"

namespace taylorc::rk {

template <class T>
class StageModes {
 public:
  StageModes() = default;
  // The events of `info` that assign modes per stage (applies_to), none
  // unless `enabled`.
  StageModes(const KernelInfo& info, bool enabled) : info_(&info) {
    for (std::size_t j = 0; enabled && j < info.events.size(); ++j)
      if (applies_to(info.events[j])) events_.push_back(static_cast<int>(j));
    crossed_.assign(info.events.size(), 0);
    latch_.assign(info.events.size(), 0);
    values_.assign(static_cast<std::size_t>(info.n_action_values), T(0));
    const int n_modes = static_cast<int>(info.mode_names.size());
    base_ = Vector<T>::Zero(n_modes);
    desired_ = Vector<T>::Zero(n_modes);
    called_ = Vector<T>::Zero(n_modes);
  }

  // An event whose actions only assign modes (and record): at least one
  // MODE = v, no STATE = v, no stop.
  static bool applies_to(const EventInfo& e) {
    bool any_mode = false;
    for (const ActionInfo& a : e.actions) {
      if (a.kind == ActionInfo::Kind::AssignState || a.kind == ActionInfo::Kind::Stop) return false;
      if (a.kind == ActionInfo::Kind::AssignMode) any_mode = true;
    }
    return any_mode;
  }

  bool active() const { return !events_.empty(); }
  // Their indices in KernelInfo::events, in order.
  const std::vector<int>& events() const { return events_; }

  // At a step start: rhs's modes are the step's.
  void begin_step(const KernelRhs<T>& rhs) {
    for (Eigen::Index m = 0; m < base_.size(); ++m) base_[m] = rhs.modes()[m];
  }

  // At the start of every try of a step (and wherever the record of the
  // stages' crossings is void): no crossing seen.
  void begin_attempt() {
    for (int& c : latch_) c = 0;
  }
  // The crossing (its direction, nonzero) a stage of the current try saw
  // for event j (a kernel event index), 0 if none (or forgotten since).
  int crossed_in_attempt(int j) const { return latch_[static_cast<std::size_t>(j)]; }
  // Event j's record dropped (the step end decided it does not fire).
  void forget_crossing(int j) { latch_[static_cast<std::size_t>(j)] = 0; }
  // At the start of the step after event j fired on a stage's crossing
  // (the end still on the side before its root): whether its sign stays
  // `sign_after`, the side after the root. Only while its function, with
  // the new modes, moves towards that side (`motion`): reaching it is then
  // not a second crossing. Moving away, the side it is on holds, else an
  // `any` event would fire again at the next step end.
  bool keeps_sign_after(int j, int motion, int sign_after) const {
    return crossed_in_attempt(j) != 0 && motion == sign_after;
  }

  // f(t, x) (order 0 or 1, as KernelRhs::eval_selected) with the modes
  // that hold at x: crossing(j, g) is event j's crossing (nonzero: its
  // direction) from the step start to its function's value g here; a
  // nonzero one is recorded for the try (crossed_in_attempt).
  template <class Crossing>
  void eval(KernelRhs<T>& rhs, T t, const T* x, T* f, int order, Crossing&& crossing) {
    rhs.eval_selected(t, x, f, order);
    if (events_.empty()) return;
    const Eigen::Index nm = base_.size();
    T* modes = rhs.modes_data();
    for (Eigen::Index m = 0; m < nm; ++m) called_[m] = modes[m];
    bool any = false;
    for (int j : events_) {
      const int dir = crossing(j, rhs.value(info_->events[static_cast<std::size_t>(j)].var));
      const bool c = dir != 0;
      crossed_[static_cast<std::size_t>(j)] = c ? 1 : 0;
      if (c) latch_[static_cast<std::size_t>(j)] = dir;
      any = any || c;
    }
    for (Eigen::Index m = 0; m < nm; ++m) desired_[m] = base_[m];
    if (any) {
      // Assignment values from this stage's state with the step's modes.
      for (Eigen::Index m = 0; m < nm; ++m) modes[m] = base_[m];
      rhs.kernel().action_values(x, rhs.inputs(t), values_.data());
      for (int j : events_) {
        if (!crossed_[static_cast<std::size_t>(j)]) continue;
        for (const ActionInfo& a : info_->events[static_cast<std::size_t>(j)].actions)
          if (a.kind == ActionInfo::Kind::AssignMode) desired_[a.target] = values_[static_cast<std::size_t>(a.value)];
      }
    }
    // The call above used the modes it found (the previous stage's): redo
    // it unless they were these.
    bool same = true;
    for (Eigen::Index m = 0; m < nm; ++m) same = same && called_[m] == desired_[m];
    for (Eigen::Index m = 0; m < nm; ++m) modes[m] = desired_[m];
    if (!same) rhs.eval_selected(t, x, f, order);
  }

  // The step's modes back into rhs (at the step end, before the events
  // fire). Returns whether the last evaluation used other modes (then its
  // f is not the one of the step's modes).
  bool restore(KernelRhs<T>& rhs) const {
    if (events_.empty()) return false;
    T* modes = rhs.modes_data();
    bool changed = false;
    for (Eigen::Index m = 0; m < base_.size(); ++m) {
      changed = changed || modes[m] != base_[m];
      modes[m] = base_[m];
    }
    return changed;
  }

 private:
  const KernelInfo* info_ = nullptr;
  std::vector<int> events_;
  std::vector<char> crossed_;  // per event of the kernel, at the current stage
  std::vector<int> latch_;     // per event: the crossing a stage of the try saw
  std::vector<T> values_;      // Kernel::action_values' output
  Vector<T> base_;             // the step's modes
  Vector<T> desired_;          // the current stage's
  Vector<T> called_;           // those of the stage's first kernel call
};

}  // namespace taylorc::rk
