#include "compiler/backend/llvm/batch_jit.hpp"

#include <algorithm>
#include <string>

#include "compiler/backend/kernel_info.hpp"
#include "compiler/backend/llvm/batch_emitter.hpp"
#include "compiler/backend/llvm/codegen.hpp"
#include "compiler/backend/llvm/host_target.hpp"
#include "compiler/backend/llvm/jit.hpp"
#include "compiler/backend/llvm/jit_api.hpp"
#include "compiler/backend/llvm/model_inputs.hpp"
#include "compiler/backend/llvm/optimizer.hpp"
#include "compiler/source/diagnostic.hpp"

namespace taylorc {

namespace {

class JitBatchKernel final : public BatchKernel<double> {
 public:
  using JetFn = void (*)(double*, int, const BatchInputs<double>*);

  JitBatchKernel(std::unique_ptr<llvm_backend::LinkedObject> object, std::shared_ptr<const Kernel<double>> scalar,
                 int width)
      : object_(std::move(object)),
        scalar_(std::move(scalar)),
        width_(width),
        jet_(reinterpret_cast<JetFn>(object_->address(llvm_backend::kBatchJetSymbol))) {}

  const KernelInfo& info() const override { return scalar_->info(); }
  int width() const override { return width_; }
  void jet(double* tape, int order, const BatchInputs<double>& in) const override {
    if (order < 0) throw std::invalid_argument("taylorc: jet order must be >= 0, got " + std::to_string(order));
    jet_(tape, order, &in);
  }
  const Kernel<double>& scalar() const override { return *scalar_; }

 private:
  std::unique_ptr<llvm_backend::LinkedObject> object_;
  std::shared_ptr<const Kernel<double>> scalar_;
  int width_;
  JetFn jet_;
};

}  // namespace

int host_batch_width() {
  const auto& f = llvm_backend::host_target().features;
  auto has = [&](const char* name) { return std::find(f.begin(), f.end(), name) != f.end(); };
  if (has("+avx512f")) return 8;
  if (has("+avx")) return 4;
  return 2;
}

std::shared_ptr<const BatchKernel<double>> jit_compile_batch(const model::Model& m, int width, const JitOptions& opts) {
  using namespace llvm_backend;
  if (width == 0) width = host_batch_width();
  if (width < 1 || width > 8) throw CompileError("taylorc: batch width must be 1 to 8, not " + std::to_string(width));
  std::shared_ptr<const Kernel<double>> scalar = jit_compile(m, opts);
  const LoweredModel lowered = lower_for_jit(m);

  llvm::LLVMContext ctx;
  auto tm = create_host_machine();
  auto module = std::make_unique<llvm::Module>(m.name + "_batch", ctx);
  module->setTargetTriple(tm->getTargetTriple().str());
  module->setDataLayout(tm->createDataLayout());
  emit_batch_jet(*module, lowered.dynamics, width, input_counts(m));
  verify_module(*module);
  optimise_module(*module, *tm, false);
  const std::string object = emit_object(*module, *tm);
  auto linked = LinkedObject::link(object, m.name + "_batch" + std::to_string(width));
  return std::make_shared<JitBatchKernel>(std::move(linked), std::move(scalar), width);
}

}  // namespace taylorc
