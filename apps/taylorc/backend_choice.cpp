#include "apps/taylorc/backend_choice.hpp"

#include <chrono>
#include <iostream>

#include "apps/taylorc/wrt_option.hpp"
#include "compiler/backend/interp/interpreter.hpp"
#include "compiler/backend/llvm/jit_api.hpp"

namespace taylorc::cli {

void add_backend_options(CLI::App& cmd, BackendChoice& choice) {
  cmd.add_option("--backend", choice.name,
                 "executor of the decomposition: jit (LLVM) or interp (reference interpreter)")
      ->check(CLI::IsMember({"jit", "interp"}))
      ->capture_default_str();
  cmd.add_option("--shape", choice.shape, "JIT code shape")
      ->check(CLI::IsMember({"auto", "unrolled", "compact"}))
      ->capture_default_str();
  cmd.add_flag("--verbose", choice.verbose, "print compile time and cache use on stderr");
}

std::shared_ptr<const Kernel<double>> load_kernel(const std::string& file, const BackendChoice& choice, int order,
                                                  const std::string& wrt) {
  const auto start = std::chrono::steady_clock::now();
  const model::Model m = load_model_with_wrt(file, wrt);
  if (choice.name == "interp") {
    auto k = make_interpreter<double>(m);
    if (choice.verbose)
      std::cerr << "taylorc: interpreter ready in "
                << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()
                << " ms\n";
    return k;
  }
  JitOptions opts;
  opts.order = order;
  opts.shape = choice.shape == "unrolled"  ? JitShape::Unrolled
               : choice.shape == "compact" ? JitShape::Compact
                                           : JitShape::Auto;
  opts.verbose = choice.verbose;
  return jit_compile(m, opts);
}

}  // namespace taylorc::cli
