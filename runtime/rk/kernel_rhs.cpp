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
KernelRhs<T>::KernelRhs(const Kernel<T>& kernel, const char* who, bool keep_log) : kernel_(&kernel) {
  const KernelInfo& info = kernel.info();
  n_states_ = info.n_states;
  require(n_states_ > 0 && info.n_vars >= n_states_, "kernel has no states");
  require(static_cast<int>(info.der_var.size()) == n_states_, "der_var must have one entry per state");
  for (int v : info.der_var) require(v >= 0 && v < info.n_vars, "der_var out of range");
  params_ = to_vector<T>(info.default_params, info.n_params);
  modes_ = to_vector<T>(info.default_modes, static_cast<int>(info.mode_names.size()));
  tape_.assign(static_cast<std::size_t>(info.n_vars) * 2, T(0));

  layer_ = discontinuity::Layer<T>(info, who);
  layer_.init(disc_, keep_log);
  for (int i = 0; i < n_switches(); ++i) {
    const int arg = switch_set(i).arg_var;
    if (arg >= 0) (arg < n_states_ ? state_args_ : other_args_).push_back(i);  // -1: a table not used
  }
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
  layer_.set_table(disc_, i, std::move(table));
}

template <class T>
void KernelRhs<T>::set_table(const std::string& name, std::shared_ptr<const tables::Table> table) {
  set_table(layer_.table_index(name), std::move(table));
}

template <class T>
StepInputs<T> KernelRhs<T>::inputs(T t) const {
  StepInputs<T> in;
  in.t = t;
  in.params = params_.size() ? params_.data() : nullptr;
  in.modes = modes_.size() ? modes_.data() : nullptr;
  discontinuity::Layer<T>::fill(disc_, in);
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
    const int r = region_for(i, x[switch_set(i).arg_var]);
    if (r != switch_set(i).region) {
      set_region(i, r);
      ++changes;
    }
  }
  call(t, x, f, order);
  for (int pass = 0; pass <= static_cast<int>(other_args_.size()); ++pass) {
    bool changed = false;
    for (int i : other_args_) {
      const int r = region_for(i, value(switch_set(i).arg_var));
      if (r != switch_set(i).region) {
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
