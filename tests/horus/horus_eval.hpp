// Evaluates the HORUS models through the interpreter at a chosen state: the
// active branch of every piecewise definition and the active segment of
// every table are found from the state (iterating, since some switching
// arguments depend on other piecewise values, e.g. Mach on the atmosphere),
// unless a test forces them.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/check/load.hpp"
#include "runtime/tables/table.hpp"
#include "runtime/tables/table_builders.hpp"

namespace taylorc::horus_test {

inline constexpr double kPi = 3.141592653589793;
inline constexpr double kDeg = kPi / 180.0;

// horus-model.md §2 (written here independently of the model files).
inline constexpr double kRE = 6378137.0;
inline constexpr double kEcc = 0.081819190842;
inline constexpr double kMu = 3.986004415e14;
inline constexpr double kJ2 = 1.0826357e-3;
inline constexpr double kOmega = 7.292115e-5;
inline constexpr double kG0 = 9.81;

// The models' folder; TAYLORC_HORUS_MODELS_DIR overrides it (to run the tests
// against a modified copy, e.g. to check that they fail).
inline std::string model_path(const std::string& name) {
  const char* dir = std::getenv("TAYLORC_HORUS_MODELS_DIR");
  return std::string(dir && *dir ? dir : TAYLORC_MODELS_DIR) + "/" + name;
}

// Radius of the ellipsoid surface at geocentric latitude delta (Eq. 29).
inline double surface_radius(double delta) {
  const double e2 = kEcc * kEcc, c = std::cos(delta);
  return kRE * std::sqrt((1 - e2) / (1 - e2 * c * c));
}

// The state vector in the models' order.
struct State {
  double r = 0, tau = 0, delta = 0, V = 0, gamma = 0, chi = 0, Q = 0;
  static State at_altitude(double H, double tau, double delta, double V, double gamma, double chi) {
    return {H + surface_radius(delta), tau, delta, V, gamma, chi, 0.0};
  }
};

// A table of one constant value (all segments c0 = value).
inline tables::Table constant_table(double value) {
  Eigen::VectorXd x(2), y(2);
  x << -1e12, 1e12;
  y << value, value;
  return tables::linear_table(x, y);
}

class Evaluator {
 public:
  explicit Evaluator(const std::string& file)
      : model_(load_model_file(model_path(file))), kernel_(make_interpreter<double>(model_)) {
    const KernelInfo& in = kernel_->info();
    params_ = in.default_params;
    modes_ = in.default_modes;
    for (std::size_t i = 0; i < in.output_names.size(); ++i) output_row_[in.output_names[i]] = in.output_var[i];
    for (std::size_t i = 0; i < in.state_names.size(); ++i) state_index_[in.state_names[i]] = static_cast<int>(i);
    for (const auto& t : in.table_names) tables_.emplace(t, constant_table(0.0));
  }

  const KernelInfo& info() const { return kernel_->info(); }
  const model::Model& model() const { return model_; }
  const Kernel<double>& kernel() const { return *kernel_; }

  void set_table(const std::string& name, tables::Table t) {
    if (!tables_.count(name)) throw std::invalid_argument("no table " + name);
    tables_.insert_or_assign(name, std::move(t));
  }
  void set_param(const std::string& name, double v, int element = 0) {
    for (const auto& p : info().params)
      if (p.name == name) {
        params_.at(static_cast<std::size_t>(p.offset + element)) = v;
        return;
      }
    throw std::invalid_argument("no param " + name);
  }
  std::vector<double> param_array(const std::string& name) const {
    for (const auto& p : info().params)
      if (p.name == name) return std::vector<double>(params_.begin() + p.offset, params_.begin() + p.offset + p.size);
    throw std::invalid_argument("no param " + name);
  }
  void set_mode(const std::string& name, double v) {
    for (std::size_t i = 0; i < info().mode_names.size(); ++i)
      if (info().mode_names[i] == name) {
        modes_[i] = v;
        return;
      }
    throw std::invalid_argument("no mode " + name);
  }
  // Forces piecewise definition i to branch b (or, with b < 0, releases it).
  void force_branch(int i, int b) {
    if (b < 0) forced_.erase(i);
    else forced_[i] = b;
  }
  void release_all() { forced_.clear(); }

  // Fills the tape to `order` at state x; returns it. Branches and segments
  // are resolved from the order-0 values.
  const std::vector<double>& evaluate(const State& x, int order = 0) {
    const double xs[7] = {x.r, x.tau, x.delta, x.V, x.gamma, x.chi, x.Q};
    const char* names[7] = {"r", "tau", "delta", "V", "gamma", "chi", "Q"};
    for (int i = 0; i < 7; ++i) state_[static_cast<std::size_t>(state_index_.at(names[i]))] = xs[i];
    return resolve_and_run(order);
  }
  // The same for a state in the model's own order (any 7-state model, e.g.
  // horus_cartesian.ode: x, y, z, vx, vy, vz, Q).
  const std::vector<double>& evaluate_state(const std::array<double, 7>& x, int order = 0) {
    state_ = x;
    return resolve_and_run(order);
  }

 private:
  const std::vector<double>& resolve_and_run(int order) {
    const KernelInfo& in = info();
    branches_.assign(static_cast<std::size_t>(in.n_piecewise), 0);
    for (auto [i, b] : forced_) branches_.at(static_cast<std::size_t>(i)) = b;
    segments_.assign(static_cast<std::size_t>(in.table_names.size() * kTableSegmentStride), 0.0);
    std::vector<int> seg_index(in.table_names.size(), -2);
    for (int iter = 0; iter < 20; ++iter) {
      run(0);
      bool changed = false;
      for (int i = 0; i < in.n_piecewise; ++i) {
        if (forced_.count(i)) continue;
        const auto& pw = in.piecewise[static_cast<std::size_t>(i)];
        const double a = tape_[static_cast<std::size_t>(pw.arg_var)];
        const int b = static_cast<int>(std::upper_bound(pw.breakpoints.begin(), pw.breakpoints.end(), a) -
                                       pw.breakpoints.begin());
        if (b != branches_[static_cast<std::size_t>(i)]) {
          branches_[static_cast<std::size_t>(i)] = b;
          changed = true;
        }
      }
      for (std::size_t t = 0; t < in.tables.size(); ++t) {
        const double a = tape_[static_cast<std::size_t>(in.tables[t].arg_var)];
        const tables::Table& tb = tables_.at(in.tables[t].name);
        const int seg = tb.segment(a);
        if (seg != seg_index[t]) {
          seg_index[t] = seg;
          tb.write_segment(seg, segments_.data() + t * kTableSegmentStride);
          changed = true;
        }
      }
      if (!changed) {
        if (order > 0) run(order);
        return tape_;
      }
    }
    throw std::runtime_error("branches did not settle");
  }

 public:
  // Values after evaluate().
  double output(const std::string& name, int k = 0) const {
    auto it = output_row_.find(name);
    if (it == output_row_.end()) throw std::invalid_argument("no output " + name);
    return row(it->second, k);
  }
  double derivative(const std::string& state, int k = 0) const {
    return row(info().der_var.at(static_cast<std::size_t>(state_index_.at(state))), k);
  }
  double state_coefficient(const std::string& state, int k) const { return row(state_index_.at(state), k); }
  double event(const std::string& name, int k = 0) const {
    for (const auto& e : info().events)
      if (e.name == name) return row(e.var, k);
    throw std::invalid_argument("no event " + name);
  }
  const EventInfo& event_info(const std::string& name) const {
    for (const auto& e : info().events)
      if (e.name == name) return e;
    throw std::invalid_argument("no event " + name);
  }
  int branch(int i) const { return branches_.at(static_cast<std::size_t>(i)); }
  int order() const { return order_; }
  double row(int v, int k) const { return tape_.at(static_cast<std::size_t>(v * (order_ + 1) + k)); }
  int output_var(const std::string& name) const { return output_row_.at(name); }

  // The event actions' values at the last evaluated state.
  std::vector<double> action_values() const {
    std::vector<double> out(static_cast<std::size_t>(info().n_action_values));
    StepInputs<double> in = inputs();
    std::vector<double> x(state_.begin(), state_.end());
    kernel_->action_values(x.data(), in, out.data());
    return out;
  }

  // Indices of the piecewise definitions switching on output `name`.
  std::vector<int> piecewise_on(const std::string& name) const {
    std::vector<int> out;
    for (int i = 0; i < info().n_piecewise; ++i)
      if (info().piecewise[static_cast<std::size_t>(i)].arg_var == output_row_.at(name)) out.push_back(i);
    return out;
  }

 private:
  StepInputs<double> inputs() const {
    StepInputs<double> in;
    in.params = params_.data();
    in.modes = modes_.data();
    in.table_segments = segments_.empty() ? nullptr : segments_.data();
    in.branches = branches_.empty() ? nullptr : branches_.data();
    return in;
  }
  void run(int order) {
    order_ = order;
    const int s = order + 1;
    tape_.assign(static_cast<std::size_t>(info().n_vars * s), 0.0);
    for (int i = 0; i < info().n_states; ++i)
      tape_[static_cast<std::size_t>(i * s)] = state_[static_cast<std::size_t>(i)];
    kernel_->jet(tape_.data(), order, inputs());
  }

  model::Model model_;
  std::unique_ptr<InterpretedKernel<double>> kernel_;
  std::vector<double> params_, modes_, segments_;
  std::vector<std::int32_t> branches_;
  std::map<int, int> forced_;
  std::map<std::string, tables::Table> tables_;
  std::map<std::string, int> output_row_, state_index_;
  std::vector<double> tape_;
  std::array<double, 7> state_{};
  int order_ = 0;
};

// A CSV file of models/data: '#' comment lines, then a header, then rows.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    throw std::invalid_argument("no column " + name);
  }
  double value(std::size_t row, const std::string& name) const {
    return std::stod(rows.at(row).at(static_cast<std::size_t>(column(name))));
  }
};

inline Csv read_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  Csv csv;
  std::string line;
  while (std::getline(f, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (csv.header.empty()) csv.header = cells;
    else csv.rows.push_back(cells);
  }
  return csv;
}

inline double rel(double got, double want) { return std::abs(got - want) / std::abs(want); }

// A node parameter (E_nodes, alpha_nodes, sigma_nodes) at the model's
// defaults in increasing-energy order (the parameters list the entry node
// first): the knots and values of the control tables.
inline Eigen::VectorXd default_nodes_increasing(const KernelInfo& info, const std::string& name) {
  for (const auto& q : info.params)
    if (q.name == name) {
      Eigen::VectorXd v(q.size);
      for (int i = 0; i < q.size; ++i) v[q.size - 1 - i] = info.default_params[static_cast<std::size_t>(q.offset + i)];
      return v;
    }
  throw std::invalid_argument("no parameter " + name);
}

// The control tables through the model's default nodes (pchip in increasing
// E, the parameters list the entry node first), as the application builds
// them.
inline void set_default_profile(Evaluator& ev) {
  auto E = ev.param_array("E_nodes"), a = ev.param_array("alpha_nodes"), s = ev.param_array("sigma_nodes");
  std::reverse(E.begin(), E.end());
  std::reverse(a.begin(), a.end());
  std::reverse(s.begin(), s.end());
  const auto vec = [](const std::vector<double>& v) {
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  ev.set_table("alpha_profile", tables::pchip_table(vec(E), vec(a)));
  ev.set_table("sigma_profile", tables::pchip_table(vec(E), vec(s)));
}

}  // namespace taylorc::horus_test
