// The jump of the sensitivities S = dx/dw at a switch or an event (the
// saltation matrix), for kernels augmented by compiler/sensitivity.
//
// At a crossing of g(x, t, w) = 0 at time tau(w), with x+ = h(x-) (h = the
// identity for the states an event does not reset, and for switches):
//     dtau/dw_j = -(g_x S_j + g_{w_j}) / (g_x f- + g_t)
//     S+_j      = h_x S-_j + h_{w_j} + (h_x f- + h_t - f+) dtau/dw_j
// The kernel provides D_j g, gdot and hdot as outputs and h_x S + h_w as
// assignments to the S states (SensitivityInfo); f- and f+ come from two
// order-0 jets, before and after fire(). At a stopping event f+ = 0: S+ is
// then the total derivative of the final state, whose time depends on w.
// Several firings at one cut share the first one's tau.
#pragma once

#include <span>
#include <vector>

#include "runtime/kernel/kernel.hpp"

namespace taylorc::discontinuity {

template <class T>
struct JumpScratch {
  std::vector<T> tape;  // one order-0 jet
  std::vector<T> v;     // per model state: f- (or hdot for a reset state)
  std::vector<T> dtau;  // per w_j, of the last jump
  bool have_dtau = false;
  bool enabled = true;            // EventOptions::sensitivity_jumps
  std::vector<int> reset_events;  // of one firing (capacity: every event)
};

// Sizes the scratch (no allocation in the jumps).
template <class T>
void jump_init(const KernelInfo& info, JumpScratch<T>& s);

// Before fire(): f-, hdot and dtau at the state x (inputs `in`: the modes,
// branches and segments before the switches). `fn`: the defining function
// (switches first, then events, as SensitivityInfo::jump_output), `event`
// the model event it is (-1 for a switch), `resets`: whether the firings'
// events reset states.
template <class T>
void jump_before(const Kernel<T>& k, JumpScratch<T>& s, const T* x, const StepInputs<T>& in, int fn,
                 std::span<const int> reset_events);

// After fire(): adds (v - f+) dtau to S (x: the state after the actions,
// `in` the inputs after them; stopped: f+ = 0).
template <class T>
void jump_after(const Kernel<T>& k, JumpScratch<T>& s, T* x, const StepInputs<T>& in, bool stopped);

}  // namespace taylorc::discontinuity
