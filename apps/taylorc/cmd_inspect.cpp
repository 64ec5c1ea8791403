// check, decompose, emit-cpp: the compiler's stages made visible.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "apps/taylorc/commands.hpp"
#include "apps/taylorc/wrt_option.hpp"
#include "compiler/backend/cpp/batch_emit_cpp.hpp"
#include "compiler/backend/cpp/emit_cpp.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/check/load.hpp"

namespace taylorc::cli {

void add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "parse and check a model; print a summary");
  auto file = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "model file (.ode)")->required();
  cmd->callback([file] {
    const model::Model m = load_model_file(*file);
    std::cout << *file << ": model " << m.name << " is valid: " << m.states.size() << " states, " << m.params.size()
              << " params, " << m.outputs.size() << " outputs, " << m.events.size() << " events, " << m.piecewise.size()
              << " piecewise, " << m.tables.size() << " tables, " << m.modes.size() << " modes\n";
  });
}

void add_decompose_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("decompose", "print the Taylor decomposition (auxiliary variables)");
  auto file = std::make_shared<std::string>();
  auto initial = std::make_shared<bool>(false);
  auto wrt = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "model file (.ode)")->required();
  cmd->add_flag("--initial", *initial, "also print the initial-value program");
  add_wrt_option(*cmd, *wrt);
  cmd->callback([file, initial, wrt] {
    const LoweredModel lowered = decompose(load_model_with_wrt(*file, *wrt));
    std::cout << to_string(lowered.dynamics);
    if (*initial) std::cout << to_string(lowered.initial);
  });
}

void add_emit_cpp_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("emit-cpp", "write the model's kernel as specialised C++ source");
  auto file = std::make_shared<std::string>();
  auto dir = std::make_shared<std::string>(".");
  auto stem = std::make_shared<std::string>();
  auto orders = std::make_shared<std::vector<int>>();
  auto wrt = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "model file (.ode)")->required();
  add_wrt_option(*cmd, *wrt);
  cmd->add_option("--unroll-orders", *orders, "orders to unroll completely in the double kernel (e.g. 11,19)")
      ->delimiter(',')
      ->check(CLI::Range(1, 100));
  auto fixed = std::make_shared<std::vector<int>>();
  cmd->add_option("--fixed-orders", *fixed,
                  "orders at which the double kernel's loop form gets the order as a compile-time constant")
      ->delimiter(',')
      ->check(CLI::Range(1, 100));
  auto batch = std::make_shared<std::vector<int>>();
  cmd->add_option("--batch", *batch,
                  "also write batch kernels of these lane widths (1, 2, 4, 8; e.g. 4 or 2,4,8) to "
                  "<stem>_batch.{hpp,cpp}")
      ->delimiter(',')
      ->check(CLI::IsMember({1, 2, 4, 8}));
  cmd->add_option("-o,--output-dir", *dir, "directory for <stem>.hpp and <stem>.cpp");
  cmd->add_option("--stem", *stem, "file stem (default: the model name)");
  cmd->callback([file, dir, stem, orders, fixed, wrt, batch] {
    const model::Model m = load_model_with_wrt(*file, *wrt);
    const LoweredModel lowered = decompose(m);
    const std::string name = stem->empty() ? cpp_identifier(m.name) : *stem;
    const CppSource src =
        emit_cpp(m, lowered, std::filesystem::path(*file).filename().string(), name + ".hpp", *orders, *fixed);
    const BatchCppSource batch_src = batch->empty()
                                         ? BatchCppSource{}
                                         : emit_batch_cpp(m, lowered, std::filesystem::path(*file).filename().string(),
                                                          name + ".hpp", name + "_batch.hpp", *batch);
    std::filesystem::create_directories(*dir);
    for (auto [ext, text] :
         {std::pair{".hpp", &src.header}, std::pair{".cpp", &src.source}, std::pair{"_jets.cpp", &src.jets},
          std::pair{"_batch.hpp", &batch_src.header}, std::pair{"_batch.cpp", &batch_src.source}}) {
      if (text->empty()) continue;  // (no _jets.cpp without --unroll-orders)
      const auto path = std::filesystem::path(*dir) / (name + ext);
      std::ofstream out(path);
      out << *text;
      if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
    }
    std::cout << "wrote " << (std::filesystem::path(*dir) / name).string()
              << (src.jets.empty() ? ".{hpp,cpp}" : ".{hpp,cpp} and _jets.cpp")
              << (batch->empty() ? "" : ", _batch.{hpp,cpp}") << " (namespace taylorc::generated::" << src.name
              << ")\n";
  });
}

void add_emit_llvm_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("emit-llvm", "print the model's kernel as LLVM IR (optimised for this CPU)");
  struct Options {
    std::string file;
    int order = 0;
    std::string shape = "auto";
    bool unoptimised = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("FILE", o->file, "model file (.ode)")->required();
  cmd->add_option("--order", o->order, "Taylor order to specialise on (unrolled shape)")->check(CLI::Range(0, 200));
  cmd->add_option("--shape", o->shape, "code shape")
      ->check(CLI::IsMember({"auto", "unrolled", "compact"}))
      ->capture_default_str();
  cmd->add_flag("--unoptimised", o->unoptimised, "print the IR before the O3 pipeline");
  cmd->callback([o] {
    JitOptions opts;
    opts.order = o->order;
    opts.shape = o->shape == "unrolled"  ? JitShape::Unrolled
                 : o->shape == "compact" ? JitShape::Compact
                                         : JitShape::Auto;
    std::cout << emit_llvm_ir(load_model_file(o->file), opts, !o->unoptimised);
  });
}

}  // namespace taylorc::cli
