#include "compiler/backend/llvm/unrolled_emitter.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "compiler/backend/llvm/optimizer.hpp"
#include "compiler/backend/llvm/recurrence_ir.hpp"

namespace taylorc::llvm_backend {

namespace {

// Rows are row numbers, orders are ints known while emitting. Coefficients
// computed in the current function are SSA values; others are loaded from
// the tape (once per function). lanes > 0 (EmitConfig::lanes): every value
// is a <lanes x double> of one coefficient of the batch's trajectories, the
// tape lane-minor, loaded and stored with the alignment of a double.
class UnrolledPolicy {
 public:
  using Row = int;
  using Index = int;

  UnrolledPolicy(llvm::IRBuilder<>& ir, ScalarType s, int n_vars, int n_states, int order_k, unsigned lanes = 0)
      : ir_(ir),
        scalar_(s),
        real_(lanes ? static_cast<llvm::Type*>(llvm::FixedVectorType::get(scalar_llvm_type(ir.getContext(), s), lanes))
                    : scalar_llvm_type(ir.getContext(), s)),
        align_(lanes ? llvm::Align(alignof(double)) : llvm::Align(8)),
        lanes_(lanes),
        stride_(order_k + 1),
        values_(cells(n_vars, order_k), nullptr),
        generation_(cells(n_vars, order_k), 0),
        computed_(cells(n_vars, order_k), false) {
    // Order 0 of the states is the caller's input.
    for (int i = 0; i < n_states; ++i) computed_[cell(i, 0)] = true;
  }

  llvm::IRBuilder<>& ir() { return ir_; }
  ScalarType scalar() const { return scalar_; }
  llvm::Type* real() const { return real_; }

  // Emission moves to another function (tape: its tape argument, or null
  // for a function without one): SSA values of the previous one are out of
  // reach.
  void begin_function(llvm::Value* tape) {
    tape_ = tape;
    ++current_;
  }

  // The code emitted until end_conditional() runs only sometimes (a branch
  // guard): its SSA values do not dominate what follows, so they are
  // forgotten there and later reads load the tape.
  void begin_conditional() { conditional_ = true; }
  void end_conditional() {
    for (std::size_t c : scoped_) generation_[c] = 0;
    scoped_.clear();
    conditional_ = false;
  }

  void set_order(int k) { k_ = k; }
  bool order_zero() const { return k_ == 0; }
  int k() const { return k_; }
  int index(int i) const { return i; }
  int add(int a, int b) const { return a + b; }
  int sub(int a, int b) const { return a - b; }
  int half(int a) const { return a / 2; }
  llvm::Value* fp(int j) const { return llvm::ConstantFP::get(real_, static_cast<double>(j)); }

  llvm::Value* coef(int r, int j) {
    const std::size_t c = cell(r, j);
    if (generation_[c] == current_) return values_[c];
    if (!computed_[c] || !tape_)
      throw std::logic_error("unrolled emitter: u" + std::to_string(r) + " order " + std::to_string(j) +
                             " read before it is computed");
    return remember(
        c, lanes_ ? ir_.CreateAlignedLoad(real_, address(r, j), align_) : ir_.CreateLoad(real_, address(r, j)));
  }
  // A coefficient given by the function's inputs (e.g. a state argument).
  void provide(int r, int j, llvm::Value* v) {
    const std::size_t c = cell(r, j);
    computed_[c] = true;
    remember(c, v);
  }
  void set(int r, llvm::Value* v) {
    const std::size_t c = cell(r, k_);
    computed_[c] = true;
    remember(c, v);
    if (tape_ && lanes_) ir_.CreateAlignedStore(v, address(r, k_), align_);
    else if (tape_) ir_.CreateStore(v, address(r, k_));
  }

  template <class F>
  llvm::Value* sum(int lo, int hi, F&& step) {
    llvm::Value* s = llvm::ConstantFP::get(real_, 0.0);
    for (int j = lo; j <= hi; ++j) s = step(s, j);
    return s;
  }
  template <class F>
  llvm::Value* if_even_k(F&& then, llvm::Value* otherwise) {
    return k_ % 2 == 0 ? then() : otherwise;
  }
  llvm::Value* if_k_is_one(llvm::Value* a, llvm::Value* b) const { return k_ == 1 ? a : b; }

 private:
  static std::size_t cells(int n_vars, int order_k) {
    return static_cast<std::size_t>(n_vars) * static_cast<std::size_t>(order_k + 1);
  }
  std::size_t cell(int r, int j) const {
    if (r < 0 || j < 0 || j >= stride_) throw std::logic_error("unrolled emitter: coefficient out of range");
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(stride_) + static_cast<std::size_t>(j);
  }
  llvm::Value* address(int r, int j) {
    return ir_.CreateConstInBoundsGEP1_64(real_, tape_, static_cast<std::uint64_t>(cell(r, j)));
  }
  llvm::Value* remember(std::size_t c, llvm::Value* v) {
    if (conditional_) scoped_.push_back(c);
    values_[c] = v;
    generation_[c] = current_;
    return v;
  }

  llvm::IRBuilder<>& ir_;
  ScalarType scalar_;
  llvm::Type* real_;
  llvm::Align align_;  // batch tapes: a double's
  unsigned lanes_;
  llvm::Value* tape_ = nullptr;
  int stride_;
  int k_ = 0;
  std::vector<llvm::Value*> values_;
  std::vector<unsigned> generation_;  // values_[c] is valid iff == current_
  std::vector<bool> computed_;
  unsigned current_ = 0;  // generation 0 is never current
  bool conditional_ = false;
  std::vector<std::size_t> scoped_;  // cells remembered since begin_conditional()
};

llvm::Value* scalar_operand(ScalarLoader& loader, const AuxVar& a, llvm::Type* real) {
  switch (a.op) {
    case AuxOp::Time: return loader.t();
    case AuxOp::Pow: return llvm::ConstantFP::get(real, a.exponent);
    case AuxOp::FromScalar:
    case AuxOp::AddScalar:
    case AuxOp::SubScalar:
    case AuxOp::ScalarSub:
    case AuxOp::MulScalar:
    case AuxOp::DivScalar:
    case AuxOp::ScalarDiv: return loader.value(a.scalar);
    default: return nullptr;
  }
}

// Order k of auxiliary row v.
void emit_row(UnrolledPolicy& p, RecurrenceEmitter<UnrolledPolicy>& rec, ScalarLoader& loader, const Decomposition& d,
              int v) {
  llvm::IRBuilder<>& ir = p.ir();
  const AuxVar& a = d.var(v);
  if (a.op == AuxOp::Select) {
    const int n = static_cast<int>(a.args.size());
    // Batch lanes blend: each lane takes its own branch's coefficient.
    llvm::Value* w = p.coef(a.args.back(), p.k());
    for (int i = n - 2; i >= 0; --i)
      w = ir.CreateSelect(loader.branch_is(a.index, n, i), p.coef(a.args[static_cast<std::size_t>(i)], p.k()), w);
    p.set(v, w);
    return;
  }
  if (a.op == AuxOp::LinComb) {
    // The terms left to right from -0.0, as the interpreter adds them.
    const bool zero = p.order_zero();
    llvm::Value* acc = llvm::ConstantFP::get(p.real(), -0.0);
    for (const LinTerm& t : a.terms) {
      if (t.var < 0 && !zero) continue;
      llvm::Value* x = t.var < 0 ? loader.value(t.scalar) : p.coef(t.var, p.k());
      if (t.scaled) x = ir.CreateFMul(x, loader.value(t.scalar));
      acc = t.negate ? ir.CreateFSub(acc, x) : ir.CreateFAdd(acc, x);
    }
    p.set(v, acc);
    return;
  }
  RowOperands<int> o = row_numbers(d, v);
  o.scalar = scalar_operand(loader, a, p.real());
  rec.emit(a.op, o);
}

bool computed_by_partner(AuxOp op) { return op == AuxOp::Cos || op == AuxOp::Cosh; }

// The jet as a sequence of segment functions, each called from the jet.
class SegmentedJet {
 public:
  SegmentedJet(llvm::Module& m, const Decomposition& d, const EmitConfig& cfg, const InputCounts& counts, int order_k,
               llvm::Function* jet)
      : m_(m),
        d_(d),
        cfg_(cfg),
        counts_(counts),
        order_k_(order_k),
        jet_(jet),
        guards_(row_guards(d)),
        calls_(llvm::BasicBlock::Create(m.getContext(), "entry", jet)),
        head_(m.getContext()),
        body_(m.getContext()),
        p_(body_, cfg.scalar, d.n_vars(), d.n_states, order_k, cfg.lanes),
        rec_(p_, cfg.fused_multiply_add) {
    head_.setFastMathFlags(cfg.fast_math_flags());
    body_.setFastMathFlags(cfg.fast_math_flags());
  }

  void emit() {
    begin_segment();
    for (int k = 0; k <= order_k_; ++k) {
      p_.set_order(k);
      // Eq. 21: (x)_k = (f)_{k-1} / k.
      for (int i = 0; k > 0 && i < d_.n_states; ++i) {
        make_room(row_cost(d_, i, k));
        set_guard({});
        p_.set(i, body_.CreateFDiv(p_.coef(d_.der_var[static_cast<std::size_t>(i)], k - 1), p_.fp(k)));
      }
      emit_rows(d_.n_states, d_.n_step_vars);
    }
    end_segment();
    if (d_.n_step_vars < d_.n_vars()) emit_output_rows();
    calls_.CreateRetVoid();
    // A single segment may be inlined into the jet.
    if (segments_.size() == 1) segments_.front()->removeFnAttr(llvm::Attribute::NoInline);
  }

 private:
  // Order k of rows [first, last).
  void emit_rows(int first, int last) {
    for (int v = first; v < last; ++v) {
      if (computed_by_partner(d_.var(v).op)) continue;
      make_room(row_cost(d_, v, p_.k()));
      set_guard(guards_[static_cast<std::size_t>(v)]);
      emit_row(p_, rec_, *loader_, d_, v);
    }
  }

  // The rows only outputs need (after every step row, all orders), in their
  // own segments, skipped when StepInputs::skip_outputs is set.
  void emit_output_rows() {
    llvm::LLVMContext& ctx = m_.getContext();
    auto* outputs = llvm::BasicBlock::Create(ctx, "outputs", jet_);
    auto* done = llvm::BasicBlock::Create(ctx, "done", jet_);
    calls_.CreateCondBr(ScalarLoader::skip_outputs(calls_, cfg_.scalar, jet_->getArg(2), cfg_.lanes), done, outputs);
    calls_.SetInsertPoint(outputs);
    begin_segment();
    for (int k = 0; k <= order_k_; ++k) {
      p_.set_order(k);
      emit_rows(d_.n_step_vars, d_.n_vars());
    }
    end_segment();
    calls_.CreateBr(done);
    calls_.SetInsertPoint(done);
  }

  void make_room(double cost) {
    if (used_ > 0.0 && used_ + cost > kSegmentCost) {
      end_segment();
      begin_segment();
    }
    used_ += cost;
  }

  // internal void @<jet>.part<N>(ptr noalias tape, ptr noalias in)
  void begin_segment() {
    llvm::LLVMContext& ctx = m_.getContext();
    llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
    auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {ptr, ptr}, false);
    auto* f = llvm::Function::Create(type, llvm::Function::InternalLinkage,
                                     jet_->getName() + ".part" + std::to_string(segments_.size()), m_);
    f->setDoesNotThrow();
    f->addFnAttr(llvm::Attribute::NoInline);
    f->addFnAttr(kQuickOptimiseAttr);
    f->addParamAttr(0, llvm::Attribute::NoAlias);
    f->addParamAttr(1, llvm::Attribute::NoAlias);
    segments_.push_back(f);
    calls_.CreateCall(f, {jet_->getArg(0), jet_->getArg(2)});

    // Inputs are loaded in the entry block, which dominates every row, also
    // those in guarded blocks.
    head_.SetInsertPoint(llvm::BasicBlock::Create(ctx, "entry", f));
    loader_.emplace(head_, cfg_.scalar, ScalarLoader::from_step_inputs(head_, cfg_.scalar, f->getArg(1), cfg_.lanes),
                    counts_, cfg_.lanes);
    rows_ = llvm::BasicBlock::Create(ctx, "rows", f);
    body_.SetInsertPoint(rows_);
    p_.begin_function(f->getArg(0));
    used_ = 0.0;
  }

  void end_segment() {
    set_guard({});
    body_.CreateRetVoid();
    head_.CreateBr(rows_);
  }

  // Rows emitted from here on are computed only while g holds
  // (`if (in.branches[p] == b)`, one block per run of rows with one guard;
  // batch lanes: while some lane is in that branch).
  void set_guard(const RowGuard& g) {
    if (g == guard_) return;
    if (guard_.active()) {
      body_.CreateBr(guard_end_);
      body_.SetInsertPoint(guard_end_);
      p_.end_conditional();
    }
    guard_ = g;
    if (!g.active()) return;
    llvm::LLVMContext& ctx = m_.getContext();
    llvm::Function* f = body_.GetInsertBlock()->getParent();
    const std::string name = "branch" + std::to_string(g.piecewise) + "." + std::to_string(g.branch);
    auto* then = llvm::BasicBlock::Create(ctx, name, f);
    guard_end_ = llvm::BasicBlock::Create(ctx, name + ".end", f);
    llvm::Value* active = loader_->branch_is(g.piecewise, g.n_branches, g.branch);
    if (cfg_.lanes) active = body_.CreateOrReduce(active);
    body_.CreateCondBr(active, then, guard_end_);
    body_.SetInsertPoint(then);
    p_.begin_conditional();
  }

  llvm::Module& m_;
  const Decomposition& d_;
  const EmitConfig& cfg_;
  const InputCounts& counts_;
  int order_k_;
  llvm::Function* jet_;
  std::vector<RowGuard> guards_;      // per row
  llvm::IRBuilder<> calls_;           // in the jet: one call per segment
  llvm::IRBuilder<> head_;            // the current segment's entry block: input loads
  llvm::IRBuilder<> body_;            // in the current segment
  llvm::BasicBlock* rows_ = nullptr;  // the first block after the entry block
  RowGuard guard_;                    // the guard of the block body_ emits into
  llvm::BasicBlock* guard_end_ = nullptr;
  UnrolledPolicy p_;
  RecurrenceEmitter<UnrolledPolicy> rec_;
  std::optional<ScalarLoader> loader_;
  std::vector<llvm::Function*> segments_;
  double used_ = 0.0;
};

// Order 0 of every auxiliary row of d, all in SSA values (no tape), then
// out[i] = output i. `states`: the states' values (null if d has none).
void emit_order_zero(llvm::IRBuilder<>& ir, const EmitConfig& cfg, ScalarLoader& loader, const Decomposition& d,
                     llvm::Value* states, llvm::Value* out) {
  llvm::Type* real = scalar_llvm_type(ir.getContext(), cfg.scalar);
  UnrolledPolicy p(ir, cfg.scalar, d.n_vars(), d.n_states, 0);
  RecurrenceEmitter<UnrolledPolicy> rec(p, cfg.fused_multiply_add);
  p.begin_function(nullptr);
  for (int i = 0; i < d.n_states; ++i)
    p.provide(i, 0, ir.CreateLoad(real, ir.CreateConstInBoundsGEP1_64(real, states, static_cast<std::uint64_t>(i))));
  for (int v = d.n_states; v < d.n_vars(); ++v)
    if (!computed_by_partner(d.var(v).op)) emit_row(p, rec, loader, d, v);
  for (std::size_t i = 0; i < d.output_var.size(); ++i)
    ir.CreateStore(p.coef(d.output_var[i], 0), ir.CreateConstInBoundsGEP1_64(real, out, i));
}

}  // namespace

llvm::Function* emit_unrolled_jet(llvm::Module& m, const Decomposition& d, const EmitConfig& cfg,
                                  const InputCounts& counts, int order_k, llvm::StringRef name) {
  check_inputs(d, counts);
  llvm::Function* f = declare_jet(m, cfg.scalar, name);
  SegmentedJet(m, d, cfg, counts, order_k, f).emit();
  return f;
}

llvm::Function* emit_initial_state(llvm::Module& m, const Decomposition& initial, const EmitConfig& cfg,
                                   const InputCounts& counts, llvm::StringRef name) {
  check_inputs(initial, counts);
  llvm::Function* f = declare_initial_state(m, name);
  llvm::IRBuilder<> ir(llvm::BasicBlock::Create(m.getContext(), "entry", f));
  ir.setFastMathFlags(cfg.fast_math_flags());
  // As the interpreter: t = 0, default modes, no tables or branches yet.
  ScalarLoader::Sources src;
  src.t = llvm::ConstantFP::get(scalar_llvm_type(m.getContext(), cfg.scalar), 0.0);
  src.params = f->getArg(0);
  src.modes = f->getArg(1);
  ScalarLoader loader(ir, cfg.scalar, src, counts);
  emit_order_zero(ir, cfg, loader, initial, nullptr, f->getArg(2));
  ir.CreateRetVoid();
  return f;
}

llvm::Function* emit_action_values(llvm::Module& m, const Decomposition& actions, const EmitConfig& cfg,
                                   const InputCounts& counts, llvm::StringRef name) {
  check_inputs(actions, counts);
  llvm::Function* f = declare_action_values(m, cfg.scalar, name);
  llvm::IRBuilder<> ir(llvm::BasicBlock::Create(m.getContext(), "entry", f));
  ir.setFastMathFlags(cfg.fast_math_flags());
  ScalarLoader loader(ir, cfg.scalar, ScalarLoader::from_step_inputs(ir, cfg.scalar, f->getArg(1)), counts);
  emit_order_zero(ir, cfg, loader, actions, f->getArg(0), f->getArg(2));
  ir.CreateRetVoid();
  return f;
}

double row_cost(const Decomposition& d, int v, int k) {
  if (v < d.n_states) return 1.0;
  const double terms = k + 1.0;
  switch (d.var(v).op) {
    case AuxOp::Mul:
    case AuxOp::Div:
    case AuxOp::ScalarDiv:
    case AuxOp::Pow:
    case AuxOp::Exp:
    case AuxOp::Log:
    case AuxOp::Asin:
    case AuxOp::Acos:
    case AuxOp::Atan: return terms;
    case AuxOp::Square:
    case AuxOp::Sqrt: return terms / 2.0;
    case AuxOp::Sin:
    case AuxOp::Sinh: return 2.0 * terms;
    case AuxOp::Atan2: return 3.0 * terms;
    case AuxOp::Cos:
    case AuxOp::Cosh: return 0.0;
    case AuxOp::LinComb: {  // as the chain it replaces: an operation per term after the first
      double ops = -1.0;
      for (const LinTerm& t : d.var(v).terms) ops += t.scaled ? 2.0 : 1.0;
      return ops;
    }
    default: return 1.0;
  }
}

double unrolled_cost(const Decomposition& d, int order_k) {
  double cost = 0.0;
  for (int k = 0; k <= order_k; ++k)
    for (int v = 0; v < d.n_vars(); ++v) cost += row_cost(d, v, k);
  return cost;
}

}  // namespace taylorc::llvm_backend
