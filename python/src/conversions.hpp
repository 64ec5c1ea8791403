// Python values <-> the runtime's inputs: parameters and states by name,
// tables from NumPy arrays, NumPy arrays from Eigen vectors and matrices.
// Bad values throw std::invalid_argument (ValueError in Python) naming what
// was wrong and what the model has.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "runtime/integrator/taylor_options.hpp"
#include "runtime/kernel/kernel.hpp"
#include "runtime/tables/table.hpp"

namespace taylorc::python {

namespace py = pybind11;

// The kernel's defaults with `params` ({"name": value or sequence for
// arrays}, or None) applied, flattened as the kernel takes them.
std::vector<double> params_from(const KernelInfo& info, const py::object& params);

// `state`: None (x0 as given), a dict of states by name (the others from
// x0) or a sequence of n_states numbers.
Vector<double> state_from(const KernelInfo& info, const py::object& state, Vector<double> x0);

// `modes`: None (the defaults) or a dict by name.
std::vector<double> modes_from(const KernelInfo& info, const py::object& modes);

// One table, named `name` in messages: ("spline" | "pchip" | "linear", x, y)
// or ("coeffs", knots, c) with c of shape (segments, 4).
tables::Table table_from(const std::string& name, const py::handle& spec);

// A copy of a vector as a 1-D array, of a row-major matrix as a 2-D array.
py::array_t<double> to_array(const Vector<double>& v);
py::array_t<double> to_array(const StateMatrix<double>& m);

// A 1-D array of doubles from any sequence of numbers (throws if not 1-D).
Eigen::VectorXd to_vector(const py::handle& values, const std::string& what);

}  // namespace taylorc::python
