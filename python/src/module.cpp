// The extension module taylorc._taylorc (the package taylorc re-exports it,
// python/taylorc/__init__.py). Errors: taylorc.CompileError (a ValueError)
// with the model diagnostic (file:line:col, the line, a caret);
// std::invalid_argument -> ValueError, other std::exception -> RuntimeError.
#include <pybind11/pybind11.h>

#include "compiler/source/diagnostic.hpp"
#include "python/src/model_binding.hpp"

PYBIND11_MODULE(_taylorc, m) {
  namespace py = pybind11;
  m.doc() = "taylorc: Taylor-series integration of ODE models with G-stop (docs/python.md)";
  py::register_exception<taylorc::CompileError>(m, "CompileError", PyExc_ValueError);
  taylorc::python::bind_integrator(m);
  taylorc::python::bind_model(m);
  taylorc::python::bind_reentry(m);
}
