// The kernel ABI shared by every executor of a decomposition (interpreter,
// generated C++, LLVM JIT) and consumed by every integrator.
//
// A kernel fills a "tape": one row of Taylor coefficients per variable,
// variable-major, row stride order + 1:
//
//     tape[v * (order + 1) + k] = (u_v)_k      (normalised: u^(k)(t) / k!)
//
// Rows 0 .. n_states-1 are the states; the caller writes their order-0
// coefficients (the current state) before the call and the kernel fills
// the rest. Outputs and event functions are rows too (see KernelInfo).
// What a kernel promises are the rows of the states, their derivatives, the
// outputs, the event functions (with their terms, EventInfo::scale_vars)
// and the arguments of piecewise definitions and tables: a caller reads
// only those. The other rows are the kernel's
// scratch (the interpreter and the JIT write them; the generated
// straight-line C++ keeps most of them in locals and leaves them unwritten).
// Order 0 is the plain right-hand side: afterwards the derivative of state i
// is tape[der_var[i] * 1 + 0].
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/events/root_types.hpp"
#include "runtime/kernel/sensitivity_info.hpp"

namespace taylorc {

// Per-step inputs that are constant over a step: time, runtime parameters,
// discrete modes, the active segment of each table and branch of each
// piecewise definition (the integrator switches them at G-stops).
template <class T>
struct StepInputs {
  T t = T(0);
  const T* params = nullptr;               // flattened runtime parameters
  const T* modes = nullptr;                // one value per mode
  const T* table_segments = nullptr;       // per table: x_i, c0, c1, c2, c3 of the active segment
  const std::int32_t* branches = nullptr;  // per piecewise definition: the active branch
  // Non-zero: the kernel may leave the rows at and after
  // KernelInfo::n_step_vars (those only outputs need) unfilled. Integrators
  // set it; callers that read outputs leave it 0.
  std::int32_t skip_outputs = 0;
};

inline constexpr int kTableSegmentStride = 5;  // x_i, c0, c1, c2, c3

struct ParamInfo {
  std::string name;
  int offset = 0;
  int size = 1;
  bool is_array = false;
};

// A piecewise definition: branch j holds for breakpoints[j-1] <= arg <
// breakpoints[j]; its argument is tape row `arg_var`. Crossing a breakpoint
// is a G-stop.
struct PiecewiseInfo {
  int arg_var = -1;
  std::vector<double> breakpoints;
};

// A runtime table; its argument is tape row `arg_var` (every use of a table
// has the same argument). Crossing a knot is a G-stop.
struct TableInfo {
  std::string name;
  int arg_var = -1;
};

struct ActionInfo {
  enum class Kind { Stop, Record, AssignState, AssignMode };
  Kind kind = Kind::Record;
  int target = -1;  // state or mode index of an assignment
  int value = -1;   // assignment: index into Kernel::action_values' output
};

// A model event: g is tape row `var`; actions run in the listed order, the
// assigned values all computed from the state at the event before any is
// applied.
struct EventInfo {
  std::string name;
  int var = -1;
  events::Direction direction = events::Direction::any;
  bool has_finder = false;  // `using ...` given; else the runtime's default
  events::FinderKind finder = events::FinderKind::polynomial;
  std::vector<ActionInfo> actions;
  // The rows of g's terms when g is a sum or difference (g = a - b, a - c
  // with c constant over a step): their size, not |g|, is the scale to which
  // the states determine g (a limit q_c - 5.3e5 near its root is as accurate
  // as q_c, not as its distance to the limit). Empty: g's own row.
  std::vector<int> scale_vars;
};

// Everything a runtime needs to know about a kernel, independent of how the
// kernel was produced.
struct KernelInfo {
  std::string model_name;
  int n_states = 0;
  int n_vars = 0;       // rows of the tape
  int n_step_vars = 0;  // rows [0, n_step_vars) are all a step needs (see StepInputs::skip_outputs)
  std::vector<std::string> state_names;
  std::vector<int> der_var;  // tape row of each state's derivative
  std::vector<std::string> output_names;
  std::vector<int> output_var;  // tape row of each output
  std::vector<ParamInfo> params;
  int n_params = 0;
  std::vector<double> default_params;  // flattened
  std::vector<std::string> mode_names;
  std::vector<double> default_modes;
  std::vector<std::string> table_names;
  int n_piecewise = 0;
  std::vector<PiecewiseInfo> piecewise;
  std::vector<TableInfo> tables;
  std::vector<EventInfo> events;
  int n_action_values = 0;      // outputs of action_values()
  SensitivityInfo sensitivity;  // empty unless the model was augmented (compiler/sensitivity)
};

template <class T>
class Kernel {
 public:
  virtual ~Kernel() = default;
  virtual const KernelInfo& info() const = 0;

  // Fills the tape up to `order` (see the file comment). Thread-safe: a kernel
  // keeps no mutable state, the tape is the caller's.
  virtual void jet(T* tape, int order, const StepInputs<T>& in) const = 0;

  // Initial state from the parameters (the `state x = expr` declarations).
  virtual void initial_state(const T* params, T* x) const = 0;

  // The right-hand sides of the events' assignments at state x (order 0):
  // out[ActionInfo::value] for each assignment, info().n_action_values in all.
  virtual void action_values(const T* /*x*/, const StepInputs<T>& /*in*/, T* /*out*/) const {
    if (info().n_action_values > 0) throw std::logic_error("this kernel does not evaluate event actions");
  }
};

}  // namespace taylorc
