// The expression DAG: hash-consed, so equal subexpressions are one node (CSE).
//
// Nodes use the decomposition's vocabulary (AuxOp) plus State leaves; the
// lowering (lower.cpp) rewrites the language's functions into these ops.
#pragma once

#include <cstddef>
#include <unordered_map>
#include <vector>

#include "compiler/decompose/decomposition.hpp"

namespace taylorc::lower {

struct Node {
  bool is_state = false;  // a state leaf: `index` is the state
  AuxOp op = AuxOp::Time;
  std::vector<int> args;  // node ids
  Scalar scalar;
  double exponent = 0.0;
  int index = -1;  // state leaf or Select's piecewise definition

  bool operator==(const Node&) const = default;
};

struct NodeHash {
  std::size_t operator()(const Node& n) const;
};

class Dag {
 public:
  // Returns the id of an equal node if there is one, else adds `n`.
  // Commutative ops are canonicalised first, so a*b and b*a are one node.
  int intern(Node n);
  int state(int i);

  const Node& node(int id) const { return nodes_[static_cast<std::size_t>(id)]; }
  int size() const { return static_cast<int>(nodes_.size()); }

  // Calls on_node(id) once for each node reachable from `roots` (depth first,
  // root by root; iterative, as models such as HORUS make deep DAGs) and
  // returns which nodes were reached. The DAG also holds dead nodes.
  template <class F>
  std::vector<bool> visit_reachable(const std::vector<int>& roots, F&& on_node) const {
    std::vector<bool> seen(nodes_.size(), false);
    std::vector<int> stack;
    for (int root : roots) {
      stack.push_back(root);
      while (!stack.empty()) {
        const int id = stack.back();
        stack.pop_back();
        if (seen[static_cast<std::size_t>(id)]) continue;
        seen[static_cast<std::size_t>(id)] = true;
        on_node(id);
        for (int a : node(id).args) stack.push_back(a);
      }
    }
    return seen;
  }

 private:
  std::vector<Node> nodes_;
  std::unordered_map<Node, int, NodeHash> ids_;
};

// Builds DAG nodes from the checked model's expressions. An expression is
// either an order-0-only Scalar (constants, parameters, modes and whatever
// folds from them) or a DAG node.
struct Value {
  bool is_scalar = false;
  Scalar scalar;
  int node = -1;
};

class Lowering {
 public:
  Lowering(const model::Model& m, Dag& dag) : model_(m), dag_(dag) {}
  Value lower(const model::ExprPtr& e);
  // A node for `v`, materialising scalars as FromScalar nodes.
  int as_node(const Value& v);
  // The argument node of each table used so far (-1: unused).
  const std::vector<int>& table_arguments() const { return table_args_; }

 private:
  Value lower_uncached(const model::Expr& e);
  Value call(model::Func f, const std::vector<Value>& a, double exponent);
  Value unary(AuxOp op, int a);
  Value binary(AuxOp op, int a, int b);
  Value with_scalar(AuxOp op, int a, const Scalar& s);
  Value integer_power(int base, long n);
  int reciprocal(int x);
  Value power_row(int base, double exponent);
  int inverse_power(int denominator);
  Value table(int table, const Value& arg, const SourceLoc& loc, bool derivative = false);

  const model::Model& model_;
  Dag& dag_;
  std::unordered_map<const model::Expr*, Value> memo_;  // lets are shared subtrees
  std::vector<int> table_args_;
  // Nodes that are sqrt(s)^n with n odd, |n| >= 3: s and n/2 (see inverse_power).
  std::unordered_map<int, std::pair<int, double>> root_powers_;
};

// Re-associates the products reachable from `roots` so that shared pairs of
// factors are computed once (products.cpp); returns the roots' new ids. The
// old nodes stay in the DAG, unreachable.
std::vector<int> reassociate_products(Dag& dag, const std::vector<int>& roots);

}  // namespace taylorc::lower
