// A HORUS flight with the exact derivatives of what the optimiser needs
// (optimize.hpp) with respect to the 12 control nodes (alpha_1..6,
// |sigma|_1..6, entry first, per degree): the final state, time, altitude,
// Mach number and distance to the target, and the maxima of q_c, n_g,
// q_bar over the flight.
//
// The nodes are not model parameters: the application builds pchip tables
// alpha_profile(E), sigma_profile(E) through them. The kernel is HORUS
// augmented (compiler/sensitivity) with respect to the tables' knot values
// "alpha_profile[k]", "sigma_profile[k]" (node_wrt()), so that every
// derivative dT(E)/dy_k is a table on the same knots whose data the flight
// supplies (tables::knot_derivative_table, Simulator::start), and with the
// outputs' derivatives (gradient_outputs()). A maximum over the flight
// differentiates by the envelope theorem: at an interior maximum t* (dq/dt
// = 0) d(max q)/dw = D_w q(t*) = q_x S(t*) + q_w, evaluated from the step's
// dense output at t*; at the start or the end the same at that point (at
// the end S is the total derivative, the stop's jump included); at a kink
// on a switch at tau, D_w q plus the one-sided slope times dtau/dw. The
// same for every local peak (FlightGradient::peaks).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "apps/reentry/flight.hpp"
#include "apps/reentry/kernels.hpp"

namespace taylorc::reentry {

inline constexpr int kNodes = 12;
using NodeGradient = std::array<double, kNodes>;

// The knot values, in node order (entry first; ascending knot k = 5 - node).
std::vector<std::string> node_wrt();
// The outputs whose derivatives the gradient flight reads.
std::vector<std::string> gradient_outputs();

// A local maximum of q_c, n_g or q_bar over the flight (an interior
// critical point, a kink on a switch, the start or the end) and its
// gradient.
struct Peak {
  double value = 0, t = 0;
  NodeGradient grad{};
};

struct FlightGradient {
  FlightResult flight;                // as Simulator::fly reports it (of the augmented flight)
  std::array<NodeGradient, 7> state;  // r, tau, delta, V, gamma, chi, Q at the end
  NodeGradient t{}, H{}, mach{}, d{};
  std::array<NodeGradient, 3> maxima;  // q_c, n_g, q_bar
  // Every local maximum of q_c, n_g, q_bar, largest first (the first is the
  // maximum above): constraints on each peak, not only on the largest,
  // keep a gradient method's linearisation right where two peaks are
  // active (optimize.cpp).
  std::array<std::vector<Peak>, 3> peaks;
};

class GradientSimulator {
 public:
  // `augmented`: a spherical HORUS kernel (horus.ode or horus_wind.ode)
  // augmented with node_wrt() and gradient_outputs() (KernelRequest::wrt,
  // wrt_outputs). Throws std::invalid_argument otherwise.
  explicit GradientSimulator(std::shared_ptr<const Kernel<double>> augmented);
  const Simulator& simulator() const { return sim_; }
  // The Taylor flight (spec.integrator must be tsi) and its derivatives.
  FlightGradient fly(const FlightSpec& spec) const;

 private:
  Simulator sim_;
  std::array<int, 6> o_value_{};  // outputs q_c, n_g, q_bar, H, Mach, d
  std::array<int, 6> o_grad_{};   // their first derivative output d(o)/d(w_0)
};

// Sets a KernelRequest's wrt lists for GradientSimulator.
void request_gradients(KernelRequest& req);

}  // namespace taylorc::reentry
