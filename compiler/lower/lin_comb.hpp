// n-ary linear combinations (AuxOp::LinComb) from chains of binary linear
// nodes (the DAG before emission).
//
// `((a + b) - c) + 2 d` is three Add/Sub nodes and a MulScalar, each a pass
// over the series; as one LinComb row it is one pass with four terms. A
// chain is followed down its left operand (the spine) through nodes whose
// value nothing else uses (a node with other users, or a root, stays a row:
// CSE is not undone), and the terms are listed in the order the chain added
// them, so the row computes the same numbers bit for bit.
#pragma once

#include <unordered_set>
#include <vector>

#include "compiler/lower/dag.hpp"

namespace taylorc::lower {

// A term of a form: node < 0 is a scalar term (LinTerm, with DAG node ids).
struct FormTerm {
  int node = -1;
  bool negate = false;
  bool scaled = false;
  Scalar scalar;
};

class LinearForms {
 public:
  // `roots`: every node a decomposition needs as a row (each a use);
  // `binary`: roots that stay binary rows (event functions, whose two terms
  // the event engine scales by).
  LinearForms(const Dag& dag, const std::vector<int>& roots, const std::vector<int>& binary);

  // The terms of node `id` as one LinComb row (three or more), or empty:
  // emit the node as it is.
  std::vector<FormTerm> form(int id) const;

 private:
  bool absorbable(int id) const;  // used once, by one node, and not a root
  bool chain_op(int id) const;
  int spine(int id) const;  // the operand whose terms come first, or -1
  void own_terms(int id, int spine, std::vector<FormTerm>& out) const;
  FormTerm leaf(int id, bool negate) const;

  const Dag& dag_;
  std::vector<int> uses_;
  std::vector<bool> root_;
  std::unordered_set<int> binary_;
};

}  // namespace taylorc::lower
