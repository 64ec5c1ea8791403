#include "compiler/backend/llvm/math_functions.hpp"

#include <string>

#include <llvm/IR/Intrinsics.h>
#include <llvm/IR/Module.h>

namespace taylorc::llvm_backend {

namespace {

const char* c_name(MathFn fn) {
  switch (fn) {
    case MathFn::Sqrt: return "sqrt";
    case MathFn::Exp: return "exp";
    case MathFn::Log: return "log";
    case MathFn::Pow: return "pow";
    case MathFn::Sin: return "sin";
    case MathFn::Cos: return "cos";
    case MathFn::Sinh: return "sinh";
    case MathFn::Cosh: return "cosh";
    case MathFn::Asin: return "asin";
    case MathFn::Acos: return "acos";
    case MathFn::Atan: return "atan";
    case MathFn::Atan2: return "atan2";
  }
  return "?";
}

unsigned arity(MathFn fn) { return fn == MathFn::Pow || fn == MathFn::Atan2 ? 2 : 1; }

}  // namespace

llvm::Value* call_math(llvm::IRBuilder<>& ir, ScalarType s, MathFn fn, llvm::ArrayRef<llvm::Value*> args) {
  llvm::Module& m = *ir.GetInsertBlock()->getModule();
  llvm::Type* real = scalar_llvm_type(m.getContext(), s);
  if (fn == MathFn::Sqrt) {
    // Vectors (batch lanes) too: sqrt is correctly rounded in every lane.
    llvm::Function* f = llvm::Intrinsic::getDeclaration(&m, llvm::Intrinsic::sqrt, {args[0]->getType()});
    return ir.CreateCall(f, args);
  }
  if (auto* vec = llvm::dyn_cast<llvm::FixedVectorType>(args[0]->getType())) {
    // Batch lanes: the C library's function lane by lane, as the scalar code.
    llvm::Value* out = llvm::PoisonValue::get(vec);
    for (unsigned j = 0; j < vec->getNumElements(); ++j) {
      llvm::SmallVector<llvm::Value*, 2> lane;
      for (llvm::Value* a : args) lane.push_back(ir.CreateExtractElement(a, j));
      out = ir.CreateInsertElement(out, call_math(ir, s, fn, lane), j);
    }
    return out;
  }
  const std::string name = std::string(c_name(fn)) + (s == ScalarType::LongDouble ? "l" : "");
  llvm::Function* f = m.getFunction(name);
  if (!f) {
    llvm::SmallVector<llvm::Type*, 2> params(arity(fn), real);
    f = llvm::Function::Create(llvm::FunctionType::get(real, params, false), llvm::Function::ExternalLinkage, name, m);
    f->setDoesNotThrow();
    f->setWillReturn();
    f->setDoesNotAccessMemory();
  }
  return ir.CreateCall(f, args);
}

}  // namespace taylorc::llvm_backend
