// Options and statistics of the LLVM JIT backend. No LLVM headers here: the
// rest of the project includes this without depending on LLVM.
#pragma once

#include <cstddef>
#include <string>

namespace taylorc {

// How the recurrences are laid out in machine code.
enum class JitShape {
  // Unrolled if an order is given and its cold compilation is estimated to
  // fit JitOptions::auto_compile_budget_s (see resolve_spec in
  // ir_emitter.hpp), or the disk cache already holds it; else Compact.
  Auto,
  // Every sum fully expanded for one order K fixed at compile time: fastest
  // for small models. Other orders run the Compact code compiled alongside
  // (JitOptions::compact_fallback) or are rejected.
  Unrolled,
  // Loops over orders and convolution terms, one routine per operation shared
  // by all rows: code size independent of the model size and of the order,
  // which is a runtime argument.
  Compact,
};

struct JitOptions {
  JitShape shape = JitShape::Auto;
  // The order the kernel will be called with (Unrolled: required, compiled
  // in; Auto: used to choose the shape, 0 = unknown, which means Compact).
  int order = 0;
  // Object files cached under cache_dir, else $TAYLORC_CACHE, else
  // $XDG_CACHE_HOME/taylorc, else ~/.cache/taylorc. TAYLORC_CACHE=off
  // disables the disk cache for the whole process.
  bool use_disk_cache = true;
  std::string cache_dir;
  bool verbose = false;  // one line per compilation on stderr
  // Unrolled: calls with an order other than `order` run the compact code
  // compiled into the same object; false rejects them with an exception.
  bool compact_fallback = true;
  // Lets LLVM fuse the remaining a*b+c into FMA (the sums of products are
  // explicit fused multiply-adds anyway, as in the interpreter). No longer
  // bit-identical to the interpreter (last-bit differences).
  bool fp_contract = false;
  // The recurrences' sums of products as fused multiply-adds (one rounding
  // per term), bit for bit the interpreter's. false: multiply, then add, the
  // arithmetic of the kernels before the fused sums (for a CPU without FMA,
  // where fma is a slow library call; last-bit differences from the
  // interpreter).
  bool fused_multiply_add = true;
  // Reassociation, reciprocals, approximate functions, no signed zeros
  // (implies fp_contract). NaN and infinity keep their meaning, so the
  // integrator's non-finite checks still work.
  bool fast_math = false;
  // Unrolled code of big models (kQuickCodegenMinCost sum terms and more)
  // is compiled the cheap way: its straight-line segments get a light IR
  // clean-up (EarlyCSE, InstSimplify) instead of O3, and the module FastISel
  // code generation. Several times faster to compile, the same numbers (no
  // pass that changes floating-point results is involved), nearly as fast
  // to run (docs/benchmarks.md). false: O3 and SelectionDAG throughout.
  bool quick_codegen = true;
  // Auto: the longest cold compilation (estimated, seconds on a quiet
  // 2 GHz core) worth spending on the unrolled shape. HORUS with wind at its
  // default order 13 fits 1 s; an N-body model of 10 bodies does not.
  double auto_compile_budget_s = 1.0;
};

enum class JitCacheHit { None, Memory, Disk };

struct JitStats {
  JitShape shape = JitShape::Compact;  // the shape actually compiled
  int order = -1;                      // Unrolled: the compiled order; Compact: -1
  JitCacheHit cache = JitCacheHit::None;
  double compile_ms = 0.0;  // wall time of the whole request, cache look-up included
  // Phases of a cold compilation (zero on cache hits except link_ms on disk hits).
  double emit_ms = 0.0;
  double optimise_ms = 0.0;
  double codegen_ms = 0.0;
  double link_ms = 0.0;
  std::size_t ir_instructions = 0;  // after optimisation
  std::size_t object_bytes = 0;
};

const char* to_string(JitShape s);
const char* to_string(JitCacheHit c);

}  // namespace taylorc
