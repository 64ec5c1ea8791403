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

llvm::Value* sqrt_of(llvm::IRBuilder<>& ir, llvm::Value* x) {
  llvm::Module& m = *ir.GetInsertBlock()->getModule();
  return ir.CreateCall(llvm::Intrinsic::getDeclaration(&m, llvm::Intrinsic::sqrt, {x->getType()}), {x});
}

// math::pow_by_root's operations, in its order, for exponent a (one of
// kRootExponents).
constexpr double kRootExponents[] = {1.5, -1.5};
llvm::Value* pow_by_root(llvm::IRBuilder<>& ir, llvm::Value* x, double a) {
  llvm::Value* r = ir.CreateFMul(x, sqrt_of(ir, x));
  return a < 0 ? ir.CreateFDiv(llvm::ConstantFP::get(x->getType(), 1.0), r) : r;
}

// The C library's function (sin, sinl, ...), declared on first use.
llvm::Value* call_c_library(llvm::IRBuilder<>& ir, ScalarType s, MathFn fn, llvm::ArrayRef<llvm::Value*> args) {
  llvm::Module& m = *ir.GetInsertBlock()->getModule();
  llvm::Type* real = scalar_llvm_type(m.getContext(), s);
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

// pow with an exponent known only at run time (the compact shape's routine):
// a function of the module that branches to pow_by_root's cases as
// math::pow does, else the C library's pow.
llvm::Function* runtime_pow(llvm::Module& m, ScalarType s) {
  const std::string name = std::string("taylorc.pow.") + to_string(s);
  if (llvm::Function* f = m.getFunction(name)) return f;
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* real = scalar_llvm_type(ctx, s);
  llvm::Function* f = llvm::Function::Create(llvm::FunctionType::get(real, {real, real}, false),
                                             llvm::Function::InternalLinkage, name, m);
  f->setDoesNotThrow();
  f->setWillReturn();
  f->setDoesNotAccessMemory();
  llvm::Value* x = f->getArg(0);
  llvm::Value* a = f->getArg(1);
  llvm::IRBuilder<> b(llvm::BasicBlock::Create(ctx, "entry", f));
  for (double e : kRootExponents) {
    llvm::BasicBlock* hit = llvm::BasicBlock::Create(ctx, "root", f);
    llvm::BasicBlock* next = llvm::BasicBlock::Create(ctx, "next", f);
    b.CreateCondBr(b.CreateFCmpOEQ(a, llvm::ConstantFP::get(real, e)), hit, next);
    b.SetInsertPoint(hit);
    b.CreateRet(pow_by_root(b, x, e));
    b.SetInsertPoint(next);
  }
  b.CreateRet(call_c_library(b, s, MathFn::Pow, {x, a}));
  return f;
}

}  // namespace

llvm::Value* call_math(llvm::IRBuilder<>& ir, ScalarType s, MathFn fn, llvm::ArrayRef<llvm::Value*> args) {
  // Vectors (batch lanes) too: sqrt is correctly rounded in every lane.
  if (fn == MathFn::Sqrt) return sqrt_of(ir, args[0]);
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
  if (fn == MathFn::Pow) {
    // math::pow: the exponents of pow_by_root from a root (inline where the
    // exponent is a constant, the unrolled shapes), else the C library's.
    if (auto* c = llvm::dyn_cast<llvm::ConstantFP>(args[1])) {
      for (double e : kRootExponents)
        if (c->isExactlyValue(e)) return pow_by_root(ir, args[0], e);
      return call_c_library(ir, s, fn, args);
    }
    return ir.CreateCall(runtime_pow(*ir.GetInsertBlock()->getModule(), s), args);
  }
  return call_c_library(ir, s, fn, args);
}

}  // namespace taylorc::llvm_backend
