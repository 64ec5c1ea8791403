// The LLVM backend's batch kernels (issue 12): a model -> a JIT-compiled
// BatchKernel<double> (runtime/kernel/batch_kernel.hpp) of W lanes, the
// Compact shape on <W x double> (batch_emitter.hpp).
//
//   auto k = taylorc::jit_compile_batch(model);       // W = host_batch_width()
//   k->jet(tape, 19, inputs);                         // lane-minor tape
//   BatchTaylorIntegrator<double> bi(*k, opts);
//
// Its scalar() kernel is the scalar JIT kernel of the same model (bit for
// bit the interpreter, as every lane of the batch kernel). Compiled per call
// (tens of milliseconds; no cache). CompileError on failure.
#pragma once

#include <memory>

#include "compiler/backend/llvm/jit_options.hpp"
#include "compiler/model/model.hpp"
#include "runtime/kernel/batch_kernel.hpp"

namespace taylorc {

// The widest batch of doubles the host's vector registers hold: 8 with
// AVX-512, 4 with AVX, else 2.
int host_batch_width();

// width 0: host_batch_width(). opts: the scalar kernel's options (the batch
// code is always exact: fast-math options do not apply to it).
std::shared_ptr<const BatchKernel<double>> jit_compile_batch(const model::Model& m, int width = 0,
                                                             const JitOptions& opts = {});

}  // namespace taylorc
