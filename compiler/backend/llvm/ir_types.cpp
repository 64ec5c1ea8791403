#include "compiler/backend/llvm/ir_types.hpp"

#include <cstddef>

#include <llvm/IR/DataLayout.h>
#include <llvm/TargetParser/Triple.h>

#include "compiler/source/diagnostic.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc::llvm_backend {

namespace {

// The C++ layout the IR struct must reproduce.
template <class T>
constexpr std::size_t kCxxOffsets[] = {
    offsetof(StepInputs<T>, t),        offsetof(StepInputs<T>, params),
    offsetof(StepInputs<T>, modes),    offsetof(StepInputs<T>, table_segments),
    offsetof(StepInputs<T>, branches), offsetof(StepInputs<T>, skip_outputs),
};
static_assert(std::is_standard_layout_v<StepInputs<double>>);
static_assert(std::is_standard_layout_v<StepInputs<long double>>);
static_assert(sizeof(kCxxOffsets<double>) / sizeof(std::size_t) == kFieldSkipOutputs + 1);
// A field added to StepInputs must be added here and in step_inputs_type().
static_assert(sizeof(StepInputs<double>) == 48);

}  // namespace

const char* to_string(ScalarType s) { return s == ScalarType::Double ? "double" : "long double"; }

llvm::Type* scalar_llvm_type(llvm::LLVMContext& ctx, ScalarType s) {
  return s == ScalarType::Double ? llvm::Type::getDoubleTy(ctx) : llvm::Type::getX86_FP80Ty(ctx);
}

llvm::StructType* step_inputs_type(llvm::Module& m, ScalarType s) {
  llvm::LLVMContext& ctx = m.getContext();
  if (s == ScalarType::LongDouble && !llvm::Triple(m.getTargetTriple()).isX86())
    throw CompileError("taylorc: LLVM backend: long double kernels need an x86 host (x86_fp80)");
  const char* name = s == ScalarType::Double ? "taylorc.StepInputs.f64" : "taylorc.StepInputs.f80";
  if (auto* existing = llvm::StructType::getTypeByName(ctx, name)) return existing;
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  auto* type =
      llvm::StructType::create(ctx, {scalar_llvm_type(ctx, s), ptr, ptr, ptr, ptr, llvm::Type::getInt32Ty(ctx)}, name);

  const llvm::StructLayout* layout = m.getDataLayout().getStructLayout(type);
  const std::size_t* expect = s == ScalarType::Double ? kCxxOffsets<double> : kCxxOffsets<long double>;
  for (unsigned f = kFieldT; f <= kFieldSkipOutputs; ++f)
    if (layout->getElementOffset(f) != expect[f])
      throw CompileError("taylorc: LLVM backend: StepInputs field " + std::to_string(f) + " is at byte " +
                         std::to_string(layout->getElementOffset(f)) + " in IR but " + std::to_string(expect[f]) +
                         " in C++ (data layout mismatch)");
  return type;
}

}  // namespace taylorc::llvm_backend
