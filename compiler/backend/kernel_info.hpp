// The KernelInfo every backend attaches to its kernel, from the model and
// its decomposition (names, rows, parameter layout, defaults).
#pragma once

#include "compiler/decompose/decomposition.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc {

KernelInfo make_kernel_info(const model::Model& m, const Decomposition& dynamics);

}  // namespace taylorc
