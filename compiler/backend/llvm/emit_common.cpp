#include "compiler/backend/llvm/emit_common.hpp"

#include <cstddef>
#include <string>

#include "compiler/source/diagnostic.hpp"
#include "runtime/kernel/batch_kernel.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc::llvm_backend {

namespace {

[[noreturn]] void bad_input(const std::string& what) {
  throw CompileError("taylorc: LLVM backend: malformed decomposition: " + what);
}

// "u<v>", built by appending: GCC 12 warns (-Wrestrict, a false positive)
// about "u" + std::to_string(v).
std::string row_label(int v) {
  std::string s = "u";
  s += std::to_string(v);
  return s;
}

// BatchInputs<double> as IR: five pointers (t is the lanes' array), then
// skip_outputs.
static_assert(offsetof(BatchInputs<double>, skip_outputs) == 5 * sizeof(void*));
llvm::StructType* batch_inputs_type(llvm::LLVMContext& ctx) {
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  return llvm::StructType::get(ctx, {ptr, ptr, ptr, ptr, ptr, llvm::Type::getInt32Ty(ctx)});
}

// The lanes of element `index` of a lane-minor array of `element`s, aligned
// as one element (the arrays are plain arrays of doubles and ints).
llvm::Value* load_lanes(llvm::IRBuilder<>& ir, llvm::Type* element, llvm::Value* base, int index, unsigned lanes) {
  llvm::Value* p = ir.CreateConstInBoundsGEP1_64(element, base, static_cast<std::uint64_t>(index) * lanes);
  return ir.CreateAlignedLoad(llvm::FixedVectorType::get(element, lanes), p,
                              llvm::Align(element->getScalarSizeInBits() / 8));
}

void mark_pointer_args(llvm::Function* f, std::initializer_list<unsigned> noalias) {
  f->setDoesNotThrow();
  for (unsigned i : noalias) f->addParamAttr(i, llvm::Attribute::NoAlias);
}

}  // namespace

llvm::FastMathFlags EmitConfig::fast_math_flags() const {
  llvm::FastMathFlags f;
  if (fp_contract || fast_math) f.setAllowContract();
  if (fast_math) {
    // Everything but nnan/ninf: non-finite values must stay detectable.
    f.setAllowReassoc();
    f.setNoSignedZeros();
    f.setAllowReciprocal();
    f.setApproxFunc();
  }
  return f;
}

llvm::Function* declare_jet(llvm::Module& m, ScalarType s, llvm::StringRef name) {
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  step_inputs_type(m, s);  // checks the layout once per module
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {ptr, llvm::Type::getInt32Ty(ctx), ptr}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, name, m);
  f->getArg(0)->setName("tape");
  f->getArg(1)->setName("order");
  f->getArg(2)->setName("in");
  mark_pointer_args(f, {0, 2});
  return f;
}

llvm::Function* declare_initial_state(llvm::Module& m, llvm::StringRef name) {
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {ptr, ptr, ptr}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, name, m);
  f->getArg(0)->setName("params");
  f->getArg(1)->setName("modes");
  f->getArg(2)->setName("x");
  mark_pointer_args(f, {2});
  return f;
}

llvm::Function* declare_action_values(llvm::Module& m, ScalarType s, llvm::StringRef name) {
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::getUnqual(ctx);
  step_inputs_type(m, s);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {ptr, ptr, ptr}, false);
  auto* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, name, m);
  f->getArg(0)->setName("x");
  f->getArg(1)->setName("in");
  f->getArg(2)->setName("out");
  mark_pointer_args(f, {2});
  return f;
}

ScalarLoader::ScalarLoader(llvm::IRBuilder<>& ir, ScalarType s, Sources src, InputCounts counts, unsigned lanes)
    : ir_(ir), real_(scalar_llvm_type(ir.getContext(), s)), lanes_(lanes), src_(src), counts_(counts) {
  if (lanes_ && s != ScalarType::Double) throw CompileError("taylorc: LLVM backend: batch kernels are double only");
}

ScalarLoader::Sources ScalarLoader::from_step_inputs(llvm::IRBuilder<>& ir, ScalarType s, llvm::Value* in,
                                                     unsigned lanes) {
  llvm::Type* ptr = llvm::PointerType::getUnqual(ir.getContext());
  if (lanes) {
    llvm::StructType* st = batch_inputs_type(ir.getContext());
    auto field = [&](unsigned f, const char* name) { return ir.CreateLoad(ptr, ir.CreateStructGEP(st, in, f), name); };
    Sources src;
    src.t = load_lanes(ir, ir.getDoubleTy(), field(kFieldT, "t.lanes"), 0, lanes);
    src.params = field(kFieldParams, "params");
    src.modes = field(kFieldModes, "modes");
    src.table_segments = field(kFieldTableSegments, "table_segments");
    src.branches = field(kFieldBranches, "branches");
    return src;
  }
  llvm::Module& m = *ir.GetInsertBlock()->getModule();
  llvm::StructType* st = step_inputs_type(m, s);
  auto field = [&](unsigned f, llvm::Type* type, const char* name) {
    return ir.CreateLoad(type, ir.CreateStructGEP(st, in, f), name);
  };
  Sources src;
  src.t = field(kFieldT, scalar_llvm_type(ir.getContext(), s), "t");
  src.params = field(kFieldParams, ptr, "params");
  src.modes = field(kFieldModes, ptr, "modes");
  src.table_segments = field(kFieldTableSegments, ptr, "table_segments");
  src.branches = field(kFieldBranches, ptr, "branches");
  return src;
}

llvm::Value* ScalarLoader::skip_outputs(llvm::IRBuilder<>& ir, ScalarType s, llvm::Value* in, unsigned lanes) {
  llvm::StructType* st =
      lanes ? batch_inputs_type(ir.getContext()) : step_inputs_type(*ir.GetInsertBlock()->getModule(), s);
  llvm::Value* flag = ir.CreateLoad(ir.getInt32Ty(), ir.CreateStructGEP(st, in, kFieldSkipOutputs), "skip_outputs");
  return ir.CreateICmpNE(flag, ir.getInt32(0));
}

llvm::Value* ScalarLoader::load(llvm::Value* base, int index, const char* what, int limit) {
  if (!base) throw CompileError(std::string("taylorc: LLVM backend: ") + what + " values are not available here");
  if (index < 0 || index >= limit) bad_input(std::string(what) + " index " + std::to_string(index) + " out of range");
  if (lanes_) return load_lanes(ir_, real_, base, index, lanes_);
  return ir_.CreateLoad(real_, ir_.CreateConstInBoundsGEP1_64(real_, base, static_cast<std::uint64_t>(index)));
}

llvm::Value* ScalarLoader::value(const Scalar& s) {
  if (s.kind == Scalar::Kind::Const) {
    // reciprocal: 1/value rounded in T, as the interpreter's T(1) / T(value)
    // (the IR builder folds it with correctly rounded APFloat division).
    llvm::Type* type = lanes_ ? llvm::FixedVectorType::get(real_, lanes_) : real_;  // vectors: splat
    llvm::Constant* c = llvm::ConstantFP::get(type, s.value);
    return s.reciprocal ? ir_.CreateFDiv(llvm::ConstantFP::get(type, 1.0), c) : c;
  }
  const auto key = std::make_pair(static_cast<int>(s.kind), s.index);
  if (auto it = loaded_.find(key); it != loaded_.end()) return it->second;
  llvm::Value* v = nullptr;
  switch (s.kind) {
    case Scalar::Kind::Param: v = load(src_.params, s.index, "parameter", counts_.n_params); break;
    case Scalar::Kind::Mode: v = load(src_.modes, s.index, "mode", counts_.n_modes); break;
    case Scalar::Kind::TableSegment:
      v = load(src_.table_segments, s.index, "table", counts_.n_tables * kTableSegmentStride);
      break;
    case Scalar::Kind::Const: break;
  }
  loaded_.emplace(key, v);
  return v;
}

llvm::Value* ScalarLoader::branch(int index, int n_branches) {
  if (auto it = branches_.find(index); it != branches_.end()) return it->second;
  if (!src_.branches)
    throw CompileError("taylorc: LLVM backend: piecewise branches are not available here (initial values?)");
  if (index < 0 || index >= counts_.n_piecewise) bad_input("piecewise index " + std::to_string(index));
  llvm::Type* i32 = ir_.getInt32Ty();
  llvm::Value* b =
      lanes_
          ? load_lanes(ir_, i32, src_.branches, index, lanes_)
          : ir_.CreateLoad(i32, ir_.CreateConstInBoundsGEP1_64(i32, src_.branches, static_cast<std::uint64_t>(index)),
                           "branch" + std::to_string(index));
  // Out-of-range branches select the last one rather than reading past the
  // operand list.
  llvm::Value* last = llvm::ConstantInt::get(b->getType(), static_cast<std::uint64_t>(n_branches - 1));
  b = ir_.CreateSelect(ir_.CreateICmpULT(b, last), b, last);
  branches_.emplace(index, b);
  return b;
}

llvm::Value* ScalarLoader::branch_is(int index, int n_branches, int b) {
  llvm::Value* active = branch(index, n_branches);
  return ir_.CreateICmpEQ(active, llvm::ConstantInt::get(active->getType(), static_cast<std::uint64_t>(b)));
}

std::vector<RowGuard> row_guards(const Decomposition& d) {
  std::map<int, int> n_branches;  // piecewise -> operands of its Select rows
  for (const AuxVar& a : d.aux)
    if (a.op == AuxOp::Select) n_branches[a.index] = static_cast<int>(a.args.size());
  std::vector<RowGuard> guards(static_cast<std::size_t>(d.n_vars()));
  for (int v = d.n_states; v < d.n_vars(); ++v) {
    const AuxVar& a = d.var(v);
    const auto it = n_branches.find(a.guard);
    if (a.guard < 0 || it == n_branches.end() || a.guard_branch < 0 || a.guard_branch >= it->second) continue;
    guards[static_cast<std::size_t>(v)] = {a.guard, a.guard_branch, it->second};
  }
  return guards;
}

void check_inputs(const Decomposition& d, const InputCounts& counts) {
  auto check_scalar = [&](int v, const Scalar& s) {
    int limit = 0;
    switch (s.kind) {
      case Scalar::Kind::Const: return;
      case Scalar::Kind::Param: limit = counts.n_params; break;
      case Scalar::Kind::Mode: limit = counts.n_modes; break;
      case Scalar::Kind::TableSegment: limit = counts.n_tables * kTableSegmentStride; break;
    }
    if (s.index < 0 || s.index >= limit)
      bad_input(row_label(v) + ": scalar index " + std::to_string(s.index) + " out of range");
  };
  for (int v = d.n_states; v < d.n_vars(); ++v) {
    const AuxVar& a = d.var(v);
    switch (a.op) {
      case AuxOp::FromScalar:
      case AuxOp::AddScalar:
      case AuxOp::SubScalar:
      case AuxOp::ScalarSub:
      case AuxOp::MulScalar:
      case AuxOp::DivScalar:
      case AuxOp::ScalarDiv: check_scalar(v, a.scalar); break;
      case AuxOp::LinComb:
        for (const LinTerm& t : a.terms)
          if (t.var < 0 || t.scaled) check_scalar(v, t.scalar);
        break;
      case AuxOp::Select:
        if (a.index < 0 || a.index >= counts.n_piecewise)
          bad_input(row_label(v) + ": piecewise index " + std::to_string(a.index));
        break;
      default: break;
    }
  }
}

}  // namespace taylorc::llvm_backend
