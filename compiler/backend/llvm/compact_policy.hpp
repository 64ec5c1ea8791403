// The Compact shape's policy for RecurrenceEmitter (recurrence_ir.hpp):
// shared by the scalar compact routines (compact_emitter.cpp) and the batch
// kernels' lane routines (batch_emitter.cpp).
#pragma once

#include <cstdint>

#include <llvm/IR/IRBuilder.h>

#include "compiler/backend/llvm/ir_types.hpp"

namespace taylorc::llvm_backend {

// Inside a routine: rows are pointers to coefficient 0, orders are i64
// values (constant 0 in the order-0 variant, so its code is straight-line).
// lanes > 0: the batch kernels' routines (batch_emitter.cpp), every value a
// <lanes x double> vector of one coefficient of `lanes` trajectories, loaded
// and stored with the alignment of a double (the tape is a double array).
class CompactPolicy {
 public:
  using Row = llvm::Value*;
  using Index = llvm::Value*;

  CompactPolicy(llvm::IRBuilder<>& ir, ScalarType s, llvm::Value* k, bool zero, unsigned lanes = 0)
      : ir_(ir),
        scalar_(s),
        real_(lanes ? static_cast<llvm::Type*>(llvm::FixedVectorType::get(ir.getDoubleTy(), lanes))
                    : scalar_llvm_type(ir.getContext(), s)),
        k_(k),
        zero_(zero),
        lanes_(lanes) {}

  llvm::IRBuilder<>& ir() { return ir_; }
  ScalarType scalar() const { return scalar_; }
  llvm::Type* real() const { return real_; }

  bool order_zero() const { return zero_; }
  llvm::Value* k() const { return k_; }
  llvm::Value* index(int i) { return ir_.getInt64(static_cast<std::uint64_t>(i)); }
  llvm::Value* add(llvm::Value* a, int b) { return ir_.CreateAdd(a, ir_.getInt64(static_cast<std::uint64_t>(b))); }
  llvm::Value* sub(llvm::Value* a, llvm::Value* b) { return ir_.CreateSub(a, b); }
  llvm::Value* half(llvm::Value* a) { return ir_.CreateLShr(a, 1); }  // orders are >= 0
  llvm::Value* fp(llvm::Value* j) {
    if (lanes_) return ir_.CreateVectorSplat(lanes_, ir_.CreateSIToFP(j, ir_.getDoubleTy()));
    return ir_.CreateSIToFP(j, real_);
  }

  llvm::Value* coef(llvm::Value* row, llvm::Value* j) {
    llvm::Value* p = ir_.CreateInBoundsGEP(real_, row, j);
    return lanes_ ? ir_.CreateAlignedLoad(real_, p, llvm::Align(alignof(double))) : ir_.CreateLoad(real_, p);
  }
  void set(llvm::Value* row, llvm::Value* v) {
    llvm::Value* p = ir_.CreateInBoundsGEP(real_, row, k_);
    if (lanes_) ir_.CreateAlignedStore(v, p, llvm::Align(alignof(double)));
    else ir_.CreateStore(v, p);
  }

  template <class F>
  llvm::Value* sum(llvm::Value* lo, llvm::Value* hi, F&& step) {
    llvm::Value* zero = llvm::ConstantFP::get(real_, 0.0);
    auto* clo = llvm::dyn_cast<llvm::ConstantInt>(lo);
    auto* chi = llvm::dyn_cast<llvm::ConstantInt>(hi);
    if (clo && chi) {  // order-0 variant: bounds known
      llvm::Value* s = zero;
      for (std::int64_t j = clo->getSExtValue(); j <= chi->getSExtValue(); ++j)
        s = step(s, ir_.getInt64(static_cast<std::uint64_t>(j)));
      return s;
    }
    llvm::Function* f = ir_.GetInsertBlock()->getParent();
    llvm::LLVMContext& ctx = ir_.getContext();
    llvm::BasicBlock* pre = ir_.GetInsertBlock();
    llvm::BasicBlock* body = llvm::BasicBlock::Create(ctx, "sum", f);
    llvm::BasicBlock* exit = llvm::BasicBlock::Create(ctx, "sum.end", f);
    ir_.CreateCondBr(ir_.CreateICmpSLE(lo, hi), body, exit);

    ir_.SetInsertPoint(body);
    llvm::PHINode* j = ir_.CreatePHI(ir_.getInt64Ty(), 2, "j");
    llvm::PHINode* acc = ir_.CreatePHI(real_, 2, "acc");
    j->addIncoming(lo, pre);
    acc->addIncoming(zero, pre);
    llvm::Value* next_acc = step(acc, j);
    llvm::Value* next_j = ir_.CreateAdd(j, ir_.getInt64(1), "", true, true);
    llvm::BasicBlock* latch = ir_.GetInsertBlock();
    j->addIncoming(next_j, latch);
    acc->addIncoming(next_acc, latch);
    ir_.CreateCondBr(ir_.CreateICmpSLE(next_j, hi), body, exit);

    ir_.SetInsertPoint(exit);
    llvm::PHINode* result = ir_.CreatePHI(real_, 2, "sum");
    result->addIncoming(zero, pre);
    result->addIncoming(next_acc, latch);
    return result;
  }
  template <class F>
  llvm::Value* if_even_k(F&& then, llvm::Value* otherwise) {
    if (auto* c = llvm::dyn_cast<llvm::ConstantInt>(k_)) return c->getZExtValue() % 2 == 0 ? then() : otherwise;
    llvm::Value* even = ir_.CreateICmpEQ(ir_.CreateAnd(k_, ir_.getInt64(1)), ir_.getInt64(0));
    llvm::Value* t = then();
    return ir_.CreateSelect(even, t, otherwise);
  }
  llvm::Value* if_k_is_one(llvm::Value* a, llvm::Value* b) {
    if (auto* c = llvm::dyn_cast<llvm::ConstantInt>(k_)) return c->getZExtValue() == 1 ? a : b;
    return ir_.CreateSelect(ir_.CreateICmpEQ(k_, ir_.getInt64(1)), a, b);
  }

 private:
  llvm::IRBuilder<>& ir_;
  ScalarType scalar_;
  llvm::Type* real_;
  llvm::Value* k_;
  bool zero_;
  unsigned lanes_;
};

}  // namespace taylorc::llvm_backend
