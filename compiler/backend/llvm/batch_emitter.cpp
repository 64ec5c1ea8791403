#include "compiler/backend/llvm/batch_emitter.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <llvm/IR/IRBuilder.h>

#include "compiler/backend/llvm/compact_plan.hpp"
#include "compiler/backend/llvm/compact_policy.hpp"
#include "compiler/backend/llvm/recurrence_ir.hpp"
#include "compiler/source/diagnostic.hpp"
#include "runtime/kernel/batch_kernel.hpp"

namespace taylorc::llvm_backend {

namespace {

// BatchInputs<double> as IR: five pointers, then skip_outputs.
static_assert(offsetof(BatchInputs<double>, skip_outputs) == 5 * sizeof(void*));
enum BatchField : unsigned { kBatchT = 0, kBatchParams, kBatchModes, kBatchSegments, kBatchBranches, kBatchSkip };

// The tape and inputs are arrays of double: vectors load and store with
// the alignment of a double.
const llvm::Align kAlign(alignof(double));

// internal void @taylorc.lanes.<op>.{k0,k}(ptr w, ptr a, ptr b, ptr c, <W x double> s, i64 k)
llvm::Function* lane_routine(llvm::Module& m, llvm::Type* vec, AuxOp op, bool zero) {
  const std::string name = "taylorc.lanes." + std::to_string(static_cast<int>(op)) + (zero ? ".k0" : ".k");
  if (llvm::Function* f = m.getFunction(name)) return f;
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx),
                                       {ptr, ptr, ptr, ptr, vec, llvm::Type::getInt64Ty(ctx)}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::InternalLinkage, name, m);
  f->setDoesNotThrow();
  f->addFnAttr(llvm::Attribute::NoInline);  // shared by every row of the operation
  llvm::IRBuilder<> ir(llvm::BasicBlock::Create(ctx, "entry", f));
  llvm::Value* k = zero ? static_cast<llvm::Value*>(ir.getInt64(0)) : f->getArg(5);
  CompactPolicy p(ir, ScalarType::Double, k, zero, llvm::cast<llvm::FixedVectorType>(vec)->getNumElements());
  RecurrenceEmitter<CompactPolicy> rec(p);
  rec.emit(op, {f->getArg(0), f->getArg(1), f->getArg(2), f->getArg(3), f->getArg(4)});
  ir.CreateRetVoid();
  return f;
}

// R rows of one group computed together, on <R W x double>: lanes
// rW..rW+W-1 are row r's trajectories. The sums of the recurrences are
// chains of dependent additions (in the scalar order, for bit-identical
// lanes), so a routine on one row waits on the adder's latency; R
// independent rows in one wider vector run R chains at once (the HORUS
// batch jet at W = 4: 2.4x the scalar jet's speed per trajectory with
// one row per call, see docs/batch.md). Every lane still performs exactly
// its scalar operations.
constexpr unsigned kMaxRowsTogether = 4;
// At most 16 doubles (four AVX2 registers) per value: Kepler's jets at 8
// (two registers) were no faster, within the noise (docs/batch.md).
constexpr unsigned kMaxDoublesTogether = 16;

struct RowSet {
  std::array<llvm::Value*, kMaxRowsTogether> row{};
};

class RowSetPolicy : public CompactPolicy {
 public:
  using Row = RowSet;

  RowSetPolicy(llvm::IRBuilder<>& ir, llvm::Value* k, bool zero, unsigned width, unsigned rows)
      : CompactPolicy(ir, ScalarType::Double, k, zero, rows * width),
        ir_(ir),
        one_(llvm::FixedVectorType::get(ir.getDoubleTy(), width)),
        width_(width),
        rows_(rows) {}

  llvm::Value* coef(const RowSet& r, llvm::Value* j) {
    llvm::SmallVector<llvm::Value*, kMaxRowsTogether> parts;
    for (unsigned i = 0; i < rows_; ++i)
      parts.push_back(ir_.CreateAlignedLoad(one_, ir_.CreateInBoundsGEP(one_, r.row[i], j), kAlign));
    return concat(ir_, parts);
  }
  void set(const RowSet& r, llvm::Value* v) {
    for (unsigned i = 0; i < rows_; ++i)
      ir_.CreateAlignedStore(ir_.CreateShuffleVector(v, v, lane_range(i * width_, width_)),
                             ir_.CreateInBoundsGEP(one_, r.row[i], k()), kAlign);
  }

  static llvm::SmallVector<int, 32> lane_range(unsigned first, unsigned n) {
    llvm::SmallVector<int, 32> m;
    for (unsigned i = 0; i < n; ++i) m.push_back(static_cast<int>(first + i));
    return m;
  }
  // Equal vectors side by side (a power-of-two count).
  static llvm::Value* concat(llvm::IRBuilder<>& ir, llvm::ArrayRef<llvm::Value*> vectors) {
    std::vector<llvm::Value*> parts(vectors.begin(), vectors.end());
    while (parts.size() > 1) {
      const unsigned n = llvm::cast<llvm::FixedVectorType>(parts[0]->getType())->getNumElements();
      std::vector<llvm::Value*> next;
      for (std::size_t i = 0; i + 1 < parts.size(); i += 2)
        next.push_back(ir.CreateShuffleVector(parts[i], parts[i + 1], lane_range(0, 2 * n)));
      parts = std::move(next);
    }
    return parts.front();
  }

 private:
  llvm::IRBuilder<>& ir_;
  llvm::Type* one_;
  unsigned width_, rows_;
};

// Rows per routine call at lane width W: R W <= kMaxDoublesTogether, at
// most kMaxRowsTogether.
unsigned rows_together(int width) {
  unsigned r = kMaxRowsTogether;
  while (r > 1 && r * static_cast<unsigned>(width) > kMaxDoublesTogether) r /= 2;
  return r;
}

// internal void @taylorc.lanes<R>.<op>.{k0,k}(ptr w_0, a_0, b_0, c_0, ...,
//     w_{R-1}, a_{R-1}, b_{R-1}, c_{R-1}, <R W x double> s, i64 k)
llvm::Function* row_set_routine(llvm::Module& m, unsigned width, unsigned rows, AuxOp op, bool zero) {
  const std::string name =
      "taylorc.lanes" + std::to_string(rows) + "." + std::to_string(static_cast<int>(op)) + (zero ? ".k0" : ".k");
  if (llvm::Function* f = m.getFunction(name)) return f;
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  llvm::SmallVector<llvm::Type*, 20> params(4 * rows, ptr);
  params.push_back(llvm::FixedVectorType::get(llvm::Type::getDoubleTy(ctx), rows * width));
  params.push_back(llvm::Type::getInt64Ty(ctx));
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), params, false);
  auto* f = llvm::Function::Create(type, llvm::Function::InternalLinkage, name, m);
  f->setDoesNotThrow();
  f->addFnAttr(llvm::Attribute::NoInline);  // shared by every row of the operation
  llvm::IRBuilder<> ir(llvm::BasicBlock::Create(ctx, "entry", f));
  llvm::Value* k = zero ? static_cast<llvm::Value*>(ir.getInt64(0)) : f->getArg(4 * rows + 1);
  RowSetPolicy p(ir, k, zero, width, rows);
  RecurrenceEmitter<RowSetPolicy> rec(p);
  RowOperands<RowSet> o;
  for (unsigned i = 0; i < rows; ++i) {
    o.w.row[i] = f->getArg(4 * i);
    o.a.row[i] = f->getArg(4 * i + 1);
    o.b.row[i] = f->getArg(4 * i + 2);
    o.c.row[i] = f->getArg(4 * i + 3);
  }
  o.scalar = f->getArg(4 * rows);
  rec.emit(op, o);
  ir.CreateRetVoid();
  return f;
}

// Operations whose coefficient is a vector instruction or two at every
// order (no convolution, no library call): emitted inline, where a call of
// the shared routine would cost more than the operation (the profile of a
// HORUS campaign: about half of its rows are of these kinds).
bool inline_op(AuxOp op, bool zero) {
  switch (op) {
    case AuxOp::Time:
    case AuxOp::FromScalar:
    case AuxOp::Neg:
    case AuxOp::Add:
    case AuxOp::Sub:
    case AuxOp::Scale:  // rows with another row
    case AuxOp::AddScalar:
    case AuxOp::SubScalar:
    case AuxOp::ScalarSub:
    case AuxOp::MulScalar:
    case AuxOp::DivScalar: return true;   // rows with a scalar
    case AuxOp::AngleWrap: return !zero;  // order 0 calls atan2, sin and cos
    default: return false;
  }
}

class BatchDriver {
 public:
  BatchDriver(llvm::Module& m, const Decomposition& d, int width, llvm::Function* f)
      : m_(m),
        d_(d),
        width_(width),
        plan_(plan_compact(d)),
        guards_(row_guards(d)),
        ir_(llvm::BasicBlock::Create(m.getContext(), "entry", f)),
        vec_(llvm::FixedVectorType::get(ir_.getDoubleTy(), static_cast<unsigned>(width))),
        tape_(f->getArg(0)),
        order_(f->getArg(1)),
        in_(f->getArg(2)) {}

  void emit() {
    load_inputs();
    llvm::Value* order64 = ir_.CreateSExt(order_, ir_.getInt64Ty(), "order64");
    stride_ = ir_.CreateAdd(order64, ir_.getInt64(1), "stride");
    emit_pass(plan_.step_levels, ir_.getInt64(0), true);
    for_orders_from_1(order64, "order", [&](llvm::Value* k) {
      emit_state_update(k);
      emit_pass(plan_.step_levels, k, false);
    });
    if (!plan_.output_levels.empty()) {
      llvm::Function* f = ir_.GetInsertBlock()->getParent();
      auto* outputs = llvm::BasicBlock::Create(m_.getContext(), "outputs", f);
      auto* done = llvm::BasicBlock::Create(m_.getContext(), "outputs.end", f);
      ir_.CreateCondBr(ir_.CreateICmpNE(field(kBatchSkip, ir_.getInt32Ty()), ir_.getInt32(0)), done, outputs);
      ir_.SetInsertPoint(outputs);
      emit_pass(plan_.output_levels, ir_.getInt64(0), true);
      for_orders_from_1(order64, "output.order", [&](llvm::Value* k) { emit_pass(plan_.output_levels, k, false); });
      ir_.CreateBr(done);
      ir_.SetInsertPoint(done);
    }
    ir_.CreateRetVoid();
  }

 private:
  llvm::StructType* inputs_type() {
    llvm::Type* ptr = llvm::PointerType::getUnqual(m_.getContext());
    return llvm::StructType::get(m_.getContext(), {ptr, ptr, ptr, ptr, ptr, ir_.getInt32Ty()});
  }
  llvm::Value* field(unsigned f, llvm::Type* type) {
    return ir_.CreateLoad(type, ir_.CreateStructGEP(inputs_type(), in_, f));
  }
  // Lanes of input `index` of a lane-minor array: one vector.
  llvm::Value* lanes(llvm::Value* base, int index, llvm::Type* type) {
    llvm::Type* element = type->getScalarType();
    llvm::Value* p = ir_.CreateConstInBoundsGEP1_64(element, base, static_cast<std::uint64_t>(index) * width_);
    return ir_.CreateAlignedLoad(type, p, llvm::Align(element->getScalarSizeInBits() / 8));
  }
  llvm::Value* scalar_lanes(llvm::Value* base, const Scalar& s) {
    if (s.kind == Scalar::Kind::Const) {
      llvm::Constant* c = llvm::ConstantFP::get(vec_, s.value);
      return s.reciprocal ? ir_.CreateFDiv(llvm::ConstantFP::get(vec_, 1.0), c) : c;
    }
    return lanes(base, s.index, vec_);
  }

  // Scalars and branches, loaded once in the entry block.
  void load_inputs() {
    llvm::Type* ptr = llvm::PointerType::getUnqual(m_.getContext());
    llvm::Value* t = field(kBatchT, ptr);
    llvm::Value* params = field(kBatchParams, ptr);
    llvm::Value* modes = field(kBatchModes, ptr);
    llvm::Value* segments = field(kBatchSegments, ptr);
    for (const auto& s : plan_.slots) {
      if (s.is_time) {
        slots_.push_back(lanes(t, 0, vec_));
        continue;
      }
      llvm::Value* base = s.scalar.kind == Scalar::Kind::Param  ? params
                          : s.scalar.kind == Scalar::Kind::Mode ? modes
                                                                : segments;
      llvm::Value* v = scalar_lanes(base, s.scalar);
      slots_.push_back(s.negate ? ir_.CreateFNeg(v) : v);
    }
    llvm::Value* branches = field(kBatchBranches, ptr);
    auto* ivec = llvm::FixedVectorType::get(ir_.getInt32Ty(), static_cast<unsigned>(width_));
    auto load_branch = [&](int p, int n) {
      if (branch_.count(p)) return;
      // Out-of-range branches select the last one (as the scalar JIT).
      llvm::Value* b = lanes(branches, p, ivec);
      llvm::Value* last =
          ir_.CreateVectorSplat(static_cast<unsigned>(width_), ir_.getInt32(static_cast<std::uint32_t>(n - 1)));
      branch_[p] = ir_.CreateSelect(ir_.CreateICmpULT(b, last), b, last);
    };
    for (const auto* levels : {&plan_.step_levels, &plan_.output_levels})
      for (const auto& level : *levels)
        for (const auto& s : level.selections) load_branch(s.piecewise, static_cast<int>(s.args.size()));
    for (const RowGuard& g : guards_)
      if (g.active()) load_branch(g.piecewise, g.n_branches);
  }

  llvm::Value* row_ptr(llvm::Value* row) { return ir_.CreateInBoundsGEP(vec_, tape_, ir_.CreateMul(row, stride_)); }
  llvm::Value* row_ptr(int row) { return row_ptr(ir_.getInt64(static_cast<std::uint64_t>(row))); }
  llvm::Value* load(int row, llvm::Value* k) {
    return ir_.CreateAlignedLoad(vec_, ir_.CreateInBoundsGEP(vec_, row_ptr(row), k), kAlign);
  }
  void store(int row, llvm::Value* k, llvm::Value* v) {
    ir_.CreateAlignedStore(v, ir_.CreateInBoundsGEP(vec_, row_ptr(row), k), kAlign);
  }
  llvm::Value* lane_mask(int piecewise, int branch) {
    llvm::Value* b =
        ir_.CreateVectorSplat(static_cast<unsigned>(width_), ir_.getInt32(static_cast<std::uint32_t>(branch)));
    return ir_.CreateICmpEQ(branch_.at(piecewise), b);
  }

  // Eq. 21: (x_i)_k = (f_i)_{k-1} / k.
  void emit_state_update(llvm::Value* k) {
    llvm::Value* fk = ir_.CreateVectorSplat(static_cast<unsigned>(width_), ir_.CreateSIToFP(k, ir_.getDoubleTy()));
    llvm::Value* km1 = ir_.CreateSub(k, ir_.getInt64(1));
    for (int i = 0; i < d_.n_states; ++i)
      store(i, k, ir_.CreateFDiv(load(d_.der_var[static_cast<std::size_t>(i)], km1), fk));
  }

  template <class F>
  void for_orders_from_1(llvm::Value* order64, const char* name, F&& body) {
    llvm::Function* f = ir_.GetInsertBlock()->getParent();
    llvm::BasicBlock* pre = ir_.GetInsertBlock();
    auto* loop = llvm::BasicBlock::Create(m_.getContext(), name, f);
    auto* done = llvm::BasicBlock::Create(m_.getContext(), std::string(name) + ".end", f);
    ir_.CreateCondBr(ir_.CreateICmpSGE(order64, ir_.getInt64(1)), loop, done);
    ir_.SetInsertPoint(loop);
    llvm::PHINode* k = ir_.CreatePHI(ir_.getInt64Ty(), 2, "k");
    k->addIncoming(ir_.getInt64(1), pre);
    body(k);
    llvm::Value* next = ir_.CreateAdd(k, ir_.getInt64(1), "k.next", true, true);
    k->addIncoming(next, ir_.GetInsertBlock());
    ir_.CreateCondBr(ir_.CreateICmpSLE(next, order64), loop, done);
    ir_.SetInsertPoint(done);
  }

  void emit_pass(const std::vector<CompactPlan::Level>& levels, llvm::Value* k, bool zero) {
    for (const auto& level : levels) {
      for (const auto& g : level.groups) {
        set_guard(guards_[static_cast<std::size_t>(g.entries.front().w)]);
        if (g.op == AuxOp::LinComb) {
          for (const auto& e : g.entries) emit_lin_comb(e, k, zero);
          continue;
        }
        if (inline_op(g.op, zero)) {
          // One or two vector instructions: in place, not a call per row.
          CompactPolicy p(ir_, ScalarType::Double, k, zero, static_cast<unsigned>(width_));
          RecurrenceEmitter<CompactPolicy> rec(p);
          for (const auto& e : g.entries)
            rec.emit(g.op, {row_ptr(e.w), row_ptr(e.a), row_ptr(e.b), row_ptr(e.c),
                            slots_[static_cast<std::size_t>(e.slot)]});
          continue;
        }
        // Rows R at a time (RowSetPolicy), the last ones fewer at a time.
        const std::size_t n = g.entries.size();
        for (std::size_t i = 0; i < n;) {
          unsigned r = rows_together(width_);
          while (r > 1 && i + r > n) r /= 2;
          llvm::SmallVector<llvm::Value*, 20> args;
          llvm::SmallVector<llvm::Value*, kMaxRowsTogether> slots;
          for (std::size_t e = i; e < i + r; ++e) {
            const auto& x = g.entries[e];
            for (int row : {x.w, x.a, x.b, x.c}) args.push_back(row_ptr(row));
            slots.push_back(slots_[static_cast<std::size_t>(x.slot)]);
          }
          args.push_back(RowSetPolicy::concat(ir_, slots));
          args.push_back(k);
          ir_.CreateCall(r == 1 ? lane_routine(m_, vec_, g.op, zero)
                                : row_set_routine(m_, static_cast<unsigned>(width_), r, g.op, zero),
                         args);
          i += r;
        }
      }
      for (const auto& s : level.selections) {
        set_guard(guards_[static_cast<std::size_t>(s.row)]);
        emit_selection(s, k);
      }
    }
    set_guard({});
  }

  // A LinComb row in place: the terms' signed products summed from -0.0
  // (compact_plan.hpp), a vector multiply and add per term.
  void emit_lin_comb(const CompactPlan::Entry& e, llvm::Value* k, bool zero) {
    llvm::Value* acc = llvm::ConstantFP::get(vec_, -0.0);
    for (const auto& t : e.terms) {
      if (t.row < 0 && !zero) continue;
      llvm::Value* s = slots_[static_cast<std::size_t>(t.slot)];
      acc = ir_.CreateFAdd(acc, t.row < 0 ? s : ir_.CreateFMul(load(t.row, k), s));
    }
    store(e.w, k, acc);
  }

  // From here on, code runs only while some lane is in g's branch.
  void set_guard(const RowGuard& g) {
    guarded_.set(ir_, g, [&](const RowGuard& x) { return ir_.CreateOrReduce(lane_mask(x.piecewise, x.branch)); });
  }

  // Blend: every branch's coefficient, each lane takes its own.
  void emit_selection(const CompactPlan::Selection& s, llvm::Value* k) {
    const int n = static_cast<int>(s.args.size());
    llvm::Value* v = load(s.args.back(), k);
    for (int i = n - 2; i >= 0; --i)
      v = ir_.CreateSelect(lane_mask(s.piecewise, i), load(s.args[static_cast<std::size_t>(i)], k), v);
    store(s.row, k, v);
  }

  llvm::Module& m_;
  const Decomposition& d_;
  int width_;
  CompactPlan plan_;
  std::vector<RowGuard> guards_;
  GuardedEmission guarded_;
  llvm::IRBuilder<> ir_;
  llvm::Type* vec_;
  llvm::Value* tape_;
  llvm::Value* order_;
  llvm::Value* in_;
  llvm::Value* stride_ = nullptr;
  std::vector<llvm::Value*> slots_;
  std::map<int, llvm::Value*> branch_;  // piecewise -> lanes' branches
};

}  // namespace

llvm::Function* emit_batch_jet(llvm::Module& m, const Decomposition& d, int width, const InputCounts& counts) {
  if (width < 1 || width > 16) throw CompileError("taylorc: LLVM backend: batch width must be 1 to 16");
  check_inputs(d, counts);
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {ptr, llvm::Type::getInt32Ty(ctx), ptr}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, kBatchJetSymbol, m);
  f->setDoesNotThrow();
  f->addParamAttr(0, llvm::Attribute::NoAlias);
  f->addParamAttr(2, llvm::Attribute::NoAlias);
  BatchDriver(m, d, width, f).emit();
  return f;
}

llvm::Function* scalar_row_set_routine(llvm::Module& m, unsigned rows, AuxOp op, bool zero) {
  return row_set_routine(m, 1, rows, op, zero);
}

bool is_inline_op(AuxOp op, bool zero) { return inline_op(op, zero); }

}  // namespace taylorc::llvm_backend
