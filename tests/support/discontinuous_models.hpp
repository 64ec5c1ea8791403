// Small discontinuous models with closed-form solutions, shared by the
// G-stop tests (tests/gstop, Taylor integrator) and the Runge-Kutta tests
// (tests/rk): the same problems, each integrator against the same exact
// answer. Models come from source text through the interpreter.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "runtime/tables/table_builders.hpp"

namespace taylorc::testing {

template <class T = double>
std::unique_ptr<Kernel<T>> kernel_from(const std::string& source) {
  return make_interpreter<T>(load_model_string(source, "test.ode"));
}

// A bouncing ball without drag: h(0) = 10, v(0) = 0, h'' = -g, v -> -c v at
// h = 0; apexes recorded.
inline const char* kFreeBall = R"(model ball
param g = 9.81
param c = 0.9
state h = 10
state v = 0
der h = v
der v = -g
event bounce: h down -> v = -c * v
event apex: v down -> record
)";

// First impact t1 = sqrt(2 h0 / g) with speed g t1; after impact n the speed
// is c^n g t1, so the flight to the next impact lasts 2 c^n t1 and its apex
// is half-way:
//   impact_1 = t1,  impact_{n+1} = impact_n + 2 c^n t1,
//   apex_0 = 0 (the start: v = 0 going down),  apex_n = impact_n + c^n t1.
struct BallTimes {
  std::vector<double> impacts, apexes;  // n impacts, n + 1 apexes
};
inline BallTimes ball_times(double h0, double g, double c, int n) {
  const long double t1 = std::sqrt(2.0L * h0 / g);
  BallTimes out;
  long double t = t1, cn = 1.0L;
  out.apexes.push_back(0.0);
  for (int i = 1; i <= n; ++i) {
    out.impacts.push_back(static_cast<double>(t));
    cn *= c;
    out.apexes.push_back(static_cast<double>(t + cn * t1));
    t += 2.0L * cn * t1;
  }
  return out;
}

// The G-stop issue's ball: piecewise drag coefficient, a wind table of h, a
// mode counting bounces, a terminal timeout; issue_ball_wind() is its table.
inline const char* kIssueBall = R"(model ball
param g = 9.81
param c = 0.9
state h = 10
state v = 0
mode phase = 0
table wind(h)
let k = piecewise(h) {
    < 2.0 : 0.1
    < 5.0 : 0.1 + 0.01 * (h - 2.0)
    else  : 0.13
}
der h = v
der v = -g - k * v + wind(h)
event bounce: h down -> v = -c * v, phase = phase + 1
event apex: v down -> record
event timeout: t - 30 up -> stop
)";
inline tables::Table issue_ball_wind() {
  Eigen::VectorXd x(5), y(5);
  x << 0.0, 1.0, 3.0, 6.0, 9.0;
  y << 0.0, 0.3, -0.2, 0.5, 0.1;
  return tables::natural_spline_table(x, y);
}

// Time argument: x' = 1 (t < 1), 2t (1 <= t < 2), -x (t >= 2), x(0) = 0:
// x = t, then t^2 (x(2) = 4), then 4 e^-(t-2).
inline const char* kTimeSwitch = R"(model time_switch
state x = 0
der x = piecewise(t) {
    < 1 : 1
    < 2 : 2 * t
    else : -x
}
)";
inline double time_switch_exact(double t) {
  if (t < 1) return t;
  if (t < 2) return t * t;
  return 4.0 * std::exp(-(t - 2.0));
}

// State argument, crossing downwards: x' = -1 (x < 0.5), -x (else),
// x(0) = 2: x = 2 e^-t down to 0.5 at t = ln 4, then 0.5 - (t - ln 4).
inline const char* kStateDown = R"(model state_down
state x = 2
der x = piecewise(x) {
    < 0.5 : -1
    else : -x
}
)";
inline double state_down_exact(double t) { return t < std::log(4.0) ? 2 * std::exp(-t) : 0.5 - (t - std::log(4.0)); }

}  // namespace taylorc::testing
