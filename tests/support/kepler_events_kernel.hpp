// Kepler (kepler_kernel.hpp) with events and switching points the orbit
// does not depend on, for the no-allocation tests of every integrator:
// `far` record events on r = |x| (row 7) and `y_up` on y (row 1); `piecewise`
// definitions of r with breakpoints 0.1, 1.0 + 0.05 i, 10 and, with `table`,
// a table of r the kernel does not read (the orbit is the same whatever
// their branches), so every kind of G-stop runs. With `modes`, also a mode
// m and an event `y_down: y down -> m = -m` whose value action_values
// computes without allocating (the interpreter's action_values allocates its
// own tape: that would be the kernel's allocation, not the integrator's);
// with `stop`, `x_down: x down -> stop`.
#pragma once

#include <string>

#include "runtime/kernel/kernel.hpp"
#include "tests/support/kepler_kernel.hpp"

namespace taylorc::testing {

struct KeplerEventsSpec {
  int far = 4;
  int piecewise = 3;
  bool table = true;
  bool modes = false;
  bool stop = false;
};

class KeplerEvents final : public Kernel<double> {
 public:
  explicit KeplerEvents(const KeplerEventsSpec& spec = {}) : info_(kepler_.info()) {
    const auto event = [](std::string name, int var, events::Direction d, std::vector<ActionInfo> actions) {
      return EventInfo{std::move(name), var, d, false, events::FinderKind::polynomial, std::move(actions), {}};
    };
    for (int i = 0; i < spec.far; ++i)
      info_.events.push_back(
          event("far" + std::to_string(i), 7, events::Direction::any, {{ActionInfo::Kind::Record, -1, -1}}));
    info_.events.push_back(event("y_up", 1, events::Direction::up, {{ActionInfo::Kind::Record, -1, -1}}));
    for (int i = 0; i < spec.piecewise; ++i) info_.piecewise.push_back({7, {0.1, 1.0 + 0.05 * i, 10.0}});
    info_.n_piecewise = spec.piecewise;
    if (spec.table) info_.tables.push_back({"w", 7});
    if (spec.modes) {
      info_.mode_names = {"m"};
      info_.default_modes = {1.0};
      info_.n_action_values = 1;
      info_.events.push_back(event("y_down", 1, events::Direction::down,
                                   {{ActionInfo::Kind::AssignMode, 0, 0}, {ActionInfo::Kind::Record, -1, -1}}));
    }
    if (spec.stop)
      info_.events.push_back(event("x_down", 0, events::Direction::down, {{ActionInfo::Kind::Stop, -1, -1}}));
  }
  const KernelInfo& info() const override { return info_; }
  void jet(double* tape, int order, const StepInputs<double>& in) const override { kepler_.jet(tape, order, in); }
  void initial_state(const double* p, double* x) const override { kepler_.initial_state(p, x); }
  void action_values(const double* /*x*/, const StepInputs<double>& in, double* out) const override {
    if (info_.n_action_values > 0) out[0] = -in.modes[0];
  }

 private:
  KeplerKernel<double> kepler_;
  KernelInfo info_;
};

}  // namespace taylorc::testing
