// Hand-written Taylor kernel for the planar Kepler problem, standing in for
// a compiled model until the compiler exists:
//     x' = vx, y' = vy, vx' = -mu x / r^3, vy' = -mu y / r^3.
// Decomposition (tape rows; states first):
//     0 x   1 y   2 vx   3 vy
//     4 x^2   5 y^2   6 r2 = x^2 + y^2   7 r = sqrt(r2)   8 r3 = r2 r
//     9 x / r3   10 y / r3   11 -mu x / r3   12 -mu y / r3
// Parameter: mu (default 1). Initial state: circular orbit of radius 1.
#pragma once

#include "runtime/kernel/kernel.hpp"
#include "runtime/kernel/recurrences.hpp"

namespace taylorc::testing {

template <class T>
class KeplerKernel final : public Kernel<T> {
 public:
  KeplerKernel() {
    info_.model_name = "kepler";
    info_.n_states = 4;
    info_.n_vars = 13;
    info_.state_names = {"x", "y", "vx", "vy"};
    info_.der_var = {2, 3, 11, 12};
    info_.params = {ParamInfo{"mu", 0, 1, false}};
    info_.n_params = 1;
    info_.default_params = {1.0};
  }

  const KernelInfo& info() const override { return info_; }

  void jet(T* tape, int order, const StepInputs<T>& in) const override {
    const int s = order + 1;
    auto row = [&](int v) { return tape + v * s; };
    const T mu = in.params[0];
    for (int k = 0; k <= order; ++k) {
      row(4)[k] = rec::square(row(0), k);
      row(5)[k] = rec::square(row(1), k);
      row(6)[k] = rec::add(row(4), row(5), k);
      row(7)[k] = rec::sqrt(row(6), row(7), k);
      row(8)[k] = rec::mul(row(6), row(7), k);
      row(9)[k] = rec::div(row(0), row(8), row(9), k);
      row(10)[k] = rec::div(row(1), row(8), row(10), k);
      row(11)[k] = rec::mul_scalar(row(9), -mu, k);
      row(12)[k] = rec::mul_scalar(row(10), -mu, k);
      if (k == order) break;
      // (x)_{k+1} = (f)_k / (k + 1)  (Eq. 21)
      const T inv = T(1) / T(k + 1);
      row(0)[k + 1] = row(2)[k] * inv;
      row(1)[k + 1] = row(3)[k] * inv;
      row(2)[k + 1] = row(11)[k] * inv;
      row(3)[k + 1] = row(12)[k] * inv;
    }
  }

  void initial_state(const T* params, T* x) const override {
    x[0] = T(1);
    x[1] = T(0);
    x[2] = T(0);
    x[3] = math::sqrt(params[0]);
  }

 private:
  KernelInfo info_;
};

}  // namespace taylorc::testing
