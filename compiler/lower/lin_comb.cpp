// n-ary linear combinations from chains of binary linear nodes.
//
// Why the result is bit-identical to the chain: the row adds the terms left
// to right, each term as the chain formed it (x, -x, or x * s), and IEEE
// arithmetic gives a - b == a + (-b), a + b == b + a, -0.0 + a == a and
// s * x == x * s exactly. Only the left-spine nesting of the chain is
// followed ((a + b) + c), never a right one (a + (b + c) keeps b + c as a
// row), and no sign is moved across a partial sum (-(a + b) stays a Neg row
// of a row: -(a + b) and -a - b differ in the sign of a zero).
#include "compiler/lower/lin_comb.hpp"

#include <cstddef>

namespace taylorc::lower {

LinearForms::LinearForms(const Dag& dag, const std::vector<int>& roots, const std::vector<int>& binary)
    : dag_(dag), binary_(binary.begin(), binary.end()) {
  const auto n = static_cast<std::size_t>(dag.size());
  uses_.assign(n, 0);
  root_.assign(n, false);
  for (int r : roots) root_[static_cast<std::size_t>(r)] = true;
  // Uses by the nodes the roots reach.
  dag_.visit_reachable(roots, [&](int id) {
    for (int a : dag_.node(id).args) ++uses_[static_cast<std::size_t>(a)];
  });
}

bool LinearForms::absorbable(int id) const {
  const auto i = static_cast<std::size_t>(id);
  // (Nodes interned after the count, the emitter's sin/cos partners, are no links.)
  return i < uses_.size() && !dag_.node(id).is_state && !root_[i] && uses_[i] == 1;
}

bool LinearForms::chain_op(int id) const {
  const Node& n = dag_.node(id);
  if (n.is_state) return false;
  switch (n.op) {
    case AuxOp::Add:
    case AuxOp::Sub:
    case AuxOp::AddScalar:
    case AuxOp::SubScalar:
    case AuxOp::ScalarSub: return true;
    default: return false;
  }
}

int LinearForms::spine(int id) const {
  const Node& n = dag_.node(id);
  auto link = [&](int a) { return chain_op(a) && absorbable(a); };
  switch (n.op) {
    case AuxOp::Add:  // a + b == b + a: either operand may lead
      if (link(n.args[0])) return n.args[0];
      if (link(n.args[1])) return n.args[1];
      return -1;
    case AuxOp::Sub:
    case AuxOp::AddScalar:
    case AuxOp::SubScalar: return link(n.args[0]) ? n.args[0] : -1;
    default: return -1;  // ScalarSub: s - (chain) would negate the chain's partial sums
  }
}

// A row term: a Neg or MulScalar node used only here folds into it.
FormTerm LinearForms::leaf(int id, bool negate) const {
  const Node& n = dag_.node(id);
  if (absorbable(id) && n.op == AuxOp::Neg) {
    const int x = n.args[0];
    const Node& m = dag_.node(x);
    if (absorbable(x) && m.op == AuxOp::MulScalar) return {m.args[0], !negate, true, m.scalar};
    return {x, !negate, false, {}};
  }
  if (absorbable(id) && n.op == AuxOp::MulScalar) return {n.args[0], negate, true, n.scalar};
  return {id, negate, false, {}};
}

void LinearForms::own_terms(int id, int spine, std::vector<FormTerm>& out) const {
  const Node& n = dag_.node(id);
  const std::vector<int>& a = n.args;
  switch (n.op) {
    case AuxOp::Add:
      if (spine < 0) out.push_back(leaf(a[0], false));
      if (spine < 0 || spine == a[0]) out.push_back(leaf(a[1], false));
      else out.push_back(leaf(a[0], false));
      return;
    case AuxOp::Sub:
      if (spine < 0) out.push_back(leaf(a[0], false));
      out.push_back(leaf(a[1], true));
      return;
    case AuxOp::AddScalar:
    case AuxOp::SubScalar:
      if (spine < 0) out.push_back(leaf(a[0], false));
      out.push_back({-1, n.op == AuxOp::SubScalar, false, n.scalar});
      return;
    case AuxOp::ScalarSub:  // s - a == -a + s
      out.push_back(leaf(a[0], true));
      out.push_back({-1, false, false, n.scalar});
      return;
    default: return;
  }
}

std::vector<FormTerm> LinearForms::form(int id) const {
  if (!chain_op(id) || binary_.count(id)) return {};
  std::vector<int> chain{id};
  for (int s = spine(id); s >= 0; s = spine(s)) chain.push_back(s);
  std::vector<FormTerm> terms;
  for (std::size_t i = chain.size(); i-- > 0;) own_terms(chain[i], i + 1 < chain.size() ? chain[i + 1] : -1, terms);
  if (terms.size() < 3) return {};
  return terms;
}

}  // namespace taylorc::lower
