// The LLVM backend's batch kernels (issue 12): a model -> a JIT-compiled
// BatchKernel<double> (runtime/kernel/batch_kernel.hpp) of W lanes, the
// Compact shape on <W x double> (batch_emitter.hpp), or with an order given
// the Unrolled shape at that order (batch_unrolled.hpp; Auto: when its cold
// compile fits the batch budget).
//
//   auto k = taylorc::jit_compile_batch(model);       // W = host_batch_width()
//   k->jet(tape, 19, inputs);                         // lane-minor tape
//   BatchTaylorIntegrator<double> bi(*k, opts);
//
// Its scalar() kernel is the scalar JIT kernel of the same model (bit for
// bit the interpreter, as every lane of the batch kernel). Cached as the
// scalar kernels are (docs/jit-cache.md): once per process in memory, once
// per machine on disk (the same directory, trust rules and bound; the key
// adds the lane width). CompileError on failure.
#pragma once

#include <cstddef>
#include <memory>

#include "compiler/backend/llvm/jit_options.hpp"
#include "compiler/model/model.hpp"
#include "runtime/kernel/batch_kernel.hpp"

namespace taylorc {

// The widest batch of doubles the host's vector registers hold: 8 with
// AVX-512, 4 with AVX, else 2.
int host_batch_width();

// width 0: host_batch_width(). opts: the scalar kernel's options, the
// batch shape's (shape, order, auto_compile_budget_s, quick_codegen) and the
// disk cache's (use_disk_cache, cache_dir, verbose); the batch code is
// always exact: fast-math options do not apply to it.
std::shared_ptr<const BatchKernel<double>> jit_compile_batch(const model::Model& m, int width = 0,
                                                             const JitOptions& opts = {});

struct BatchJitStats {
  int width = 0;
  JitShape shape = JitShape::Compact;  // the shape compiled (JitOptions::shape and order, see batch_unrolled.hpp)
  int order = -1;                      // Unrolled: the compiled order (others run compact batch code)
  JitCacheHit cache = JitCacheHit::None;
  double compile_ms = 0.0;  // wall time of the request (scalar kernel and look-ups included)
  double link_ms = 0.0;     // linking the object (cold or from disk)
  std::size_t object_bytes = 0;
};
// The stats of a JIT batch kernel, nullptr for other batch kernels.
const BatchJitStats* batch_jit_stats(const BatchKernel<double>& k);

// The shape jit_compile_batch(m, width, opts) compiles (JitShape::Auto
// resolved, batch_unrolled.hpp: Unrolled only for lanes that fit the host's
// vectors and straight-line code that fits the cache), without compiling.
JitShape batch_jit_shape(const model::Model& m, int width = 0, const JitOptions& opts = {});

// Whether jit_compile_batch(m, width, opts) would find its code in this
// process's memory or in the disk cache (no compilation, no warning).
bool batch_kernel_cached(const model::Model& m, int width = 0, const JitOptions& opts = {});

// Forgets the batch code held in memory (kernels handed out stay valid), as
// a new process would start.
void clear_batch_jit_memory_cache();

}  // namespace taylorc
