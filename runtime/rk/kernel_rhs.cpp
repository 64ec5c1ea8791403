#include "runtime/rk/kernel_rhs.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace taylorc::rk {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("KernelRhs: " + what);
}

template <class T>
Vector<T> to_vector(const std::vector<double>& v, int n) {
  Vector<T> out = Vector<T>::Zero(n);
  for (int i = 0; i < n && i < static_cast<int>(v.size()); ++i) out[i] = T(v[i]);
  return out;
}

}  // namespace

template <class T>
KernelRhs<T>::KernelRhs(const Kernel<T>& kernel) : kernel_(&kernel) {
  const KernelInfo& info = kernel.info();
  n_states_ = info.n_states;
  require(n_states_ > 0 && info.n_vars >= n_states_, "kernel has no states");
  require(static_cast<int>(info.der_var.size()) == n_states_, "der_var must have one entry per state");
  for (int v : info.der_var) require(v >= 0 && v < info.n_vars, "der_var out of range");
  params_ = to_vector<T>(info.default_params, info.n_params);
  modes_ = to_vector<T>(info.default_modes, static_cast<int>(info.mode_names.size()));
  tape_.assign(static_cast<std::size_t>(info.n_vars) * 2, T(0));

  require(static_cast<int>(info.piecewise.size()) == info.n_piecewise, "piecewise list size");
  branches_.assign(info.piecewise.size(), 0);
  segment_data_.assign(info.tables.size() * kTableSegmentStride, T(0));
  tables_.assign(info.tables.size(), nullptr);
  for (std::size_t p = 0; p < info.piecewise.size(); ++p) {
    const PiecewiseInfo& pw = info.piecewise[p];
    require(pw.arg_var >= 0 && pw.arg_var < info.n_vars, "piecewise argument row out of range");
    SwitchSet<T> s;
    s.kind = EventKind::piecewise;
    s.index = static_cast<int>(p);
    s.arg_var = pw.arg_var;
    for (std::size_t j = 0; j < pw.breakpoints.size(); ++j) {
      require(j == 0 || pw.breakpoints[j - 1] < pw.breakpoints[j], "breakpoints must increase");
      s.points.push_back(T(pw.breakpoints[j]));
    }
    switches_.push_back(std::move(s));
  }
  for (std::size_t k = 0; k < info.tables.size(); ++k) {
    require(info.tables[k].arg_var >= 0 && info.tables[k].arg_var < info.n_vars, "table argument row out of range");
    SwitchSet<T> s;
    s.kind = EventKind::table;
    s.index = static_cast<int>(k);
    s.arg_var = info.tables[k].arg_var;
    switches_.push_back(std::move(s));
  }
  for (int i = 0; i < n_switches(); ++i)
    (switches_[static_cast<std::size_t>(i)].arg_var < n_states_ ? state_args_ : other_args_).push_back(i);
}

template <class T>
void KernelRhs<T>::set_params(const T* p, Eigen::Index n) {
  require(n == params_.size(), "params size differs from the kernel's n_params");
  for (Eigen::Index i = 0; i < n; ++i) params_[i] = p[i];
}

template <class T>
void KernelRhs<T>::set_modes(const T* m, Eigen::Index n) {
  require(n == modes_.size(), "modes size differs from the kernel's modes");
  for (Eigen::Index i = 0; i < n; ++i) modes_[i] = m[i];
}

template <class T>
void KernelRhs<T>::set_table(int i, std::shared_ptr<const tables::Table> table) {
  require(i >= 0 && i < n_tables(), "table index out of range");
  require(table != nullptr, "null table");
  SwitchSet<T>& s = switches_[info().piecewise.size() + static_cast<std::size_t>(i)];
  s.table = table.get();
  s.points.clear();
  const Eigen::VectorXd& knots = table->knots();
  s.points.reserve(static_cast<std::size_t>(knots.size()));
  for (Eigen::Index j = 0; j < knots.size(); ++j) s.points.push_back(T(knots[j]));
  tables_[static_cast<std::size_t>(i)] = std::move(table);
  set_region(static_cast<int>(info().piecewise.size()) + i, 0);
}

template <class T>
void KernelRhs<T>::set_table(const std::string& name, std::shared_ptr<const tables::Table> table) {
  const auto& tabs = info().tables;
  for (std::size_t i = 0; i < tabs.size(); ++i)
    if (tabs[i].name == name) return set_table(static_cast<int>(i), std::move(table));
  throw std::out_of_range("KernelRhs: the model has no table '" + name + "'");
}

template <class T>
int KernelRhs<T>::missing_table() const {
  for (std::size_t i = 0; i < tables_.size(); ++i)
    if (!tables_[i]) return static_cast<int>(i);
  return -1;
}

template <class T>
int KernelRhs<T>::region_for(int i, T value, int motion) const {
  const SwitchSet<T>& s = switches_[static_cast<std::size_t>(i)];
  const int m = static_cast<int>(s.points.size());
  // Fast path: strictly inside the current region.
  const int r = s.region;
  if ((r == 0 || s.points[static_cast<std::size_t>(r - 1)] < value) &&
      (r == m || value < s.points[static_cast<std::size_t>(r)]) && m > 0)
    return r;
  if (!(value == value)) return r;  // NaN: keep (the integrator rejects the stage anyway)
  if (s.kind == EventKind::table) {
    if (!s.table) return 0;
    const double x = static_cast<double>(value);
    const int seg = motion == 0 ? s.table->segment(x) : s.table->segment_ahead(x, motion);
    return seg + 1;
  }
  const auto first = s.points.begin(), last = s.points.end();
  // upper_bound: number of points <= value (b_{j-1} <= x is branch j);
  // moving down from a point exactly: the region below it.
  const auto it = motion < 0 ? std::lower_bound(first, last, value) : std::upper_bound(first, last, value);
  return static_cast<int>(it - first);
}

template <class T>
void KernelRhs<T>::set_region(int i, int region) {
  SwitchSet<T>& s = switches_[static_cast<std::size_t>(i)];
  s.region = region;
  if (s.kind == EventKind::piecewise) {
    branches_[static_cast<std::size_t>(s.index)] = region;
  } else if (s.table) {
    s.table->write_segment(region - 1, segment_data_.data() + static_cast<std::size_t>(s.index) * kTableSegmentStride);
  }
}

template <class T>
int KernelRhs<T>::log_value(int i, int region) const {
  return switches_[static_cast<std::size_t>(i)].kind == EventKind::table ? region - 1 : region;
}

template <class T>
int KernelRhs<T>::branch(int p) const {
  return branches_.at(static_cast<std::size_t>(p));
}

template <class T>
int KernelRhs<T>::segment(int k) const {
  require(k >= 0 && k < n_tables(), "table index out of range");
  return switches_[info().piecewise.size() + static_cast<std::size_t>(k)].region - 1;
}

template <class T>
StepInputs<T> KernelRhs<T>::inputs(T t) const {
  StepInputs<T> in;
  in.t = t;
  in.params = params_.size() ? params_.data() : nullptr;
  in.modes = modes_.size() ? modes_.data() : nullptr;
  in.table_segments = segment_data_.empty() ? nullptr : segment_data_.data();
  in.branches = branches_.empty() ? nullptr : branches_.data();
  return in;
}

template <class T>
void KernelRhs<T>::call(T t, const T* x, T* f, int order) {
  stride_ = order + 1;
  T* tape = tape_.data();
  for (int i = 0; i < n_states_; ++i) tape[i * stride_] = x[i];
  StepInputs<T> in = inputs(t);
  in.skip_outputs = 1;
  kernel_->jet(tape, order, in);
  ++calls_;
  const int* der = kernel_->info().der_var.data();
  for (int i = 0; i < n_states_; ++i) f[i] = tape[der[i] * stride_];
}

template <class T>
void KernelRhs<T>::eval_held(T t, const T* x, T* f, int order) {
  call(t, x, f, order);
}

template <class T>
int KernelRhs<T>::eval_selected(T t, const T* x, T* f, int order) {
  int changes = 0;
  for (int i : state_args_) {
    const int r = region_for(i, x[switches_[static_cast<std::size_t>(i)].arg_var]);
    if (r != switches_[static_cast<std::size_t>(i)].region) {
      set_region(i, r);
      ++changes;
    }
  }
  call(t, x, f, order);
  for (int pass = 0; pass <= static_cast<int>(other_args_.size()); ++pass) {
    bool changed = false;
    for (int i : other_args_) {
      const int r = region_for(i, value(switches_[static_cast<std::size_t>(i)].arg_var));
      if (r != switches_[static_cast<std::size_t>(i)].region) {
        set_region(i, r);
        changed = true;
        ++changes;
      }
    }
    if (!changed) break;
    call(t, x, f, order);
  }
  return changes;
}

template class KernelRhs<double>;
template class KernelRhs<long double>;
#ifdef TAYLORC_HAS_FLOAT128
template class KernelRhs<__float128>;
#endif

}  // namespace taylorc::rk
