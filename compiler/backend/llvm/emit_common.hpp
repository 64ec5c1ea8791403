// What both code shapes share: the emission settings, the kernel function
// signatures and the loading of order-0 scalar inputs.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Module.h>

#include "compiler/backend/llvm/ir_types.hpp"
#include "compiler/decompose/decomposition.hpp"

namespace taylorc::llvm_backend {

struct EmitConfig {
  ScalarType scalar = ScalarType::Double;
  bool fp_contract = false;
  bool fast_math = false;
  // The recurrences' sums of products as llvm.fma (double), as the
  // interpreter computes them; false: multiply, then add (the arithmetic
  // before the fused sums; not bit-identical to the interpreter). Batch
  // kernels are always fused.
  bool fused_multiply_add = true;
  // 0: a scalar kernel (StepInputs<T>). W > 0: a batch kernel of W lanes
  // (double only): every value a <W x double>, the tape and the inputs
  // lane-minor (BatchInputs<double>, runtime/kernel/batch_kernel.hpp).
  unsigned lanes = 0;
  llvm::FastMathFlags fast_math_flags() const;
};

// The sizes scalar operands are checked against, so a malformed
// decomposition is an error, not an out-of-bounds load.
struct InputCounts {
  int n_params = 0;
  int n_modes = 0;
  int n_tables = 0;
  int n_piecewise = 0;
};

// void name(T* tape, i32 order, const StepInputs<T>* in): nounwind, tape and
// inputs not aliased.
llvm::Function* declare_jet(llvm::Module& m, ScalarType s, llvm::StringRef name);

// void name(const T* params, const T* modes, T* x)
llvm::Function* declare_initial_state(llvm::Module& m, llvm::StringRef name);

// void name(const T* x, const StepInputs<T>* in, T* out)
llvm::Function* declare_action_values(llvm::Module& m, ScalarType s, llvm::StringRef name);

// Loads StepInputs fields and the scalars they point to, once each, at the
// builder's position when first asked for.
class ScalarLoader {
 public:
  struct Sources {
    llvm::Value* t = nullptr;
    llvm::Value* params = nullptr;  // null: not available in this function
    llvm::Value* modes = nullptr;
    llvm::Value* table_segments = nullptr;
    llvm::Value* branches = nullptr;
  };

  // lanes > 0: a batch kernel's inputs (EmitConfig::lanes): every value is
  // the vector of the lanes' values, read from the lane-minor arrays.
  ScalarLoader(llvm::IRBuilder<>& ir, ScalarType s, Sources src, InputCounts counts, unsigned lanes = 0);
  // The five StepInputs fields (lanes > 0: BatchInputs<double>, whose t is
  // the lanes' array), loaded from `in` at the builder's position.
  static Sources from_step_inputs(llvm::IRBuilder<>& ir, ScalarType s, llvm::Value* in, unsigned lanes = 0);

  // StepInputs::skip_outputs != 0 (i1), loaded from `in` at the builder's
  // position (lanes > 0: BatchInputs::skip_outputs).
  static llvm::Value* skip_outputs(llvm::IRBuilder<>& ir, ScalarType s, llvm::Value* in, unsigned lanes = 0);

  llvm::Value* value(const Scalar& s);
  llvm::Value* t() const { return src_.t; }
  // The active branch of piecewise definition `index` (i32; batch: <W x i32>).
  llvm::Value* branch(int index, int n_branches);
  // branch(index, n_branches) == b (i1; batch: <W x i1>, per lane).
  llvm::Value* branch_is(int index, int n_branches, int b);

 private:
  llvm::Value* load(llvm::Value* base, int index, const char* what, int limit);

  llvm::IRBuilder<>& ir_;
  llvm::Type* real_;
  unsigned lanes_;
  Sources src_;
  InputCounts counts_;
  std::map<std::pair<int, int>, llvm::Value*> loaded_;  // (kind, index)
  std::map<int, llvm::Value*> branches_;
};

// A row's branch guard (AuxVar::guard) as the JIT applies it: the row is
// computed only while piecewise definition `piecewise` (with `n_branches`
// branches) is in branch `branch`. piecewise < 0: always computed.
struct RowGuard {
  int piecewise = -1;
  int branch = -1;
  int n_branches = 0;
  bool active() const { return piecewise >= 0; }
  bool operator==(const RowGuard&) const = default;
};

// Emission under row guards: what is emitted after set(g) runs only while g
// holds, with one conditional branch per run of consecutive rows that share
// a guard. `holds(g)` emits g's i1 test at the current insertion point (the
// scalar shapes compare the branch index, the batch shape or-reduces a lane
// mask).
class GuardedEmission {
 public:
  template <class Holds>
  void set(llvm::IRBuilder<>& ir, const RowGuard& g, Holds&& holds) {
    if (g == guard_) return;
    if (guard_.active()) {
      ir.CreateBr(end_);
      ir.SetInsertPoint(end_);
    }
    guard_ = g;
    if (!g.active()) return;
    llvm::Function* f = ir.GetInsertBlock()->getParent();
    const std::string name = "branch" + std::to_string(g.piecewise) + "." + std::to_string(g.branch);
    auto* then = llvm::BasicBlock::Create(f->getContext(), name, f);
    end_ = llvm::BasicBlock::Create(f->getContext(), name + ".end", f);
    ir.CreateCondBr(holds(g), then, end_);
    ir.SetInsertPoint(then);
  }

 private:
  RowGuard guard_;                   // the guard of the block emission is in
  llvm::BasicBlock* end_ = nullptr;  // where that block joins the unguarded code
};

// The guards of d's rows, indexed by row (states: none). A guard naming a
// definition that no Select of d reads, or a branch it does not have, is
// dropped (the row is then always computed, which is always correct).
std::vector<RowGuard> row_guards(const Decomposition& d);

// Rejects scalar and piecewise references out of range before any IR exists.
void check_inputs(const Decomposition& d, const InputCounts& counts);

}  // namespace taylorc::llvm_backend
