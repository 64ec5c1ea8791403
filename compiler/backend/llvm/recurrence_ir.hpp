// The recurrences of runtime/kernel/recurrences.hpp as IR, written once for
// both code shapes.
//
// Every floating-point operation is emitted in the order the C++ template
// performs it (sums start from +0.0 and accumulate term by term with
// math::mul_add: llvm.fma for double, multiply then add for long double;
// T(j) * a_j is the first factor of a weighted term, divisions stay
// divisions), so with no fast-math flags the JIT reproduces the interpreter
// bit for bit.
//
// The shape is a policy P:
//   P::Row, P::Index        how a row and an order are named: row numbers and
//                           constant ints (unrolled), or row pointers and i64
//                           values (compact)
//   ir(), scalar(), real()  the IRBuilder, the scalar type and its LLVM type
//   order_zero()            whether k == 0 is known (unrolled: k == 0;
//                           compact: which variant of the routine is emitted)
//   k(), index(int), add(Index, int), sub(Index, Index), half(Index)
//   fp(Index)               T(j)
//   coef(Row, Index)        (u)_j, set(Row, v): (u)_k = v
//   sum(lo, hi, step)       s = +0.0; for j = lo..hi: s = step(s, j)
//   if_even_k(then, v)      k even ? then() : v
//   if_k_is_one(a, b)       k == 1 ? a : b
#pragma once

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Intrinsics.h>

#include "compiler/backend/llvm/math_functions.hpp"
#include "compiler/decompose/decomposition.hpp"

namespace taylorc::llvm_backend {

// The rows one operation reads and writes, in the policy's representation.
template <class Row>
struct RowOperands {
  Row w{};  // the row computed
  Row a{};  // args[0]
  Row b{};  // args[1]
  Row c{};  // args[2] (Atan2), or the partner row written with Sin/Sinh
  // The scalar operand: *Scalar ops and FromScalar; t for Time; the exponent
  // for Pow.
  llvm::Value* scalar = nullptr;
};

template <class P>
class RecurrenceEmitter {
 public:
  using Row = typename P::Row;
  using Index = typename P::Index;

  // fused = false: the sums multiply, then add (EmitConfig::fused_multiply_add).
  explicit RecurrenceEmitter(P& p, bool fused = true) : p_(p), ir_(p.ir()), fused_(fused) {}

  // Emits (w)_k (and the partner's for Sin/Sinh). Cos/Cosh rows emit nothing;
  // Select is shape-specific and handled by the callers.
  void emit(AuxOp op, const RowOperands<Row>& o) {
    const bool zero = p_.order_zero();
    llvm::Value* s = o.scalar;
    switch (op) {
      case AuxOp::Time: return set(o.w, zero ? s : p_.if_k_is_one(constant(1.0), constant(0.0)));
      case AuxOp::FromScalar: return set(o.w, zero ? s : constant(0.0));
      case AuxOp::Add: return set(o.w, fadd(ak(o.a), ak(o.b)));
      case AuxOp::AddScalar: return set(o.w, zero ? fadd(a0(o.a), s) : ak(o.a));
      case AuxOp::Sub: return set(o.w, fsub(ak(o.a), ak(o.b)));
      case AuxOp::SubScalar: return set(o.w, zero ? fsub(a0(o.a), s) : ak(o.a));
      case AuxOp::ScalarSub: return set(o.w, zero ? fsub(s, a0(o.a)) : ir_.CreateFNeg(ak(o.a)));
      case AuxOp::Neg: return set(o.w, ir_.CreateFNeg(ak(o.a)));
      case AuxOp::Mul: return set(o.w, convolution(o.a, o.b, p_.index(0)));
      case AuxOp::Scale: return set(o.w, fmul(ak(o.a), a0(o.b)));
      case AuxOp::MulScalar: return set(o.w, fmul(ak(o.a), s));
      case AuxOp::Div: return set(o.w, fdiv(fsub(ak(o.a), convolution(o.b, o.w, p_.index(1))), a0(o.b)));
      case AuxOp::DivScalar: return set(o.w, fdiv(ak(o.a), s));
      case AuxOp::ScalarDiv:
        return set(o.w, zero ? fdiv(s, a0(o.a)) : fdiv(ir_.CreateFNeg(convolution(o.a, o.w, p_.index(1))), a0(o.a)));
      case AuxOp::Square: return set(o.w, symmetric_sum(o.a, 0));
      case AuxOp::Pow: return set(o.w, zero ? math(MathFn::Pow, {a0(o.a), s}) : pow_tail(o, s));
      case AuxOp::Sqrt:
        return set(o.w, zero ? math(MathFn::Sqrt, {a0(o.a)})
                             : fdiv(fsub(ak(o.a), symmetric_sum(o.w, 1)), fmul(constant(2.0), a0(o.w))));
      case AuxOp::Exp: return set(o.w, zero ? math(MathFn::Exp, {a0(o.a)}) : fdiv(weighted(o.a, o.w, p_.k()), fp_k()));
      case AuxOp::Log:
        return set(o.w, zero ? math(MathFn::Log, {a0(o.a)})
                             : fdiv(fsub(ak(o.a), fdiv(weighted(o.w, o.a, km1()), fp_k())), a0(o.a)));
      case AuxOp::Sin:
      case AuxOp::Sinh: return sin_cos(op == AuxOp::Sin, o);
      case AuxOp::Cos:
      case AuxOp::Cosh:
      case AuxOp::Select:
      case AuxOp::LinComb: return;  // (LinComb: its terms, by the callers)
      case AuxOp::Asin: return set(o.w, zero ? math(MathFn::Asin, {a0(o.a)}) : inverse_trig_tail(o, 1.0));
      case AuxOp::Acos: return set(o.w, zero ? math(MathFn::Acos, {a0(o.a)}) : inverse_trig_tail(o, -1.0));
      case AuxOp::Atan: return set(o.w, zero ? math(MathFn::Atan, {a0(o.a)}) : inverse_trig_tail(o, 1.0));
      case AuxOp::Atan2: return set(o.w, zero ? math(MathFn::Atan2, {a0(o.a), a0(o.b)}) : atan2_tail(o));
      case AuxOp::AngleWrap: return set(o.w, zero ? angle_wrap_0(a0(o.a)) : ak(o.a));
    }
  }

 private:
  llvm::Value* constant(double v) { return llvm::ConstantFP::get(p_.real(), v); }
  llvm::Value* fadd(llvm::Value* x, llvm::Value* y) { return ir_.CreateFAdd(x, y); }
  llvm::Value* fsub(llvm::Value* x, llvm::Value* y) { return ir_.CreateFSub(x, y); }
  llvm::Value* fmul(llvm::Value* x, llvm::Value* y) { return ir_.CreateFMul(x, y); }
  llvm::Value* fdiv(llvm::Value* x, llvm::Value* y) { return ir_.CreateFDiv(x, y); }
  // math::mul_add: s + x y, fused (one rounding) for double and its vectors.
  llvm::Value* mul_add(llvm::Value* x, llvm::Value* y, llvm::Value* s) {
    if (!fused_ || !x->getType()->getScalarType()->isDoubleTy()) return fadd(s, fmul(x, y));
    return ir_.CreateIntrinsic(llvm::Intrinsic::fma, {x->getType()}, {x, y, s});
  }
  // s = +0.0; for j = lo..hi: s = mul_add(x(j), y(j), s)
  template <class X, class Y>
  llvm::Value* sum_of_products(Index lo, Index hi, X&& x, Y&& y) {
    return p_.sum(lo, hi, [&](llvm::Value* s, Index j) {
      llvm::Value* xj = x(j);
      llvm::Value* yj = y(j);
      return mul_add(xj, yj, s);
    });
  }
  llvm::Value* math(MathFn fn, std::initializer_list<llvm::Value*> args) {
    return call_math(ir_, p_.scalar(), fn, llvm::ArrayRef<llvm::Value*>(args.begin(), args.size()));
  }
  void set(Row r, llvm::Value* v) { p_.set(r, v); }
  llvm::Value* ak(Row r) { return p_.coef(r, p_.k()); }
  llvm::Value* a0(Row r) { return p_.coef(r, p_.index(0)); }
  llvm::Value* fp_k() { return p_.fp(p_.k()); }
  Index km1() { return p_.add(p_.k(), -1); }

  // sum_{j=lo..k} a_j b_{k-j}
  llvm::Value* convolution(Row a, Row b, Index lo) {
    return sum_of_products(
        lo, p_.k(), [&](Index j) { return p_.coef(a, j); }, [&](Index j) { return p_.coef(b, p_.sub(p_.k(), j)); });
  }
  // sum_{j=1..hi} j a_j b_{k-j}
  llvm::Value* weighted(Row a, Row b, Index hi) {
    return sum_of_products(
        p_.index(1), hi, [&](Index j) { return fmul(p_.fp(j), p_.coef(a, j)); },
        [&](Index j) { return p_.coef(b, p_.sub(p_.k(), j)); });
  }
  // rec::square (lo = 0) and the sum inside rec::sqrt (lo = 1):
  // s = sum_{j=lo..(k+1)/2-1} a_j a_{k-j}; s += s; k even: s = mul_add(a_{k/2}, a_{k/2}, s).
  llvm::Value* symmetric_sum(Row a, int lo) {
    llvm::Value* s = sum_of_products(
        p_.index(lo), p_.add(p_.half(p_.add(p_.k(), 1)), -1), [&](Index j) { return p_.coef(a, j); },
        [&](Index j) { return p_.coef(a, p_.sub(p_.k(), j)); });
    s = fadd(s, s);
    return p_.if_even_k(
        [&] {
          llvm::Value* mid = p_.coef(a, p_.half(p_.k()));
          return mul_add(mid, mid, s);
        },
        s);
  }
  // (1/a_0) sum_{j=1..k} (T(j) (p+1) / T(k) - 1) a_j w_{k-j}
  llvm::Value* pow_tail(const RowOperands<Row>& o, llvm::Value* exponent) {
    llvm::Value* p1 = fadd(exponent, constant(1.0));
    llvm::Value* s = sum_of_products(
        p_.index(1), p_.k(),
        [&](Index j) {
          llvm::Value* factor = fsub(fdiv(fmul(p_.fp(j), p1), fp_k()), constant(1.0));
          return fmul(factor, p_.coef(o.a, j));
        },
        [&](Index j) { return p_.coef(o.w, p_.sub(p_.k(), j)); });
    return fdiv(s, a0(o.a));
  }
  void sin_cos(bool trig, const RowOperands<Row>& o) {
    if (p_.order_zero()) {
      set(o.w, math(trig ? MathFn::Sin : MathFn::Sinh, {a0(o.a)}));
      set(o.c, math(trig ? MathFn::Cos : MathFn::Cosh, {a0(o.a)}));
      return;
    }
    set(o.w, fdiv(weighted(o.a, o.c, p_.k()), fp_k()));
    llvm::Value* c = weighted(o.a, o.w, p_.k());
    set(o.c, fdiv(trig ? ir_.CreateFNeg(c) : c, fp_k()));
  }
  // [sign a_k - (1/k) sum_{j=1..k-1} j w_j b_{k-j}] / b_0
  llvm::Value* inverse_trig_tail(const RowOperands<Row>& o, double sign) {
    llvm::Value* tail = fdiv(weighted(o.w, o.b, km1()), fp_k());
    return fdiv(fsub(fmul(constant(sign), ak(o.a)), tail), a0(o.b));
  }
  // rec::angle_wrap at order 0: atan2(sin a_0, cos a_0).
  llvm::Value* angle_wrap_0(llvm::Value* a0) {
    return math(MathFn::Atan2, {math(MathFn::Sin, {a0}), math(MathFn::Cos, {a0})});
  }
  // [sum j (x_{k-j} y_j - y_{k-j} x_j) - sum_{j<k} j w_j c_{k-j}] / (k c_0)
  llvm::Value* atan2_tail(const RowOperands<Row>& o) {
    llvm::Value* num = fsub(weighted(o.a, o.b, p_.k()), weighted(o.b, o.a, p_.k()));
    return fdiv(fsub(num, weighted(o.w, o.c, km1())), fmul(fp_k(), a0(o.c)));
  }

  P& p_;
  llvm::IRBuilder<>& ir_;
  bool fused_;
};

// Row operands of decomposition row v, as row numbers (-1: unused).
inline RowOperands<int> row_numbers(const Decomposition& d, int v) {
  const AuxVar& a = d.var(v);
  RowOperands<int> o{v, -1, -1, -1, nullptr};
  auto arg = [&](std::size_t i) { return i < a.args.size() ? a.args[i] : -1; };
  if (a.op == AuxOp::Select) return o;
  o.a = arg(0);
  o.b = arg(1);
  o.c = (a.op == AuxOp::Sin || a.op == AuxOp::Sinh) ? a.partner : arg(2);
  return o;
}

}  // namespace taylorc::llvm_backend
