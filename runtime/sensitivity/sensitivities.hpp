// The sensitivities of an augmented kernel's state (compiler/sensitivity):
// S = dx/dw as an Eigen matrix, and the final time's dt/dw after a
// stopping event.
#pragma once

#include <Eigen/Dense>

#include "runtime/kernel/kernel.hpp"

namespace taylorc {

template <class T>
using SensitivityMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

// S(i, j) = dx_i/dw_j (rows: the model's states, columns: SensitivityInfo::wrt)
// from an augmented state vector x (info.n_states entries). Empty without
// sensitivities.
template <class T, class Derived>
SensitivityMatrix<T> sensitivity_matrix(const KernelInfo& info, const Eigen::MatrixBase<Derived>& x) {
  const SensitivityInfo& s = info.sensitivity;
  SensitivityMatrix<T> m(s.n_base, s.n_wrt());
  for (int i = 0; i < s.n_base; ++i)
    for (int j = 0; j < s.n_wrt(); ++j) m(i, j) = x(s.state(i, j));
  return m;
}

}  // namespace taylorc
