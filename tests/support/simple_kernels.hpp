// Hand-written one-state kernels with known solutions, each probing one
// behaviour of the integrator:
//   ConstantRateKernel  x' = c m      polynomial solution: zero high coefficients
//   DecayKernel         x' = -x       x0 e^-t, every coefficient non-zero
//   RiccatiKernel       x' = x^2      1/(1/x0 - t): blows up at t = 1/x0
//   CosineKernel        x' = cos t    sin t: uses StepInputs::t
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "runtime/kernel/kernel.hpp"
#include "runtime/kernel/recurrences.hpp"

namespace taylorc::testing {

// Common info for a one-state kernel with rows 0 .. n_vars-1.
inline KernelInfo one_state_info(std::string name, int n_vars, int der_var) {
  KernelInfo info;
  info.model_name = std::move(name);
  info.n_states = 1;
  info.n_vars = n_vars;
  info.state_names = {"x"};
  info.der_var = {der_var};
  return info;
}

// Rows: 0 x, 1 rate = c * m (param c, mode m; both default 1).
template <class T>
class ConstantRateKernel final : public Kernel<T> {
 public:
  ConstantRateKernel() : info_(one_state_info("constant_rate", 2, 1)) {
    info_.params = {ParamInfo{"c", 0, 1, false}};
    info_.n_params = 1;
    info_.default_params = {1.0};
    info_.mode_names = {"m"};
    info_.default_modes = {1.0};
  }
  const KernelInfo& info() const override { return info_; }
  void jet(T* tape, int order, const StepInputs<T>& in) const override {
    const int s = order + 1;
    for (int k = 0; k <= order; ++k) {
      tape[s + k] = rec::from_scalar(in.params[0] * in.modes[0], k);
      if (k < order) tape[k + 1] = tape[s + k] / T(k + 1);
    }
  }
  void initial_state(const T*, T* x) const override { x[0] = T(0); }

 private:
  KernelInfo info_;
};

// Rows: 0 x, 1 -x.
template <class T>
class DecayKernel final : public Kernel<T> {
 public:
  DecayKernel() : info_(one_state_info("decay", 2, 1)) {}
  const KernelInfo& info() const override { return info_; }
  void jet(T* tape, int order, const StepInputs<T>&) const override {
    const int s = order + 1;
    for (int k = 0; k <= order; ++k) {
      tape[s + k] = rec::neg(tape, k);
      if (k < order) tape[k + 1] = tape[s + k] / T(k + 1);
    }
  }
  void initial_state(const T*, T* x) const override { x[0] = T(1); }

 private:
  KernelInfo info_;
};

// Rows: 0 x, 1 x^2.
template <class T>
class RiccatiKernel final : public Kernel<T> {
 public:
  RiccatiKernel() : info_(one_state_info("riccati", 2, 1)) {}
  const KernelInfo& info() const override { return info_; }
  void jet(T* tape, int order, const StepInputs<T>&) const override {
    const int s = order + 1;
    for (int k = 0; k <= order; ++k) {
      tape[s + k] = rec::square(tape, k);
      if (k < order) tape[k + 1] = tape[s + k] / T(k + 1);
    }
  }
  void initial_state(const T*, T* x) const override { x[0] = T(1); }

 private:
  KernelInfo info_;
};

// Rows: 0 x, 1 t, 2 sin t, 3 cos t.
template <class T>
class CosineKernel final : public Kernel<T> {
 public:
  CosineKernel() : info_(one_state_info("cosine", 4, 3)) {}
  const KernelInfo& info() const override { return info_; }
  void jet(T* tape, int order, const StepInputs<T>& in) const override {
    const int s = order + 1;
    T* t = tape + s;
    for (int k = 0; k <= order; ++k) {
      t[k] = rec::time(in.t, k);
      rec::sin_cos(t, tape + 2 * s, tape + 3 * s, k);
      if (k < order) tape[k + 1] = tape[3 * s + k] / T(k + 1);
    }
  }
  void initial_state(const T*, T* x) const override { x[0] = T(0); }

 private:
  KernelInfo info_;
};

}  // namespace taylorc::testing
