#include "compiler/backend/llvm/compact_emitter.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "compiler/backend/llvm/batch_emitter.hpp"
#include "compiler/backend/llvm/compact_plan.hpp"
#include "compiler/backend/llvm/compact_policy.hpp"
#include "compiler/backend/llvm/recurrence_ir.hpp"

namespace taylorc::llvm_backend {

namespace {

const char* op_name(AuxOp op) {
  switch (op) {
    case AuxOp::Time: return "time";
    case AuxOp::FromScalar: return "from_scalar";
    case AuxOp::Add: return "add";
    case AuxOp::AddScalar: return "add_scalar";
    case AuxOp::Sub: return "sub";
    case AuxOp::SubScalar: return "sub_scalar";
    case AuxOp::ScalarSub: return "scalar_sub";
    case AuxOp::Neg: return "neg";
    case AuxOp::Mul: return "mul";
    case AuxOp::Scale: return "scale";
    case AuxOp::MulScalar: return "mul_scalar";
    case AuxOp::Div: return "div";
    case AuxOp::DivScalar: return "div_scalar";
    case AuxOp::ScalarDiv: return "scalar_div";
    case AuxOp::Square: return "square";
    case AuxOp::Pow: return "pow";
    case AuxOp::Sqrt: return "sqrt";
    case AuxOp::Exp: return "exp";
    case AuxOp::Log: return "log";
    case AuxOp::Sin: return "sin_cos";
    case AuxOp::Cos: return "cos";
    case AuxOp::Sinh: return "sinh_cosh";
    case AuxOp::Cosh: return "cosh";
    case AuxOp::Asin: return "asin";
    case AuxOp::Acos: return "acos";
    case AuxOp::Atan: return "atan";
    case AuxOp::Atan2: return "atan2";
    case AuxOp::AngleWrap: return "angle_wrap";
    case AuxOp::Select: return "select";
  }
  return "op";
}

// internal void @taylorc.rec.<op>.{k0,k}(ptr w, ptr a, ptr b, ptr c, T s, i64 k)
llvm::Function* routine(llvm::Module& m, const EmitConfig& cfg, AuxOp op, bool zero) {
  const std::string name = std::string("taylorc.rec.") + op_name(op) + (zero ? ".k0" : ".k");
  if (llvm::Function* f = m.getFunction(name)) return f;
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  llvm::Type* real = scalar_llvm_type(ctx, cfg.scalar);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx),
                                       {ptr, ptr, ptr, ptr, real, llvm::Type::getInt64Ty(ctx)}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::InternalLinkage, name, m);
  f->setDoesNotThrow();
  // Shared by every row of the operation: inlining would bring back code
  // size proportional to the model.
  f->addFnAttr(llvm::Attribute::NoInline);
  for (unsigned i = 0; i < 4; ++i) f->addParamAttr(i, llvm::Attribute::NoAlias);

  llvm::IRBuilder<> ir(llvm::BasicBlock::Create(ctx, "entry", f));
  ir.setFastMathFlags(cfg.fast_math_flags());
  llvm::Value* k = zero ? static_cast<llvm::Value*>(ir.getInt64(0)) : f->getArg(5);
  CompactPolicy p(ir, cfg.scalar, k, zero);
  RecurrenceEmitter<CompactPolicy> rec(p);
  rec.emit(op, {f->getArg(0), f->getArg(1), f->getArg(2), f->getArg(3), f->getArg(4)});
  ir.CreateRetVoid();
  return f;
}

llvm::GlobalVariable* constant_table(llvm::Module& m, const std::vector<std::uint32_t>& data, const char* name) {
  llvm::Constant* init = llvm::ConstantDataArray::get(m.getContext(), llvm::ArrayRef<std::uint32_t>(data));
  auto* g = new llvm::GlobalVariable(m, init->getType(), true, llvm::GlobalValue::PrivateLinkage, init, name);
  g->setUnnamedAddr(llvm::GlobalValue::UnnamedAddr::Global);
  return g;
}

constexpr unsigned kEntryFields = 5;  // w, a, b, c, slot
// Rows of one group per routine call where they can share one (the batch
// kernels' row sets at lane width 1).
constexpr unsigned kRowsTogether = 4;

class CompactDriver {
 public:
  CompactDriver(llvm::Module& m, const Decomposition& d, const EmitConfig& cfg, const InputCounts& counts,
                llvm::Function* f)
      : m_(m),
        d_(d),
        cfg_(cfg),
        plan_(plan_compact(d)),
        guards_(row_guards(d)),
        ir_(llvm::BasicBlock::Create(m.getContext(), "entry", f)),
        real_(scalar_llvm_type(m.getContext(), cfg.scalar)),
        tape_(f->getArg(0)),
        order_(f->getArg(1)),
        in_(f->getArg(2)),
        loader_(ir_, cfg.scalar, ScalarLoader::from_step_inputs(ir_, cfg.scalar, f->getArg(2)), counts) {
    ir_.setFastMathFlags(cfg.fast_math_flags());
  }

  void emit() {
    build_tables();
    load_slots();
    for (const auto* levels : {&plan_.step_levels, &plan_.output_levels})
      for (const auto& level : *levels)
        for (const auto& s : level.selections) loader_.branch(s.piecewise, static_cast<int>(s.args.size()));
    for (const RowGuard& g : guards_)
      if (g.active()) loader_.branch(g.piecewise, g.n_branches);
    order64_ = ir_.CreateSExt(order_, ir_.getInt64Ty(), "order64");
    stride_ = ir_.CreateAdd(order64_, ir_.getInt64(1), "stride");

    emit_pass(plan_.step_levels, ir_.getInt64(0), true);
    for_orders_from_1("order", [&](llvm::Value* k) {
      emit_state_update(k);
      emit_pass(plan_.step_levels, k, false);
    });
    if (!plan_.output_levels.empty()) {
      // Rows only outputs need: every order at once, unless skipped.
      llvm::Function* f = ir_.GetInsertBlock()->getParent();
      llvm::BasicBlock* outputs = llvm::BasicBlock::Create(m_.getContext(), "outputs", f);
      llvm::BasicBlock* done = llvm::BasicBlock::Create(m_.getContext(), "outputs.end", f);
      ir_.CreateCondBr(ScalarLoader::skip_outputs(ir_, cfg_.scalar, in_), done, outputs);
      ir_.SetInsertPoint(outputs);
      emit_pass(plan_.output_levels, ir_.getInt64(0), true);
      for_orders_from_1("output.order", [&](llvm::Value* k) { emit_pass(plan_.output_levels, k, false); });
      ir_.CreateBr(done);
      ir_.SetInsertPoint(done);
    }
    ir_.CreateRetVoid();
  }

 private:
  // Operand records of the groups computed in loops (one-row groups are
  // called with constant rows instead).
  void build_tables() {
    std::vector<std::uint32_t> data;
    for (const auto* levels : {&plan_.step_levels, &plan_.output_levels})
      for (const auto& level : *levels)
        for (const auto& g : level.groups) {
          offsets_[&g] = data.size();
          if (g.entries.size() < 2) continue;
          for (const auto& e : g.entries)
            for (int x : {e.w, e.a, e.b, e.c, e.slot}) data.push_back(static_cast<std::uint32_t>(x));
        }
    if (!data.empty()) table_ = constant_table(m_, data, "taylorc.compact.operands");
    if (d_.n_states > 0) {
      std::vector<std::uint32_t> der(d_.der_var.begin(), d_.der_var.end());
      der_table_ = constant_table(m_, der, "taylorc.compact.derivatives");
    }
  }

  void load_slots() {
    auto* type = llvm::ArrayType::get(real_, plan_.slots.size());
    slots_ = ir_.CreateAlloca(type, nullptr, "scalars");
    for (std::size_t i = 0; i < plan_.slots.size(); ++i) {
      const auto& s = plan_.slots[i];
      ir_.CreateStore(s.is_time ? loader_.t() : loader_.value(s.scalar), slot_ptr(ir_.getInt64(i)));
    }
  }

  llvm::Value* slot_ptr(llvm::Value* i) { return ir_.CreateInBoundsGEP(real_, slots_, i); }
  llvm::Value* row_ptr(llvm::Value* row) { return ir_.CreateInBoundsGEP(real_, tape_, ir_.CreateMul(row, stride_)); }
  llvm::Value* row_ptr(int row) { return row_ptr(ir_.getInt64(static_cast<std::uint64_t>(row))); }

  // for (i = 0; i < n; ++i) body(i), n > 0 known.
  template <class F>
  void counted_loop(std::uint64_t n, const char* name, F&& body) {
    llvm::Function* f = ir_.GetInsertBlock()->getParent();
    llvm::BasicBlock* pre = ir_.GetInsertBlock();
    llvm::BasicBlock* loop = llvm::BasicBlock::Create(m_.getContext(), name, f);
    llvm::BasicBlock* exit = llvm::BasicBlock::Create(m_.getContext(), std::string(name) + ".end", f);
    ir_.CreateBr(loop);
    ir_.SetInsertPoint(loop);
    llvm::PHINode* i = ir_.CreatePHI(ir_.getInt64Ty(), 2, "i");
    i->addIncoming(ir_.getInt64(0), pre);
    body(i);
    llvm::Value* next = ir_.CreateAdd(i, ir_.getInt64(1), "", true, true);
    i->addIncoming(next, ir_.GetInsertBlock());
    llvm::BranchInst* latch = ir_.CreateCondBr(ir_.CreateICmpULT(next, ir_.getInt64(n)), loop, exit);
    // Not unrolled: O3 would unroll these short constant-count loops and
    // double the compile time (N-body N = 30: 0.4 -> 0.8 s) for no speed.
    llvm::LLVMContext& ctx = m_.getContext();
    llvm::Metadata* disable = llvm::MDNode::get(ctx, llvm::MDString::get(ctx, "llvm.loop.unroll.disable"));
    llvm::MDNode* id = llvm::MDNode::getDistinct(ctx, {nullptr, disable});
    id->replaceOperandWith(0, id);
    latch->setMetadata(llvm::LLVMContext::MD_loop, id);
    ir_.SetInsertPoint(exit);
  }

  llvm::Value* load_field(llvm::GlobalVariable* table, llvm::Value* index) {
    llvm::Type* i32 = ir_.getInt32Ty();
    llvm::Value* v = ir_.CreateLoad(i32, ir_.CreateInBoundsGEP(i32, table, index));
    return ir_.CreateZExt(v, ir_.getInt64Ty());
  }

  // Eq. 21: (x_i)_k = (f_i)_{k-1} / k.
  void emit_state_update(llvm::Value* k) {
    if (d_.n_states == 0) return;
    llvm::Value* fk = ir_.CreateSIToFP(k, real_, "k.fp");
    llvm::Value* km1 = ir_.CreateSub(k, ir_.getInt64(1));
    counted_loop(static_cast<std::uint64_t>(d_.n_states), "states", [&](llvm::Value* i) {
      llvm::Value* der = ir_.CreateInBoundsGEP(real_, row_ptr(load_field(der_table_, i)), km1);
      llvm::Value* v = ir_.CreateFDiv(ir_.CreateLoad(real_, der), fk);
      ir_.CreateStore(v, ir_.CreateInBoundsGEP(real_, row_ptr(i), k));
    });
  }

  // for (k = 1; k <= order; ++k) body(k)
  template <class F>
  void for_orders_from_1(const char* name, F&& body) {
    llvm::Function* f = ir_.GetInsertBlock()->getParent();
    llvm::BasicBlock* pre = ir_.GetInsertBlock();
    llvm::BasicBlock* loop = llvm::BasicBlock::Create(m_.getContext(), name, f);
    llvm::BasicBlock* done = llvm::BasicBlock::Create(m_.getContext(), std::string(name) + ".end", f);
    ir_.CreateCondBr(ir_.CreateICmpSGE(order64_, ir_.getInt64(1)), loop, done);
    ir_.SetInsertPoint(loop);
    llvm::PHINode* k = ir_.CreatePHI(ir_.getInt64Ty(), 2, "k");
    k->addIncoming(ir_.getInt64(1), pre);
    body(k);
    llvm::Value* next = ir_.CreateAdd(k, ir_.getInt64(1), "k.next", true, true);
    k->addIncoming(next, ir_.GetInsertBlock());
    ir_.CreateCondBr(ir_.CreateICmpSLE(next, order64_), loop, done);
    ir_.SetInsertPoint(done);
  }

  void emit_pass(const std::vector<CompactPlan::Level>& levels, llvm::Value* k, bool zero) {
    for (const auto& level : levels) {
      for (const auto& g : level.groups) {
        set_guard(guards_[static_cast<std::size_t>(g.entries.front().w)]);
        emit_group(g, offsets_.at(&g), k, zero);
      }
      for (const auto& s : level.selections) {
        set_guard(guards_[static_cast<std::size_t>(s.row)]);
        emit_selection(s, k);
      }
    }
    set_guard({});
  }

  // What is emitted from here on runs only while g holds: one test of
  // in.branches (loaded once, at entry) per run of groups with one guard.
  void set_guard(const RowGuard& g) {
    guarded_.set(ir_, g, [&](const RowGuard& x) {
      return ir_.CreateICmpEQ(loader_.branch(x.piecewise, x.n_branches),
                              ir_.getInt32(static_cast<std::uint32_t>(x.branch)));
    });
  }

  // Without fast-math flags the routines of several rows (batch_emitter)
  // perform each row's scalar operations in its order: the same numbers.
  bool plain_double() const { return cfg_.scalar == ScalarType::Double && !cfg_.fp_contract && !cfg_.fast_math; }

  void emit_group(const CompactPlan::Group& g, std::size_t offset, llvm::Value* k, bool zero) {
    const std::size_t n = g.entries.size();
    // The operands of entry i of the group: its rows and scalar.
    auto operands = [&](llvm::Value* i) {
      llvm::Value* base = ir_.CreateAdd(ir_.getInt64(offset), ir_.CreateMul(i, ir_.getInt64(kEntryFields)));
      auto field = [&](unsigned f) { return load_field(table_, ir_.CreateAdd(base, ir_.getInt64(f))); };
      return std::array<llvm::Value*, 5>{row_ptr(field(0)), row_ptr(field(1)), row_ptr(field(2)), row_ptr(field(3)),
                                         ir_.CreateLoad(real_, slot_ptr(field(4)))};
    };
    auto constant_operands = [&](const CompactPlan::Entry& e) {
      llvm::Value* s = ir_.CreateLoad(real_, slot_ptr(ir_.getInt64(static_cast<std::uint64_t>(e.slot))));
      return std::array<llvm::Value*, 5>{row_ptr(e.w), row_ptr(e.a), row_ptr(e.b), row_ptr(e.c), s};
    };
    if (is_inline_op(g.op, zero)) {
      // An instruction or two per row: in place, not a call per row.
      CompactPolicy p(ir_, cfg_.scalar, k, zero);
      RecurrenceEmitter<CompactPolicy> rec(p);
      auto emit_row = [&](const std::array<llvm::Value*, 5>& o) { rec.emit(g.op, {o[0], o[1], o[2], o[3], o[4]}); };
      if (n == 1) emit_row(constant_operands(g.entries.front()));
      else counted_loop(n, op_name(g.op), [&](llvm::Value* i) { emit_row(operands(i)); });
      return;
    }
    llvm::Function* fn = routine(m_, cfg_, g.op, zero);
    auto call_row = [&](const std::array<llvm::Value*, 5>& o) {
      ir_.CreateCall(fn, {o[0], o[1], o[2], o[3], o[4], k});
    };
    std::size_t done = 0;
    if (plain_double() && n >= kRowsTogether) {
      // kRowsTogether rows per call: independent chains of additions side
      // by side instead of one row waiting on the adder's latency.
      llvm::Function* set = scalar_row_set_routine(m_, kRowsTogether, g.op, zero);
      const std::size_t sets = n / kRowsTogether;
      counted_loop(sets, op_name(g.op), [&](llvm::Value* i) {
        llvm::SmallVector<llvm::Value*, 4 * kRowsTogether + 2> args;
        llvm::Value* scalars = llvm::PoisonValue::get(llvm::FixedVectorType::get(real_, kRowsTogether));
        for (unsigned r = 0; r < kRowsTogether; ++r) {
          const auto o = operands(ir_.CreateAdd(ir_.CreateMul(i, ir_.getInt64(kRowsTogether)), ir_.getInt64(r)));
          args.append({o[0], o[1], o[2], o[3]});
          scalars = ir_.CreateInsertElement(scalars, o[4], ir_.getInt64(r));
        }
        args.append({scalars, k});
        ir_.CreateCall(set, args);
      });
      done = sets * kRowsTogether;
    }
    if (n - done == 1) call_row(constant_operands(g.entries[done]));
    else if (n > done && done == 0) counted_loop(n, op_name(g.op), [&](llvm::Value* i) { call_row(operands(i)); });
    else
      for (std::size_t e = done; e < n; ++e) call_row(constant_operands(g.entries[e]));
  }

  void emit_selection(const CompactPlan::Selection& s, llvm::Value* k) {
    const int n = static_cast<int>(s.args.size());
    llvm::Value* branch = loader_.branch(s.piecewise, n);
    llvm::Value* row = ir_.getInt64(static_cast<std::uint64_t>(s.args.back()));
    for (int i = n - 2; i >= 0; --i)
      row = ir_.CreateSelect(ir_.CreateICmpEQ(branch, ir_.getInt32(static_cast<std::uint32_t>(i))),
                             ir_.getInt64(static_cast<std::uint64_t>(s.args[static_cast<std::size_t>(i)])), row);
    llvm::Value* v = ir_.CreateLoad(real_, ir_.CreateInBoundsGEP(real_, row_ptr(row), k));
    ir_.CreateStore(v, ir_.CreateInBoundsGEP(real_, row_ptr(s.row), k));
  }

  llvm::Module& m_;
  const Decomposition& d_;
  const EmitConfig& cfg_;
  CompactPlan plan_;
  std::vector<RowGuard> guards_;  // per row
  GuardedEmission guarded_;
  llvm::IRBuilder<> ir_;
  llvm::Type* real_;
  llvm::Value* tape_;
  llvm::Value* order_;
  llvm::Value* in_;
  ScalarLoader loader_;
  llvm::Value* order64_ = nullptr;
  llvm::Value* stride_ = nullptr;
  llvm::Value* slots_ = nullptr;
  llvm::GlobalVariable* table_ = nullptr;
  llvm::GlobalVariable* der_table_ = nullptr;
  std::map<const CompactPlan::Group*, std::size_t> offsets_;  // into table_
};

}  // namespace

llvm::Function* emit_compact_jet(llvm::Module& m, const Decomposition& d, const EmitConfig& cfg,
                                 const InputCounts& counts, llvm::StringRef name) {
  check_inputs(d, counts);
  llvm::Function* f = declare_jet(m, cfg.scalar, name);
  CompactDriver(m, d, cfg, counts, f).emit();
  return f;
}

}  // namespace taylorc::llvm_backend
