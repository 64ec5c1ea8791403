// The plain right-hand side x' = f(t, x) of a Kernel<T> (order 0 of its
// jet), for Runge-Kutta integrators: RkfIntegrator and the boost::odeint
// adapter use this one class, so they integrate exactly the same function.
//
// A kernel also reads discrete inputs: parameters, modes, the active branch
// of each piecewise definition and the active segment of each table. The
// branches and segments are "regions" here: a piecewise definition with
// breakpoints p_0 < ... < p_{m-1} (or a table with knots p_0 < ... < p_n)
// is in region r between p_{r-1} and p_r; the branch is r, the table
// segment r - 1 (-1 below the first knot, n above the last), as in
// runtime/kernel/kernel.hpp and runtime/tables/table.hpp.
//
// Two ways to evaluate f:
//   - eval_held: one kernel call with the regions as they are (an integrator
//     with G-stop holds them over a step and switches them at the roots);
//   - eval_selected: every region chosen from its argument's value at
//     (t, x) -- the model evaluated with whatever branch holds at that point,
//     which is what a Runge-Kutta method without G-stop does at each stage.
//     Arguments that are states are read before the call; the others are tape
//     rows the call computes, so they are checked after it and the call is
//     repeated when a region changes (at most n_switches() + 1 calls; an
//     argument may depend on another piecewise definition). Typically one
//     call: the region of the previous evaluation is tried first.
//
// The regions, branch and segment records, tables and the event log are the
// discontinuity layer's (runtime/discontinuity/layer.hpp): layer() and
// discrete(). calls() counts every kernel call (the honest "RHS
// evaluations"). No allocation after construction and set_table. One
// object per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "runtime/discontinuity/layer.hpp"
#include "runtime/events/event_options.hpp"
#include "runtime/integrator/taylor_options.hpp"
#include "runtime/kernel/kernel.hpp"
#include "runtime/tables/table.hpp"

namespace taylorc::rk {

// A piecewise definition or a table, as a sorted set of switching points
// (the discontinuity layer's).
template <class T>
using SwitchSet = discontinuity::Switch<T>;

template <class T>
class KernelRhs {
 public:
  // Parameters and modes at the kernel's defaults, regions 0 (choose them
  // with eval_selected or set_region before integrating). Throws
  // std::invalid_argument ("<who>: ...") if the KernelInfo is inconsistent.
  explicit KernelRhs(const Kernel<T>& kernel, const char* who = "KernelRhs", bool keep_log = true);

  const Kernel<T>& kernel() const { return *kernel_; }
  const KernelInfo& info() const { return kernel_->info(); }
  int n_states() const { return n_states_; }

  const Vector<T>& params() const { return params_; }
  const Vector<T>& modes() const { return modes_; }
  // Sizes must match the kernel's (std::invalid_argument otherwise).
  void set_params(const T* p, Eigen::Index n);
  void set_modes(const T* m, Eigen::Index n);
  T* modes_data() { return modes_.size() ? modes_.data() : nullptr; }

  // Table data (shared, immutable): by index, or by name (std::out_of_range
  // for an unknown one). The table's region is reset to 0.
  void set_table(int i, std::shared_ptr<const tables::Table> table);
  void set_table(const std::string& name, std::shared_ptr<const tables::Table> table);
  const tables::Table* table(int i) const { return disc_.tables.at(static_cast<std::size_t>(i)).get(); }
  int n_tables() const { return layer_.n_tables(); }
  int missing_table() const { return layer_.missing_table(disc_); }  // first table without data, -1 if none
  // std::logic_error for a table without data.
  void require_tables() const { layer_.require_tables(disc_); }

  // Switch sets: piecewise definitions first (index order), then tables.
  int n_switches() const { return layer_.n_switches(); }
  const SwitchSet<T>& switch_set(int i) const { return disc_.switches[static_cast<std::size_t>(i)]; }
  // The region an argument value lies in (discontinuity::Layer::region_for:
  // a value on a point goes by `motion`).
  int region_for(int i, T value, int motion = 0) const { return layer_.region_for(disc_, i, value, motion); }
  void set_region(int i, int region) { layer_.set_region(disc_, i, region); }
  // The branch of piecewise definition p / segment of table k.
  int branch(int p) const { return layer_.branch(disc_, p); }
  int segment(int k) const { return layer_.segment(disc_, k); }
  // The discontinuity layer and this trajectory's state in it (regions,
  // log, counts).
  const discontinuity::Layer<T>& layer() const { return layer_; }
  const discontinuity::State<T>& discrete() const { return disc_; }
  discontinuity::State<T>& discrete() { return disc_; }

  // f(t, x) into f (n_states values) at order 0 or 1 (order 1 also gives
  // every row's first Taylor coefficient: derivative()).
  void eval_held(T t, const T* x, T* f, int order = 0);
  // Same, every region chosen from its argument's value first (see the
  // file comment; a value on a point: the kernel's convention). Returns the
  // number of region changes it made.
  int eval_selected(T t, const T* x, T* f, int order = 0);

  // The last call's tape: row var's value and (order-1 calls) its first
  // derivative d/dt.
  T value(int var) const { return tape_[static_cast<std::size_t>(var * stride_)]; }
  T derivative(int var) const { return stride_ > 1 ? tape_[static_cast<std::size_t>(var * stride_ + 1)] : T(0); }
  // Inputs of a kernel call at time t (pointers into this object).
  StepInputs<T> inputs(T t) const;

  std::int64_t calls() const { return calls_; }

 private:
  void call(T t, const T* x, T* f, int order);

  const Kernel<T>* kernel_;
  int n_states_ = 0;
  int stride_ = 1;
  Vector<T> params_;
  Vector<T> modes_;
  discontinuity::Layer<T> layer_;
  discontinuity::State<T> disc_;
  std::vector<int> state_args_;  // switches whose argument is a state
  std::vector<int> other_args_;  // the others
  std::vector<T> tape_;          // n_vars x 2
  std::int64_t calls_ = 0;
};

extern template class KernelRhs<double>;
extern template class KernelRhs<long double>;
#ifdef TAYLORC_HAS_FLOAT128
extern template class KernelRhs<__float128>;
#endif

}  // namespace taylorc::rk
