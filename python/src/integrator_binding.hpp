// taylorc.Integrator: TaylorIntegrator<double> over a model's kernel, with
// NumPy in and out. Integration runs without the GIL, in chunks of steps
// between which pending signals are checked (Ctrl-C raises
// KeyboardInterrupt); chunking does not change a single step.
#pragma once

#include <cstdint>
#include <memory>

#include <pybind11/pybind11.h>

#include "python/src/model_binding.hpp"
#include "runtime/integrator/taylor_integrator.hpp"

namespace taylorc::python {

struct IntegratorArgs {
  double tol = 1e-15;
  int order = 0;
  py::object params = py::none(), state = py::none(), modes = py::none(), tables = py::none();
  std::string backend = "jit";
  double t0 = 0.0;
  std::string controller = "jorba-zou";
  std::int64_t max_steps = 10'000'000;
  bool gstop = true;
};

class PyIntegrator {
 public:
  PyIntegrator(const PyModel& model, const IntegratorArgs& args);

  TaylorIntegrator<double>& ti() { return *ti_; }
  const TaylorIntegrator<double>& ti() const { return *ti_; }
  const Kernel<double>& kernel() const { return *kernel_; }
  std::int64_t max_steps() const { return max_steps_; }

 private:
  std::shared_ptr<const Kernel<double>> kernel_;  // outlives ti_
  std::unique_ptr<TaylorIntegrator<double>> ti_;
  std::int64_t max_steps_;
};

std::unique_ptr<PyIntegrator> make_integrator(const PyModel& model, const IntegratorArgs& args);

}  // namespace taylorc::python
