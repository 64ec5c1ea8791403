#include "apps/reentry/kernels.hpp"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "compiler/backend/interp/batch_interpreter.hpp"
#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/batch_jit.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/check/load.hpp"
#include "compiler/sensitivity/augment.hpp"
#include "model_horus/horus.hpp"
#include "model_horus_cartesian/horus_cartesian.hpp"
#include "model_horus_wind/horus_wind.hpp"

#ifndef TAYLORC_MODELS_DIR
#define TAYLORC_MODELS_DIR "models"
#endif

namespace taylorc::reentry {

Backend parse_backend(const std::string& name) {
  if (name == "cpp") return Backend::cpp;
  if (name == "jit") return Backend::jit;
  if (name == "interp") return Backend::interp;
  throw std::invalid_argument("unknown backend '" + name + "' (cpp, jit or interp)");
}

const char* to_string(Backend b) {
  switch (b) {
    case Backend::cpp: return "cpp";
    case Backend::jit: return "jit";
    case Backend::interp: return "interp";
  }
  return "?";
}

std::string default_models_dir() {
  const char* dir = std::getenv("TAYLORC_MODELS_DIR");
  if (dir && *dir) return dir;
  // An installed executable (cmake --install): P/bin/reentry finds P/share/taylorc/models.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "taylorc" / "models";
    if (std::filesystem::exists(installed / "horus.ode", ec)) return installed.string();
  }
  return TAYLORC_MODELS_DIR;
}

std::string model_name(const KernelRequest& req) {
  if (req.wind && req.cartesian) throw std::invalid_argument("the Cartesian HORUS model has no wind");
  return req.wind ? "horus_wind" : req.cartesian ? "horus_cartesian" : "horus";
}

namespace {

JitOptions jit_options(const KernelRequest& req) {
  JitOptions opts;
  opts.order = req.order;
  if (req.jit_shape == "unrolled") opts.shape = JitShape::Unrolled;
  else if (req.jit_shape == "compact") opts.shape = JitShape::Compact;
  else if (req.jit_shape != "auto") throw std::invalid_argument("unknown JIT shape '" + req.jit_shape + "'");
  return opts;
}

}  // namespace

std::shared_ptr<const BatchKernel<double>> load_horus_batch_kernel(const KernelRequest& req, int width) {
  if (req.backend == Backend::cpp) throw std::invalid_argument("--batch: the cpp backend has no batch kernels (jit)");
  const std::string dir = req.models_dir.empty() ? default_models_dir() : req.models_dir;
  const model::Model m = load_model_file(dir + "/" + model_name(req) + ".ode");
  if (req.backend == Backend::interp) return make_batch_interpreter<double>(m, width);
  // The same options as load_horus_kernel: its scalar() is the same code.
  return jit_compile_batch(m, width, jit_options(req));
}

bool horus_batch_kernel_cached(const KernelRequest& req, int width) {
  if (req.backend != Backend::jit) return false;
  const std::string dir = req.models_dir.empty() ? default_models_dir() : req.models_dir;
  return batch_kernel_cached(load_model_file(dir + "/" + model_name(req) + ".ode"), width, jit_options(req));
}

LoadedKernel load_horus_kernel(const KernelRequest& req) {
  const auto start = std::chrono::steady_clock::now();
  const std::string name = model_name(req);
  LoadedKernel out;
  if (req.backend == Backend::cpp && !req.wrt.empty())
    throw std::invalid_argument("sensitivities: the cpp backend has no augmented kernels (jit or interp)");
  if (req.backend == Backend::cpp) {
    if (req.wind) out.kernel = generated::horus_wind::make_kernel<double>();
    else if (req.cartesian) out.kernel = generated::horus_cartesian::make_kernel<double>();
    else out.kernel = generated::horus::make_kernel<double>();
    out.detail = "generated C++ (build time)";
  } else {
    const std::string dir = req.models_dir.empty() ? default_models_dir() : req.models_dir;
    const model::Model m = sensitivity::augment(load_model_file(dir + "/" + name + ".ode"), req.wrt, req.wrt_outputs);
    if (req.backend == Backend::interp) {
      out.kernel = make_interpreter<double>(m);
      out.detail = "interpreter";
    } else {
      out.kernel = jit_compile(m, jit_options(req));
      if (const JitStats* s = jit_stats(*out.kernel))
        out.detail = std::string("LLVM JIT, ") + to_string(s->shape) + ", cache " + to_string(s->cache);
    }
  }
  out.load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace taylorc::reentry
