#include "compiler/backend/llvm/object_compiler.hpp"

#include <chrono>

#include <llvm/Support/raw_ostream.h>

#include "compiler/backend/llvm/codegen.hpp"
#include "compiler/backend/llvm/host_target.hpp"
#include "compiler/backend/llvm/optimizer.hpp"

namespace taylorc::llvm_backend {

namespace {

class Stopwatch {
 public:
  double lap_ms() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::unique_ptr<llvm::Module> emit_for(llvm::LLVMContext& ctx, llvm::TargetMachine& tm, const LoweredModel& lowered,
                                       const ModuleSpec& spec) {
  auto m = emit_module(ctx, lowered, spec, tm.getTargetTriple().str(), tm.createDataLayout());
  verify_module(*m);
  return m;
}

}  // namespace

DiskEntry compile_object(const LoweredModel& lowered, const ModuleSpec& spec, JitStats& stats) {
  Stopwatch clock;
  llvm::LLVMContext ctx;
  auto tm = create_host_machine();
  auto m = emit_for(ctx, *tm, lowered, spec);
  stats.emit_ms = clock.lap_ms();
  optimise_module(*m, *tm, spec.config.fast_math, spec.quick_codegen);
  stats.optimise_ms = clock.lap_ms();
  // FastISel instead of SelectionDAG: instruction selection was ~40 % of
  // the unrolled code's generation time. (The -O1 back end would save
  // another third, but its code ran the HORUS jet 2x slower.)
  if (spec.quick_codegen) tm->setFastISel(true);
  DiskEntry entry;
  entry.ir_instructions = count_instructions(*m);
  entry.object = emit_object(*m, *tm);
  stats.codegen_ms = clock.lap_ms();
  return entry;
}

std::string module_text(const LoweredModel& lowered, const ModuleSpec& spec, bool optimised) {
  llvm::LLVMContext ctx;
  auto tm = create_host_machine();
  auto m = emit_for(ctx, *tm, lowered, spec);
  if (optimised) optimise_module(*m, *tm, spec.config.fast_math, spec.quick_codegen);
  std::string text;
  llvm::raw_string_ostream os(text);
  m->print(os, nullptr);
  return os.str();
}

}  // namespace taylorc::llvm_backend
