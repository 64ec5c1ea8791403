#include "python/src/conversions.hpp"

#include <stdexcept>

#include "runtime/tables/table_builders.hpp"

namespace taylorc::python {

namespace {

template <class Names>
std::string listing(const Names& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

std::vector<std::string> param_names(const KernelInfo& info) {
  std::vector<std::string> out;
  for (const auto& p : info.params) out.push_back(p.name);
  return out;
}

int index_of(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

Eigen::VectorXd to_vector(const py::handle& values, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!a || a.ndim() != 1) throw std::invalid_argument(what + ": expected a 1-D sequence of numbers");
  Eigen::VectorXd v(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) v[i] = a.at(i);
  return v;
}

std::vector<double> params_from(const KernelInfo& info, const py::object& params) {
  std::vector<double> out = info.default_params;
  if (params.is_none()) return out;
  for (const auto& [key, value] : py::cast<py::dict>(params)) {
    const std::string name = py::cast<std::string>(key);
    const ParamInfo* p = nullptr;
    for (const auto& q : info.params)
      if (q.name == name) p = &q;
    if (!p)
      throw std::invalid_argument("unknown parameter '" + name + "' (the model's: " + listing(param_names(info)) + ")");
    if (!p->is_array) {
      out[static_cast<std::size_t>(p->offset)] = py::cast<double>(value);
      continue;
    }
    const Eigen::VectorXd v = to_vector(value, "parameter " + name);
    if (v.size() != p->size)
      throw std::invalid_argument("parameter " + name + ": expected " + std::to_string(p->size) + " values, got " +
                                  std::to_string(v.size()));
    for (int i = 0; i < p->size; ++i) out[static_cast<std::size_t>(p->offset + i)] = v[i];
  }
  return out;
}

Vector<double> state_from(const KernelInfo& info, const py::object& state, Vector<double> x0) {
  if (state.is_none()) return x0;
  if (py::isinstance<py::dict>(state)) {
    for (const auto& [key, value] : py::cast<py::dict>(state)) {
      const std::string name = py::cast<std::string>(key);
      const int i = index_of(info.state_names, name);
      if (i < 0)
        throw std::invalid_argument("unknown state '" + name + "' (the model's: " + listing(info.state_names) + ")");
      x0[i] = py::cast<double>(value);
    }
    return x0;
  }
  const Eigen::VectorXd v = to_vector(state, "state");
  if (v.size() != info.n_states)
    throw std::invalid_argument("state: expected " + std::to_string(info.n_states) + " values (" +
                                listing(info.state_names) + "), got " + std::to_string(v.size()));
  return v;
}

std::vector<double> modes_from(const KernelInfo& info, const py::object& modes) {
  std::vector<double> out = info.default_modes;
  if (modes.is_none()) return out;
  for (const auto& [key, value] : py::cast<py::dict>(modes)) {
    const std::string name = py::cast<std::string>(key);
    const int i = index_of(info.mode_names, name);
    if (i < 0)
      throw std::invalid_argument("unknown mode '" + name + "' (the model's: " + listing(info.mode_names) + ")");
    out[static_cast<std::size_t>(i)] = py::cast<double>(value);
  }
  return out;
}

tables::Table table_from(const std::string& name, const py::handle& spec) {
  const std::string what = "table " + name;
  if (!py::isinstance<py::tuple>(spec) || py::len(spec) != 3)
    throw std::invalid_argument(what + ": expected (kind, x, y) with kind spline, pchip, linear or coeffs");
  const auto t = py::reinterpret_borrow<py::tuple>(spec);
  const std::string kind = py::cast<std::string>(t[0]);
  try {
    const Eigen::VectorXd x = to_vector(t[1], what + " x");
    if (kind == "coeffs") {
      const auto c = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(t[2]);
      if (!c || c.ndim() != 2 || c.shape(1) != 4)
        throw std::invalid_argument("coefficients: expected an array of shape (segments, 4)");
      tables::SegmentCoefficients coeffs(c.shape(0), 4);
      for (py::ssize_t i = 0; i < c.shape(0); ++i)
        for (py::ssize_t k = 0; k < 4; ++k) coeffs(i, k) = c.at(i, k);
      return tables::Table(x, coeffs);
    }
    const Eigen::VectorXd y = to_vector(t[2], what + " y");
    if (kind == "spline") return tables::natural_spline_table(x, y);
    if (kind == "pchip") return tables::pchip_table(x, y);
    if (kind == "linear") return tables::linear_table(x, y);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
  throw std::invalid_argument(what + ": unknown kind '" + kind + "' (spline, pchip, linear or coeffs)");
}

py::array_t<double> to_array(const Vector<double>& v) {
  py::array_t<double> out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) out.mutable_at(i) = v[i];
  return out;
}

py::array_t<double> to_array(const StateMatrix<double>& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  if (m.size() > 0) std::copy(m.data(), m.data() + m.size(), out.mutable_data());
  return out;
}

}  // namespace taylorc::python
