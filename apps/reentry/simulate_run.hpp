// One `reentry simulate` flight from its options: the wind, the kernel, the
// profile, the flight and what the report echoes. Shared by the command
// (cmd_simulate.cpp: JSON, text, CSV) and the Python module
// (taylorc.reentry.simulate, python/src/reentry_module.cpp), so both fly and
// report exactly the same.
#pragma once

#include <optional>
#include <string>

#include "apps/reentry/commands.hpp"
#include "apps/reentry/flight.hpp"
#include "apps/reentry/kernels.hpp"
#include "apps/reentry/report.hpp"

namespace taylorc::reentry {

// The flight's options, as the command line spells them.
struct SimulateRequest {
  WindChoice wind;
  std::string profile = "reference";  // reference | model
  std::string alpha, sigma;           // "a1,..,a6" (degrees) replacing the profile's; empty: keep
  double tol = 1e-10;
  int order = 0;                // Taylor order, 0: automatic
  std::string backend = "jit";  // cpp | jit | interp
  std::string integrator = "tsi";
  bool cartesian = false;
  std::string models_dir;  // empty: default_models_dir()
  std::string jit_shape = "auto";
  double t_max = 1e4;
  double samples_dt = 0.0;  // > 0: trajectory samples every samples_dt seconds
};

struct SimulateRun {
  LoadedKernel kernel;
  std::optional<WindSamples> wind;
  FlightResult result;
  RunContext context;  // for json_report / text_summary
  double flight_ms = 0.0;
};

// Checks everything it can before the (possibly slow) kernel; throws
// std::invalid_argument / std::runtime_error / taylorc::CompileError with a
// one-line message (the command's "reentry: error: ...").
SimulateRun run_simulate(const SimulateRequest& request);

}  // namespace taylorc::reentry
