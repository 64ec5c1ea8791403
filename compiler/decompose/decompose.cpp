// Decomposition: the DAG's reachable nodes in evaluation order, as
// auxiliary variables. Unreachable (dead) nodes are never emitted; sin/cos
// and sinh/cosh are emitted as adjacent pairs however they were used.
#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "compiler/decompose/decomposition.hpp"
#include "compiler/lower/dag.hpp"
#include "compiler/lower/lin_comb.hpp"
#include "runtime/kernel/kernel.hpp"

namespace taylorc {

namespace {

std::string number_text(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool pair_first(AuxOp op) { return op == AuxOp::Sin || op == AuxOp::Sinh; }
bool pair_second(AuxOp op) { return op == AuxOp::Cos || op == AuxOp::Cosh; }
AuxOp pair_other(AuxOp op) {
  switch (op) {
    case AuxOp::Sin: return AuxOp::Cos;
    case AuxOp::Cos: return AuxOp::Sin;
    case AuxOp::Sinh: return AuxOp::Cosh;
    default: return AuxOp::Sinh;
  }
}

// Emits DAG nodes as rows of a Decomposition.
class Emitter {
 public:
  Emitter(const model::Model& m, lower::Dag& dag, Decomposition& d, const lower::LinearForms* forms = nullptr)
      : model_(m), dag_(dag), d_(d), forms_(forms) {}

  int row(int node) {
    if (auto it = rows_.find(node); it != rows_.end()) return it->second;
    // Iterative post-order walk: models such as HORUS make deep DAGs.
    std::vector<std::pair<int, std::size_t>> stack{{node, 0}};
    while (!stack.empty()) {
      auto& [id, next] = stack.back();
      const lower::Node& n = dag_.node(id);
      if (n.is_state) {
        rows_[id] = n.index;
        stack.pop_back();
        continue;
      }
      const std::vector<int>& children = operands(id);
      if (next < children.size()) {
        int child = children[next++];
        if (!rows_.count(child)) stack.emplace_back(child, 0);
        continue;
      }
      if (!rows_.count(id)) emit(id);
      stack.pop_back();
    }
    return rows_.at(node);
  }

 private:
  // The nodes a row reads: a linear combination's term nodes, else the node's operands.
  const std::vector<int>& operands(int id) {
    auto it = form_.find(id);
    if (it == form_.end()) {
      std::vector<lower::FormTerm> terms;
      if (forms_) terms = forms_->form(id);
      it = form_.emplace(id, Form{terms, {}}).first;
      for (const auto& t : terms)
        if (t.node >= 0) it->second.nodes.push_back(t.node);
    }
    return it->second.terms.empty() ? dag_.node(id).args : it->second.nodes;
  }

  void emit(int id) {
    if (const Form& f = form_.at(id); !f.terms.empty()) {
      rows_[id] = push_lin_comb(f.terms);
      return;
    }
    const lower::Node n = dag_.node(id);
    if (pair_first(n.op) || pair_second(n.op)) {
      lower::Node other = n;
      other.op = pair_other(n.op);
      const int other_id = dag_.intern(other);
      const int first = pair_first(n.op) ? id : other_id;
      const int second = pair_first(n.op) ? other_id : id;
      const int r1 = push(dag_.node(first));
      const int r2 = push(dag_.node(second));
      d_.aux[static_cast<std::size_t>(r1 - d_.n_states)].partner = r2;
      d_.aux[static_cast<std::size_t>(r2 - d_.n_states)].partner = r1;
      rows_[first] = r1;
      rows_[second] = r2;
      return;
    }
    rows_[id] = push(n);
  }

  int push(const lower::Node& n) {
    AuxVar v;
    v.op = n.op;
    for (int a : n.args) v.args.push_back(rows_.at(a));
    v.scalar = n.scalar;
    v.exponent = n.exponent;
    v.index = n.index;
    // A row of scalars only (parameters, modes, table segments, the branch)
    // is constant over a step: a product with it needs one term per order.
    bool constant = v.op != AuxOp::Time;
    for (int a : v.args) constant = constant && is_constant(a);
    if (v.op == AuxOp::Mul && is_constant(v.args[0]) != is_constant(v.args[1])) {
      v.op = AuxOp::Scale;
      if (is_constant(v.args[0])) std::swap(v.args[0], v.args[1]);
    }
    // The operand whose order-k coefficient is ready last goes first: a
    // product's convolution sums a_j b_{k-j} from j = 0, so its last term
    // a_k b_0 then reads it, and the chain of the sum does not wait for it.
    if (v.op == AuxOp::Mul && ready_after(v.args[1], v.args[0])) std::swap(v.args[0], v.args[1]);
    v.text = render(v);
    d_.aux.push_back(std::move(v));
    constant_.resize(static_cast<std::size_t>(d_.n_vars()), false);
    constant_.back() = constant;
    note_depth(d_.aux.back());
    return d_.n_vars() - 1;
  }

  int push_lin_comb(const std::vector<lower::FormTerm>& terms) {
    lower::Node n;
    n.op = AuxOp::LinComb;
    const int row = push(n);
    AuxVar& v = d_.aux.back();
    bool constant = true;
    for (const auto& t : terms) {
      LinTerm lt{t.node >= 0 ? rows_.at(t.node) : -1, t.negate, t.scaled, t.scalar};
      if (lt.var >= 0) {
        v.args.push_back(lt.var);
        constant = constant && is_constant(lt.var);
      }
      v.terms.push_back(lt);
    }
    v.text = render(v);
    constant_.back() = constant;
    note_depth(v);
    return row;
  }

  // Recurrence rows (products, divisions, functions) between the states and
  // a row's order-k coefficient: which operand of a product is ready last.
  // Linear rows add none, so folding them into linear combinations (or not)
  // gives the same order of operands, hence the same coefficients.
  int depth(int row) const {
    return row < d_.n_states || is_constant(row) ? 0 : depth_.at(static_cast<std::size_t>(row - d_.n_states));
  }
  void note_depth(const AuxVar& v) {
    int deepest = 0;
    for (int a : v.args) deepest = std::max(deepest, depth(a));
    depth_.resize(d_.aux.size(), 0);
    depth_.back() = deepest + (is_linear(v.op) ? 0 : 1);
  }
  static bool is_linear(AuxOp op) {
    switch (op) {
      case AuxOp::Add:
      case AuxOp::AddScalar:
      case AuxOp::Sub:
      case AuxOp::SubScalar:
      case AuxOp::ScalarSub:
      case AuxOp::Neg:
      case AuxOp::MulScalar:
      case AuxOp::DivScalar:
      case AuxOp::Scale:
      case AuxOp::LinComb: return true;
      default: return false;
    }
  }
  // Whether a's order-k coefficient comes after b's: deeper. A tie keeps the
  // operands' order (the later row first on ties changed 23 more of HORUS's
  // products for no measured gain).
  bool ready_after(int a, int b) const { return depth(a) > depth(b); }

  bool is_constant(int row) const {
    return row >= d_.n_states && static_cast<std::size_t>(row) < constant_.size() &&
           constant_[static_cast<std::size_t>(row)];
  }

  std::string var(int v) const {
    return v < d_.n_states ? d_.state_names[static_cast<std::size_t>(v)] : "u" + std::to_string(v);
  }

  std::string scalar(const Scalar& s) const {
    switch (s.kind) {
      case Scalar::Kind::Const: return s.reciprocal ? "(1/" + number_text(s.value) + ")" : number_text(s.value);
      case Scalar::Kind::Param:
        for (const auto& p : model_.params)
          if (s.index >= p.offset && s.index < p.offset + p.size)
            return p.is_array ? p.name + "[" + std::to_string(s.index - p.offset) + "]" : p.name;
        return "p[" + std::to_string(s.index) + "]";
      case Scalar::Kind::Mode: return model_.modes.at(static_cast<std::size_t>(s.index)).name;
      case Scalar::Kind::TableSegment: {
        static const char* field[] = {"x_i", "c0", "c1", "c2", "c3"};
        const auto& t = model_.tables.at(static_cast<std::size_t>(s.index / kTableSegmentStride));
        return t.name + "." + field[s.index % kTableSegmentStride];
      }
    }
    return "?";
  }

  std::string render(const AuxVar& v) const {
    auto a = [&](std::size_t i) { return var(v.args.at(i)); };
    const std::string s = scalar(v.scalar);
    switch (v.op) {
      case AuxOp::Time: return "t";
      case AuxOp::FromScalar: return s;
      case AuxOp::Add: return a(0) + " + " + a(1);
      case AuxOp::AddScalar: return a(0) + " + " + s;
      case AuxOp::Sub: return a(0) + " - " + a(1);
      case AuxOp::SubScalar: return a(0) + " - " + s;
      case AuxOp::ScalarSub: return s + " - " + a(0);
      case AuxOp::Neg: return "-" + a(0);
      case AuxOp::Mul: return a(0) + " * " + a(1);
      case AuxOp::Scale: return a(0) + " * " + a(1) + "    [" + a(1) + " constant]";
      case AuxOp::MulScalar: return s + " * " + a(0);
      case AuxOp::Div: return a(0) + " / " + a(1);
      case AuxOp::DivScalar: return a(0) + " / " + s;
      case AuxOp::ScalarDiv: return s + " / " + a(0);
      case AuxOp::Square: return a(0) + "^2";
      case AuxOp::Pow: return a(0) + "^" + number_text(v.exponent);
      case AuxOp::Sqrt: return "sqrt(" + a(0) + ")";
      case AuxOp::Exp: return "exp(" + a(0) + ")";
      case AuxOp::Log: return "log(" + a(0) + ")";
      case AuxOp::Sin: return "sin(" + a(0) + ")";
      case AuxOp::Cos: return "cos(" + a(0) + ")";
      case AuxOp::Sinh: return "sinh(" + a(0) + ")";
      case AuxOp::Cosh: return "cosh(" + a(0) + ")";
      case AuxOp::Asin: return "asin(" + a(0) + ")    [uses " + a(1) + " = sqrt(1 - " + a(0) + "^2)]";
      case AuxOp::Acos: return "acos(" + a(0) + ")    [uses " + a(1) + " = sqrt(1 - " + a(0) + "^2)]";
      case AuxOp::Atan: return "atan(" + a(0) + ")    [uses " + a(1) + " = 1 + " + a(0) + "^2]";
      case AuxOp::Atan2: return "atan2(" + a(0) + ", " + a(1) + ")    [uses " + a(2) + "]";
      case AuxOp::AngleWrap: return "wrap(" + a(0) + ")";
      case AuxOp::LinComb: {
        std::string out;
        for (const LinTerm& t : v.terms) {
          out += out.empty() ? (t.negate ? "-" : "") : (t.negate ? " - " : " + ");
          if (t.var < 0) out += scalar(t.scalar);
          else out += (t.scaled ? scalar(t.scalar) + " * " : "") + var(t.var);
        }
        return out;
      }
      case AuxOp::Select: {
        std::string out = "piecewise#" + std::to_string(v.index) + "(";
        for (std::size_t i = 0; i < v.args.size(); ++i) out += (i ? ", " : "") + a(i);
        return out + ")";
      }
    }
    return "?";
  }

  const model::Model& model_;
  lower::Dag& dag_;
  Decomposition& d_;
  const lower::LinearForms* forms_;
  struct Form {
    std::vector<lower::FormTerm> terms;  // empty: the node as it is
    std::vector<int> nodes;              // the row terms' nodes
  };
  std::unordered_map<int, Form> form_;  // per node visited
  std::unordered_map<int, int> rows_;
  std::vector<bool> constant_;  // per row: constant over a step
  std::vector<int> depth_;      // per auxiliary row: depth()
};

Decomposition decompose_dynamics(const model::Model& m, bool linear_combinations) {
  Decomposition d;
  d.model_name = m.name;
  d.n_states = static_cast<int>(m.states.size());
  for (const auto& s : m.states) d.state_names.push_back(s.name);

  lower::Dag dag;
  for (int i = 0; i < d.n_states; ++i) dag.state(i);
  lower::Lowering lowering(m, dag);
  auto node = [&](const model::ExprPtr& e) { return lowering.as_node(lowering.lower(e)); };

  // Lower everything first (so every table's argument is known), then emit
  // what a step needs -- derivatives, events, switching functions -- before
  // the outputs: rows [0, n_step_vars) suffice for integrating.
  std::vector<int> der, outputs, events, piecewise;
  for (const auto& s : m.states) der.push_back(node(s.der));
  for (const auto& o : m.outputs) outputs.push_back(node(o.expr));
  for (const auto& e : m.events) events.push_back(node(e.function));
  for (const auto& pw : m.piecewise) piecewise.push_back(node(pw.argument));
  std::vector<int> tables = lowering.table_arguments();
  tables.resize(m.tables.size(), -1);

  // Products re-associated for sharing, over all the roots at once.
  std::vector<int> roots;
  for (const auto* group : {&der, &outputs, &events, &piecewise})
    roots.insert(roots.end(), group->begin(), group->end());
  for (int t : tables)
    if (t >= 0) roots.push_back(t);
  roots = lower::reassociate_products(dag, roots);
  std::size_t next = 0;
  for (auto* group : {&der, &outputs, &events, &piecewise})
    for (int& n : *group) n = roots[next++];
  for (int& t : tables)
    if (t >= 0) t = roots[next++];

  const lower::LinearForms forms(dag, roots, events);
  Emitter emitter(m, dag, d, linear_combinations ? &forms : nullptr);
  for (int n : der) d.der_var.push_back(emitter.row(n));
  for (std::size_t i = 0; i < events.size(); ++i) {
    d.event_var.push_back(emitter.row(events[i]));
    d.event_names.push_back(m.events[i].name);
  }
  for (int n : piecewise) d.piecewise_arg_var.push_back(emitter.row(n));
  d.table_arg_var.assign(m.tables.size(), -1);
  for (std::size_t i = 0; i < tables.size(); ++i)
    if (tables[i] >= 0) d.table_arg_var[i] = emitter.row(tables[i]);
  d.n_step_vars = d.n_vars();
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    d.output_var.push_back(emitter.row(outputs[i]));
    d.output_names.push_back(m.outputs[i].name);
  }
  return d;
}

Decomposition decompose_actions(const model::Model& m) {
  Decomposition d;
  d.model_name = m.name + ".actions";
  d.n_states = static_cast<int>(m.states.size());
  for (const auto& s : m.states) d.state_names.push_back(s.name);
  lower::Dag dag;
  for (int i = 0; i < d.n_states; ++i) dag.state(i);
  lower::Lowering lowering(m, dag);
  Emitter emitter(m, dag, d);
  for (const auto& e : m.events)
    for (const auto& a : e.actions)
      if (a.value) {
        d.output_var.push_back(emitter.row(lowering.as_node(lowering.lower(a.value))));
        d.output_names.push_back(e.name);
      }
  // Derivatives are not part of this program; verify() wants one row per state.
  for (int i = 0; i < d.n_states; ++i) d.der_var.push_back(i);
  d.n_step_vars = d.n_vars();
  return d;
}

Decomposition decompose_initial(const model::Model& m) {
  Decomposition d;
  d.model_name = m.name + ".initial";
  lower::Dag dag;
  lower::Lowering lowering(m, dag);
  Emitter emitter(m, dag, d);
  for (const auto& s : m.states) {
    d.output_var.push_back(emitter.row(lowering.as_node(lowering.lower(s.initial))));
    d.output_names.push_back(s.name);
  }
  d.n_step_vars = d.n_vars();
  return d;
}

}  // namespace

LoweredModel decompose(const model::Model& m, bool linear_combinations) {
  LoweredModel out{decompose_dynamics(m, linear_combinations), decompose_initial(m), decompose_actions(m)};
  assign_branch_guards(out.dynamics);
  assign_branch_guards(out.actions);
  verify(out.dynamics);
  verify(out.initial);
  verify(out.actions);
  return out;
}

std::vector<int> event_scale_vars(const Decomposition& d, int event_var) {
  if (event_var < d.n_states || event_var >= d.n_vars()) return {};
  const AuxVar& a = d.var(event_var);
  switch (a.op) {
    case AuxOp::Add:
    case AuxOp::Sub: return {a.args[0], a.args[1]};
    case AuxOp::AddScalar:
    case AuxOp::SubScalar:
    case AuxOp::ScalarSub: return {a.args[0]};
    default: return {};
  }
}

}  // namespace taylorc
