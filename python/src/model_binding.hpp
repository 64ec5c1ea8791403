// taylorc.Model: a checked model and its kernels (the interpreter, built
// when the model is loaded; JIT kernels compiled on demand per order and
// kept), and the taylorc.Integrator over one of them.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <pybind11/pybind11.h>

#include "compiler/model/model.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc::python {

namespace py = pybind11;

class PyModel {
 public:
  PyModel(model::Model m, std::string source);

  const KernelInfo& info() const { return interpreter_->info(); }
  const std::string& source() const { return source_; }
  // "jit" (compiled for calls at `order`, cached) or "interp".
  std::shared_ptr<const Kernel<double>> kernel(const std::string& backend, int order) const;

 private:
  std::shared_ptr<const model::Model> model_;
  std::string source_;  // the file, or "<string>"
  std::shared_ptr<const Kernel<double>> interpreter_;
  mutable std::mutex mutex_;
  mutable std::map<int, std::shared_ptr<const Kernel<double>>> jit_;
};

void bind_model(py::module_& m);
void bind_integrator(py::module_& m);
void bind_reentry(py::module_& m);

}  // namespace taylorc::python
