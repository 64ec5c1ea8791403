// One row's k-th Taylor coefficient and the order-by-order jet loop, written
// once for the scalar interpreter (V = T) and the batch interpreter (V =
// Lanes<T, W>: W trajectories per coefficient). The environment `Env`
// supplies what differs between them:
//
//   V time() const                          the time (per lane)
//   V scalar(const Scalar&) const           a parameter, mode, table datum, constant
//   bool active(int guard, int branch) const  some lane is in this branch
//   void select(const AuxVar&, const V* const* rows, V* w, int k) const
//                                           the piecewise choice (per lane)
//
// Both run the recurrences of runtime/kernel/recurrences.hpp in the same
// order, so lane j of a batch jet is the scalar jet at lane j's inputs, bit
// for bit.
#pragma once

#include <cstddef>

#include "compiler/decompose/decomposition.hpp"
#include "runtime/kernel/recurrences.hpp"

namespace taylorc::interp {

// A LinComb row's k-th coefficient: the terms left to right from -0.0 (the
// identity of addition), scalar terms at order 0 only (decomposition.hpp).
template <class V, class Row, class Env>
V lin_comb(const AuxVar& a, const Row& row, int k, const Env& env) {
  V acc = V(-0.0);
  for (const LinTerm& t : a.terms) {
    if (t.var < 0 && k != 0) continue;
    V x = t.var < 0 ? env.scalar(t.scalar) : row(t.var)[k];
    if (t.scaled) x = x * env.scalar(t.scalar);
    acc = t.negate ? acc - x : acc + x;
  }
  return acc;
}

// The k-th coefficient of row v (pairs: both rows).
template <class V, class Env>
void coefficient(const Decomposition& d, int v, V* tape, int stride, int k, const Env& env) {
  const AuxVar& a = d.var(v);
  if (a.guard >= 0 && !env.active(a.guard, a.guard_branch)) return;  // an inactive branch
  auto row = [&](int r) { return tape + static_cast<std::ptrdiff_t>(r) * stride; };
  auto arg = [&](std::size_t i) { return row(a.args[i]); };
  V* w = row(v);
  switch (a.op) {
    case AuxOp::Time: w[k] = rec::time(env.time(), k); return;
    case AuxOp::FromScalar: w[k] = rec::from_scalar(env.scalar(a.scalar), k); return;
    case AuxOp::Add: w[k] = rec::add(arg(0), arg(1), k); return;
    case AuxOp::AddScalar: w[k] = rec::add_scalar(arg(0), env.scalar(a.scalar), k); return;
    case AuxOp::Sub: w[k] = rec::sub(arg(0), arg(1), k); return;
    case AuxOp::SubScalar: w[k] = rec::sub_scalar(arg(0), env.scalar(a.scalar), k); return;
    case AuxOp::ScalarSub: w[k] = rec::scalar_sub(env.scalar(a.scalar), arg(0), k); return;
    case AuxOp::Neg: w[k] = rec::neg(arg(0), k); return;
    case AuxOp::Mul: w[k] = rec::mul(arg(0), arg(1), k); return;
    case AuxOp::Scale: w[k] = rec::scale(arg(0), arg(1), k); return;
    case AuxOp::MulScalar: w[k] = rec::mul_scalar(arg(0), env.scalar(a.scalar), k); return;
    case AuxOp::Div: w[k] = rec::div(arg(0), arg(1), w, k); return;
    case AuxOp::DivScalar: w[k] = rec::div_scalar(arg(0), env.scalar(a.scalar), k); return;
    case AuxOp::ScalarDiv: w[k] = rec::scalar_div(env.scalar(a.scalar), arg(0), w, k); return;
    case AuxOp::Square: w[k] = rec::square(arg(0), k); return;
    case AuxOp::Pow: w[k] = rec::pow(arg(0), V(a.exponent), w, k); return;
    case AuxOp::Sqrt: w[k] = rec::sqrt(arg(0), w, k); return;
    case AuxOp::Exp: w[k] = rec::exp(arg(0), w, k); return;
    case AuxOp::Log: w[k] = rec::log(arg(0), w, k); return;
    case AuxOp::Sin: rec::sin_cos(arg(0), w, row(a.partner), k); return;
    case AuxOp::Sinh: rec::sinh_cosh(arg(0), w, row(a.partner), k); return;
    case AuxOp::Cos:
    case AuxOp::Cosh: return;  // computed with its partner
    case AuxOp::Asin: w[k] = rec::asin(arg(0), arg(1), w, k); return;
    case AuxOp::Acos: w[k] = rec::acos(arg(0), arg(1), w, k); return;
    case AuxOp::Atan: w[k] = rec::atan(arg(0), arg(1), w, k); return;
    case AuxOp::Atan2: w[k] = rec::atan2(arg(0), arg(1), arg(2), w, k); return;
    case AuxOp::AngleWrap: w[k] = rec::angle_wrap(arg(0), k); return;
    case AuxOp::Select: env.select(a, k, w, row); return;
    case AuxOp::LinComb: w[k] = lin_comb<V>(a, row, k, env); return;
  }
}

// Fills the tape (rows of stride order + 1, see runtime/kernel/kernel.hpp)
// up to `order`; skip_outputs: the rows from n_step_vars on are left alone.
template <class V, class Env>
void run_jet(const Decomposition& d, V* tape, int order, const Env& env, bool skip_outputs) {
  const int stride = order + 1;
  for (int k = 0; k <= order; ++k) {
    for (int v = d.n_states; v < d.n_step_vars; ++v) coefficient(d, v, tape, stride, k, env);
    if (k == order) break;
    // Eq. 21: (x)_{k+1} = (f)_k / (k + 1).
    for (int i = 0; i < d.n_states; ++i)
      tape[i * stride + k + 1] = tape[d.der_var[static_cast<std::size_t>(i)] * stride + k] / V(k + 1);
  }
  // The rows only outputs need depend on nothing after them: all orders at once.
  if (skip_outputs) return;
  for (int k = 0; k <= order; ++k)
    for (int v = d.n_step_vars; v < d.n_vars(); ++v) coefficient(d, v, tape, stride, k, env);
}

}  // namespace taylorc::interp
