// The HORUS kernels by model and backend. Models: horus.ode (spherical
// states, no wind), horus_wind.ode (spherical, wind tables) and
// horus_cartesian.ode (Earth-fixed Cartesian states, no wind: the paper's
// fastest RKF set-up). Backends: cpp (the C++ generated at build time,
// targets model_horus, model_horus_wind, model_horus_cartesian), jit (LLVM, compiled at run time from the model files,
// cached in memory and on disk) or interp (the reference interpreter).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "runtime/kernel/batch_kernel.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc::reentry {

enum class Backend { cpp, jit, interp };

Backend parse_backend(const std::string& name);  // throws std::invalid_argument
const char* to_string(Backend b);

// The folder with horus.ode, horus_wind.ode and data/: $TAYLORC_MODELS_DIR,
// else, for an installed executable, <prefix>/share/taylorc/models next to
// its bin/, else the source tree's models/ (compiled in).
std::string default_models_dir();

struct KernelRequest {
  Backend backend = Backend::jit;
  bool wind = false;
  bool cartesian = false;          // horus_cartesian.ode (no wind)
  int order = 0;                   // the order the kernel will run at (JIT shape choice); 0: unknown
  std::string models_dir;          // empty: default_models_dir()
  std::string jit_shape = "auto";  // auto | unrolled | compact (JitShape)
  // Sensitivities (compiler/sensitivity augment): wrt and output names;
  // jit or interp only (the augmented HORUS is compiled at run time).
  std::vector<std::string> wrt, wrt_outputs;
};

struct LoadedKernel {
  std::shared_ptr<const Kernel<double>> kernel;
  double load_ms = 0.0;  // parse + decompose + compile (cpp: construction)
  std::string detail;    // e.g. the JIT shape and cache use
};

// "horus", "horus_wind" or "horus_cartesian".
std::string model_name(const KernelRequest& request);

// Throws taylorc::CompileError (model files) or std::runtime_error.
LoadedKernel load_horus_kernel(const KernelRequest& request);

// The batch kernel of `width` lanes for the same request (jit or interp;
// std::invalid_argument for cpp): its scalar() computes what
// load_horus_kernel's kernel does, bit for bit.
std::shared_ptr<const BatchKernel<double>> load_horus_batch_kernel(const KernelRequest& request, int width);
// Whether that batch kernel is JIT code already in the cache (memory or disk).
bool horus_batch_kernel_cached(const KernelRequest& request, int width);

}  // namespace taylorc::reentry
