// The augmented model of first-order sensitivities: the model's states x
// and, for each requested w_j (a state's initial value or a parameter),
// S_ij = dx_i/dw_j with S' = f_x S + f_w, plus what the runtime needs for
// the jump at switches and events (runtime/kernel/sensitivity_info.hpp).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "compiler/model/model.hpp"

namespace taylorc::sensitivity {

// A bad request (unknown name, a const, a mode, a repeat): a one-line message.
class RequestError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// One w_j: a state's initial value, one element of the parameter vector,
// or the value y_k at knot k of a runtime table ("T[k]", knots in
// increasing order): the derivative dT(u)/dy_k is then a table of its own,
// T_y = knot_table_name(T, k), on the same knots and argument, whose data
// the caller supplies with T's (runtime/tables knot_derivative_table).
struct Wrt {
  std::string name;  // as reported: "x", "mu", "w[1]", "T[2]"
  bool is_state = false;
  int index = 0;   // state index, or flattened parameter index
  int table = -1;  // a table's knot value: the table, and index is the knot
};

// The knot-value table of T's knot k: "d(T)/d(T[k])".
std::string knot_table_name(const std::string& table, int knot);

// "x, y,mu" -> {"x", "y", "mu"} (empty items are an error).
std::vector<std::string> split_list(const std::string& list);

// Resolves names: a state (its initial value), a scalar param, an array
// element w[i], a whole array (each element), or a table's knot value T[k]
// (the knot count is run-time data: k is checked when T_y's data is set).
// Throws RequestError.
std::vector<Wrt> resolve(const model::Model& m, const std::vector<std::string>& names);

// The augmented model (m itself when names is empty). S_ij is named
// "d(x_i)/d(w_j)". Throws RequestError for a bad name, CompileError where
// a construct has no derivative.
model::Model augment(const model::Model& m, const std::vector<std::string>& names);
// The same, plus for each output o named in `outputs` the outputs
// "d(o)/d(w_j)" = D_j o = o_x S_j + o_{w_j} after every other output (for
// the gradient of a function of the outputs at a time or at the end; the
// envelope theorem for a maximum over time). Throws RequestError for an
// unknown output.
model::Model augment(const model::Model& m, const std::vector<std::string>& names,
                     const std::vector<std::string>& outputs);

}  // namespace taylorc::sensitivity
