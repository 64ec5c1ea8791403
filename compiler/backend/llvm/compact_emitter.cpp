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
    case AuxOp::LinComb: return "lin_comb";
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
  RecurrenceEmitter<CompactPolicy> rec(p, cfg.fused_multiply_add);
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

// for (i = 0; i < n; ++i) body(i), n > 0 known. Not unrolled: O3 unrolled
// these short loops, doubling the compile time for no speed.
template <class F>
void counted_loop(llvm::IRBuilder<>& ir, llvm::Value* n, const char* name, F&& body) {
  llvm::Function* f = ir.GetInsertBlock()->getParent();
  llvm::LLVMContext& ctx = ir.getContext();
  llvm::BasicBlock* pre = ir.GetInsertBlock();
  llvm::BasicBlock* loop = llvm::BasicBlock::Create(ctx, name, f);
  llvm::BasicBlock* exit = llvm::BasicBlock::Create(ctx, std::string(name) + ".end", f);
  ir.CreateBr(loop);
  ir.SetInsertPoint(loop);
  llvm::PHINode* i = ir.CreatePHI(ir.getInt64Ty(), 2, "i");
  i->addIncoming(ir.getInt64(0), pre);
  body(static_cast<llvm::Value*>(i));
  llvm::Value* next = ir.CreateAdd(i, ir.getInt64(1), "", true, true);
  i->addIncoming(next, ir.GetInsertBlock());
  llvm::BranchInst* latch = ir.CreateCondBr(ir.CreateICmpULT(next, n), loop, exit);
  llvm::Metadata* disable = llvm::MDNode::get(ctx, llvm::MDString::get(ctx, "llvm.loop.unroll.disable"));
  llvm::MDNode* id = llvm::MDNode::getDistinct(ctx, {nullptr, disable});
  id->replaceOperandWith(0, id);
  latch->setMetadata(llvm::LLVMContext::MD_loop, id);
  ir.SetInsertPoint(exit);
}

// table[index] of a u32 table, as i64.
llvm::Value* load_u32(llvm::IRBuilder<>& ir, llvm::Value* table, llvm::Value* index) {
  llvm::Value* v = ir.CreateLoad(ir.getInt32Ty(), ir.CreateInBoundsGEP(ir.getInt32Ty(), table, index));
  return ir.CreateZExt(v, ir.getInt64Ty());
}

// Entry i's field f of an operand table (u32 records of kEntryFields).
llvm::Value* table_field(llvm::IRBuilder<>& ir, llvm::Value* table, llvm::Value* i, unsigned f) {
  return load_u32(ir, table, ir.CreateAdd(ir.CreateMul(i, ir.getInt64(kEntryFields)), ir.getInt64(f)));
}

// internal void @taylorc.group.<op>.{k0,k}(ptr tape, i64 stride, ptr
// entries, i64 n, ptr scalars, i64 k): the n >= 2 rows of a group of an
// operation that is an instruction or two per row (is_inline_op), in one
// loop. In a routine of its own, not in the jet: the jet's one function
// with every row's loads and stores made GVN's memory analysis cost more
// than the rest of the compile (HORUS with wind: +18 % compile).
llvm::Function* group_routine(llvm::Module& m, const EmitConfig& cfg, AuxOp op, bool zero) {
  const std::string name = std::string("taylorc.group.") + op_name(op) + (zero ? ".k0" : ".k");
  if (llvm::Function* f = m.getFunction(name)) return f;
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  llvm::Type* i64 = llvm::Type::getInt64Ty(ctx);
  llvm::Type* real = scalar_llvm_type(ctx, cfg.scalar);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {ptr, i64, ptr, i64, ptr, i64}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::InternalLinkage, name, m);
  f->setDoesNotThrow();
  f->addFnAttr(llvm::Attribute::NoInline);
  // It touches only the tape and reads the entries and the scalars: the
  // jet's analyses need not look past its calls for the scalars' slots.
  f->setMemoryEffects(llvm::MemoryEffects::argMemOnly());
  for (unsigned a : {0u, 2u, 4u}) f->addParamAttr(a, llvm::Attribute::NoCapture);
  for (unsigned a : {2u, 4u}) f->addParamAttr(a, llvm::Attribute::ReadOnly);
  llvm::IRBuilder<> ir(llvm::BasicBlock::Create(ctx, "entry", f));
  ir.setFastMathFlags(cfg.fast_math_flags());
  llvm::Value* tape = f->getArg(0);
  llvm::Value* stride = f->getArg(1);
  llvm::Value* entries = f->getArg(2);
  llvm::Value* k = zero ? static_cast<llvm::Value*>(ir.getInt64(0)) : f->getArg(5);
  counted_loop(ir, f->getArg(3), "rows", [&](llvm::Value* i) {
    auto row = [&](unsigned field) {
      return ir.CreateInBoundsGEP(real, tape, ir.CreateMul(table_field(ir, entries, i, field), stride));
    };
    llvm::Value* s = ir.CreateLoad(real, ir.CreateInBoundsGEP(real, f->getArg(4), table_field(ir, entries, i, 4)));
    CompactPolicy p(ir, cfg.scalar, k, zero);
    RecurrenceEmitter<CompactPolicy> rec(p, cfg.fused_multiply_add);
    rec.emit(op, {row(0), row(1), row(2), row(3), s});
  });
  ir.CreateRetVoid();
  return f;
}

// The term records of LinComb rows (compact_plan.hpp): {row, slot}, row
// kScalarTerm for a scalar term (order 0 only).
constexpr unsigned kTermFields = 2;
constexpr std::uint32_t kScalarTerm = 0xffffffffu;

// internal void @taylorc.group.lin_comb.{k0,k}(ptr tape, i64 stride, ptr
// entries, i64 n, ptr scalars, i64 k, ptr table): the n LinComb rows of a
// group, a loop over the rows and in it one over each row's terms. An entry
// is {w, order-0 terms' offset, their count, higher orders' offset, count}
// (offsets into `table`, in u32s): the higher orders' list leaves out the
// scalar terms. Each term adds (row)_k * slot to a sum that starts at -0.0.
llvm::Function* lin_comb_routine(llvm::Module& m, const EmitConfig& cfg, bool zero) {
  const std::string name = std::string("taylorc.group.lin_comb") + (zero ? ".k0" : ".k");
  if (llvm::Function* f = m.getFunction(name)) return f;
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  llvm::Type* i64 = llvm::Type::getInt64Ty(ctx);
  llvm::Type* real = scalar_llvm_type(ctx, cfg.scalar);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {ptr, i64, ptr, i64, ptr, i64, ptr}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::InternalLinkage, name, m);
  f->setDoesNotThrow();
  f->addFnAttr(llvm::Attribute::NoInline);
  f->setMemoryEffects(llvm::MemoryEffects::argMemOnly());
  for (unsigned a : {0u, 2u, 4u, 6u}) f->addParamAttr(a, llvm::Attribute::NoCapture);
  for (unsigned a : {2u, 4u, 6u}) f->addParamAttr(a, llvm::Attribute::ReadOnly);
  llvm::IRBuilder<> ir(llvm::BasicBlock::Create(ctx, "entry", f));
  ir.setFastMathFlags(cfg.fast_math_flags());
  llvm::Value* tape = f->getArg(0);
  llvm::Value* stride = f->getArg(1);
  llvm::Value* entries = f->getArg(2);
  llvm::Value* scalars = f->getArg(4);
  llvm::Value* k = zero ? static_cast<llvm::Value*>(ir.getInt64(0)) : f->getArg(5);
  llvm::Value* table = f->getArg(6);
  counted_loop(ir, f->getArg(3), "rows", [&](llvm::Value* i) {
    llvm::Value* w = table_field(ir, entries, i, 0);
    llvm::Value* offset = table_field(ir, entries, i, zero ? 1 : 3);
    llvm::Value* count = table_field(ir, entries, i, zero ? 2 : 4);
    llvm::BasicBlock* pre = ir.GetInsertBlock();
    llvm::Value* minus_zero = llvm::ConstantFP::get(real, -0.0);
    llvm::PHINode* acc = nullptr;
    llvm::Value* next = nullptr;
    // Every list has a row term (the first), so count >= 1.
    counted_loop(ir, count, "terms", [&](llvm::Value* j) {
      acc = ir.CreatePHI(real, 2, "acc");
      acc->addIncoming(minus_zero, pre);
      llvm::Value* rec = ir.CreateAdd(offset, ir.CreateMul(j, ir.getInt64(kTermFields)));
      llvm::Value* row = load_u32(ir, table, rec);
      llvm::Value* s = ir.CreateLoad(
          real, ir.CreateInBoundsGEP(real, scalars, load_u32(ir, table, ir.CreateAdd(rec, ir.getInt64(1)))));
      llvm::Value* x = nullptr;
      if (zero) {
        llvm::Value* scalar_term = ir.CreateICmpEQ(row, ir.getInt64(kScalarTerm));
        llvm::Value* r = ir.CreateSelect(scalar_term, ir.getInt64(0), row);  // a row to read, unused
        llvm::Value* c = ir.CreateLoad(real, ir.CreateInBoundsGEP(real, tape, ir.CreateMul(r, stride)));
        x = ir.CreateSelect(scalar_term, s, ir.CreateFMul(c, s));
      } else {
        llvm::Value* c =
            ir.CreateLoad(real, ir.CreateInBoundsGEP(real, tape, ir.CreateAdd(ir.CreateMul(row, stride), k)));
        x = ir.CreateFMul(c, s);
      }
      next = ir.CreateFAdd(acc, x);
      acc->addIncoming(next, ir.GetInsertBlock());
    });
    ir.CreateStore(next, ir.CreateInBoundsGEP(real, tape, ir.CreateAdd(ir.CreateMul(w, stride), k)));
  });
  ir.CreateRetVoid();
  return f;
}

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
          if (g.op == AuxOp::LinComb) {
            for (const auto& e : g.entries) {
              lin_comb_entries_.push_back({&e, data.size()});
              data.resize(data.size() + kEntryFields);  // filled below
            }
            continue;
          }
          if (g.entries.size() < 2) continue;
          for (const auto& e : g.entries)
            for (int x : {e.w, e.a, e.b, e.c, e.slot}) data.push_back(static_cast<std::uint32_t>(x));
        }
    // The LinComb rows' term lists after the entries.
    for (const auto& [e, at] : lin_comb_entries_) {
      auto terms = [&](bool zero) {
        const std::size_t offset = data.size();
        for (const auto& t : e->terms)
          if (t.row >= 0 || zero) {
            data.push_back(t.row < 0 ? kScalarTerm : static_cast<std::uint32_t>(t.row));
            data.push_back(static_cast<std::uint32_t>(t.slot));
          }
        return std::pair<std::size_t, std::size_t>{offset, (data.size() - offset) / kTermFields};
      };
      bool scalar_terms = false;
      for (const auto& t : e->terms) scalar_terms = scalar_terms || t.row < 0;
      const auto k0 = terms(true);
      const auto k = scalar_terms ? terms(false) : k0;
      const std::size_t fields[] = {static_cast<std::size_t>(e->w), k0.first, k0.second, k.first, k.second};
      for (unsigned f = 0; f < kEntryFields; ++f) data[at + f] = static_cast<std::uint32_t>(fields[f]);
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
      llvm::Value* v = s.is_time ? loader_.t() : loader_.value(s.scalar);
      slot_values_.push_back(s.negate ? ir_.CreateFNeg(v) : v);
      ir_.CreateStore(slot_values_.back(), slot_ptr(ir_.getInt64(i)));
    }
  }

  llvm::Value* slot_ptr(llvm::Value* i) { return ir_.CreateInBoundsGEP(real_, slots_, i); }
  llvm::Value* row_ptr(llvm::Value* row) { return ir_.CreateInBoundsGEP(real_, tape_, ir_.CreateMul(row, stride_)); }
  llvm::Value* row_ptr(int row) { return row_ptr(ir_.getInt64(static_cast<std::uint64_t>(row))); }

  template <class F>
  void counted_loop(std::uint64_t n, const char* name, F&& body) {
    llvm_backend::counted_loop(ir_, ir_.getInt64(n), name, std::forward<F>(body));
  }

  // Eq. 21: (x_i)_k = (f_i)_{k-1} / k.
  void emit_state_update(llvm::Value* k) {
    if (d_.n_states == 0) return;
    llvm::Value* fk = ir_.CreateSIToFP(k, real_, "k.fp");
    llvm::Value* km1 = ir_.CreateSub(k, ir_.getInt64(1));
    counted_loop(static_cast<std::uint64_t>(d_.n_states), "states", [&](llvm::Value* i) {
      llvm::Value* der = ir_.CreateInBoundsGEP(real_, row_ptr(load_u32(ir_, der_table_, i)), km1);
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
  bool plain_double() const {
    return cfg_.scalar == ScalarType::Double && cfg_.fused_multiply_add && !cfg_.fp_contract && !cfg_.fast_math;
  }

  void emit_group(const CompactPlan::Group& g, std::size_t offset, llvm::Value* k, bool zero) {
    const std::size_t n = g.entries.size();
    if (g.op == AuxOp::LinComb) {
      llvm::Value* entries = ir_.CreateConstInBoundsGEP1_64(ir_.getInt32Ty(), table_, offset);
      ir_.CreateCall(lin_comb_routine(m_, cfg_, zero),
                     {tape_, stride_, entries, ir_.getInt64(n), slots_, zero ? ir_.getInt64(0) : k, table_});
      return;
    }
    llvm::Function* fn = routine(m_, cfg_, g.op, zero);
    auto call_row = [&](const CompactPlan::Entry& e) {
      // The value itself, not a load from the slots the calls are passed.
      llvm::Value* s = slot_values_[static_cast<std::size_t>(e.slot)];
      ir_.CreateCall(fn, {row_ptr(e.w), row_ptr(e.a), row_ptr(e.b), row_ptr(e.c), s, k});
    };
    if (n == 1) return call_row(g.entries.front());
    llvm::Value* entries = ir_.CreateConstInBoundsGEP1_64(ir_.getInt32Ty(), table_, offset);
    if (is_inline_op(g.op, zero)) {
      // An instruction or two per row: one call for the group's loop, not
      // a call per row.
      ir_.CreateCall(group_routine(m_, cfg_, g.op, zero),
                     {tape_, stride_, entries, ir_.getInt64(n), slots_, zero ? ir_.getInt64(0) : k});
      return;
    }
    auto operand = [&](llvm::Value* i, unsigned f) { return table_field(ir_, entries, i, f); };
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
          llvm::Value* e = ir_.CreateAdd(ir_.CreateMul(i, ir_.getInt64(kRowsTogether)), ir_.getInt64(r));
          for (unsigned f = 0; f < 4; ++f) args.push_back(row_ptr(operand(e, f)));
          scalars = ir_.CreateInsertElement(scalars, ir_.CreateLoad(real_, slot_ptr(operand(e, 4))), ir_.getInt64(r));
        }
        args.append({scalars, k});
        ir_.CreateCall(set, args);
      });
      done = sets * kRowsTogether;
    }
    if (done == 0) {
      counted_loop(n, op_name(g.op), [&](llvm::Value* i) {
        llvm::Value* s = ir_.CreateLoad(real_, slot_ptr(operand(i, 4)));
        ir_.CreateCall(
            fn, {row_ptr(operand(i, 0)), row_ptr(operand(i, 1)), row_ptr(operand(i, 2)), row_ptr(operand(i, 3)), s, k});
      });
      return;
    }
    for (std::size_t e = done; e < n; ++e) call_row(g.entries[e]);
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
  std::vector<llvm::Value*> slot_values_;  // what slots_ holds, as values
  llvm::GlobalVariable* table_ = nullptr;
  llvm::GlobalVariable* der_table_ = nullptr;
  std::map<const CompactPlan::Group*, std::size_t> offsets_;                         // into table_
  std::vector<std::pair<const CompactPlan::Entry*, std::size_t>> lin_comb_entries_;  // and where their records go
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
