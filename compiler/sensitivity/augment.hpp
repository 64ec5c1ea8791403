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

// One w_j: a state's initial value, or one element of the parameter vector.
struct Wrt {
  std::string name;  // as reported: "x", "mu", "w[1]"
  bool is_state = false;
  int index = 0;  // state index, or flattened parameter index
};

// "x, y,mu" -> {"x", "y", "mu"} (empty items are an error).
std::vector<std::string> split_list(const std::string& list);

// Resolves names: a state (its initial value), a scalar param, an array
// element w[i], or a whole array (each element). Throws RequestError.
std::vector<Wrt> resolve(const model::Model& m, const std::vector<std::string>& names);

// The augmented model (m itself when names is empty). S_ij is named
// "d(x_i)/d(w_j)". Throws RequestError for a bad name, CompileError where
// a construct has no derivative.
model::Model augment(const model::Model& m, const std::vector<std::string>& names);

}  // namespace taylorc::sensitivity
