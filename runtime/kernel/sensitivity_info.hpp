// The layout of a kernel's first-order sensitivities (compiler/sensitivity
// derives them): what the runtime needs to apply the jump (saltation) at a
// switch or an event, and to report S = dx/dw.
#pragma once

#include <string>
#include <vector>

namespace taylorc {

// A reset x_i = h(x) of a model event: the derivative of h along the flow
// before the event (h_x f + h_t) is output `hdot_output`.
struct SensitivityReset {
  int state = -1;
  int hdot_output = -1;
};

struct SensitivityInfo {
  int n_base = 0;                // states [0, n_base) are the model's own
  std::vector<std::string> wrt;  // S(i, j) = dx_i/dw_j is state n_base + i * wrt.size() + j
  // Outputs [first_output, ...) are the jump's inputs, per switching
  // function (piecewise arguments, then table arguments, then event
  // functions): wrt.size() rows D_j g = g_x S_j + g_{w_j}, then gdot = g_x f + g_t.
  int first_output = -1;
  std::vector<std::vector<SensitivityReset>> resets;  // per model event: its state resets

  bool active() const { return !wrt.empty(); }
  int n_wrt() const { return static_cast<int>(wrt.size()); }
  int state(int i, int j) const { return n_base + i * n_wrt() + j; }
  // The first jump output of switching function fn (switches, then events).
  int jump_output(int fn) const { return first_output + fn * (n_wrt() + 1); }
};

}  // namespace taylorc
