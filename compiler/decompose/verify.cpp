// The decomposition verifier: every backend relies on these invariants, so
// they are checked once, here, rather than assumed.
#include <stdexcept>
#include <string>
#include <vector>

#include "compiler/decompose/decomposition.hpp"

namespace taylorc {

namespace {

std::size_t arity(AuxOp op) {
  switch (op) {
    case AuxOp::Time:
    case AuxOp::FromScalar: return 0;
    case AuxOp::Add:
    case AuxOp::Sub:
    case AuxOp::Mul:
    case AuxOp::Scale:
    case AuxOp::Div:
    case AuxOp::Asin:
    case AuxOp::Acos:
    case AuxOp::Atan: return 2;
    case AuxOp::Atan2: return 3;
    case AuxOp::Select:
    case AuxOp::LinComb: return 0;  // variadic
    default: return 1;
  }
}

[[noreturn]] void fail(int row, const std::string& what) {
  throw std::logic_error("invalid decomposition at u" + std::to_string(row) + ": " + what);
}

// A LinComb's args are its row terms' rows, in order; it starts with a row.
void verify_terms(const AuxVar& a, int row) {
  std::vector<int> rows;
  for (const LinTerm& t : a.terms)
    if (t.var >= 0) rows.push_back(t.var);
    else if (t.scaled) fail(row, "scaled scalar term");
  if (rows != a.args) fail(row, "linear combination's operands are not its terms' rows");
  if (a.terms.empty() || a.terms.front().var < 0) fail(row, "linear combination does not start with a row");
}

}  // namespace

void verify(const Decomposition& d) {
  if (static_cast<int>(d.state_names.size()) != d.n_states) fail(0, "state names do not match n_states");
  for (int v = d.n_states; v < d.n_vars(); ++v) {
    const AuxVar& a = d.var(v);
    const bool variadic = a.op == AuxOp::Select || a.op == AuxOp::LinComb;
    if (!variadic && a.args.size() != arity(a.op)) fail(v, "wrong number of operands");
    if (a.op == AuxOp::LinComb) verify_terms(a, v);
    if (a.op == AuxOp::Select && (a.args.empty() || a.index < 0)) fail(v, "malformed piecewise selection");
    for (int arg : a.args)
      if (arg < 0 || arg >= v) fail(v, "operand u" + std::to_string(arg) + " does not precede its user");
    if ((a.guard >= 0) != (a.guard_branch >= 0)) fail(v, "malformed branch guard");
    const bool first = a.op == AuxOp::Sin || a.op == AuxOp::Sinh;
    const bool second = a.op == AuxOp::Cos || a.op == AuxOp::Cosh;
    if (first || second) {
      const int expect = first ? v + 1 : v - 1;
      if (a.partner != expect || expect < d.n_states || expect >= d.n_vars()) fail(v, "pair is not adjacent");
      const AuxVar& p = d.var(expect);
      if (p.partner != v || p.args != a.args) fail(v, "pair partner mismatch");
      const AuxOp want = a.op == AuxOp::Sin    ? AuxOp::Cos
                         : a.op == AuxOp::Cos  ? AuxOp::Sin
                         : a.op == AuxOp::Sinh ? AuxOp::Cosh
                                               : AuxOp::Sinh;
      if (p.op != want) fail(v, "pair of the wrong kind");
    }
  }
  auto check_rows = [&](const std::vector<int>& rows, const char* what) {
    for (int r : rows)
      if (r < 0 || r >= d.n_vars()) fail(r, std::string(what) + " row out of range");
  };
  if (static_cast<int>(d.der_var.size()) != d.n_states) fail(0, "one derivative per state expected");
  check_rows(d.der_var, "derivative");
  check_rows(d.output_var, "output");
  check_rows(d.event_var, "event");
  check_rows(d.piecewise_arg_var, "piecewise argument");
  if (d.n_step_vars < d.n_states || d.n_step_vars > d.n_vars()) fail(d.n_step_vars, "n_step_vars out of range");
  auto in_step_prefix = [&](const std::vector<int>& rows, const char* what) {
    for (int r : rows)
      if (r >= d.n_step_vars) fail(r, std::string(what) + " row is not among the step rows");
  };
  in_step_prefix(d.der_var, "derivative");
  in_step_prefix(d.event_var, "event");
  in_step_prefix(d.piecewise_arg_var, "piecewise argument");
  in_step_prefix(d.table_arg_var, "table argument");
  for (int r : d.table_arg_var)
    if (r < -1 || r >= d.n_vars()) fail(r, "table argument row out of range");
}

std::string to_string(const Decomposition& d) {
  std::string out;
  out += "# model " + d.model_name + ": " + std::to_string(d.n_states) + " states, " + std::to_string(d.aux.size()) +
         " auxiliary variables\n";
  for (int v = d.n_states; v < d.n_vars(); ++v) {
    const AuxVar& a = d.var(v);
    out += "u" + std::to_string(v) + " = " + a.text;
    if (a.guard >= 0)
      out += "    [only in branch " + std::to_string(a.guard_branch) + " of piecewise#" + std::to_string(a.guard) + "]";
    out += "\n";
  }
  auto name = [&](int r) {
    return r < d.n_states ? d.state_names[static_cast<std::size_t>(r)] : "u" + std::to_string(r);
  };
  for (int i = 0; i < d.n_states; ++i)
    out += d.state_names[static_cast<std::size_t>(i)] + "' = " + name(d.der_var[static_cast<std::size_t>(i)]) + "\n";
  for (std::size_t i = 0; i < d.output_var.size(); ++i)
    out += "output " + d.output_names[i] + " = " + name(d.output_var[i]) + "\n";
  for (std::size_t i = 0; i < d.event_var.size(); ++i)
    out += "event " + d.event_names[i] + " = " + name(d.event_var[i]) + "\n";
  for (std::size_t i = 0; i < d.piecewise_arg_var.size(); ++i)
    out += "piecewise#" + std::to_string(i) + " switches on " + name(d.piecewise_arg_var[i]) + "\n";
  for (std::size_t i = 0; i < d.table_arg_var.size(); ++i)
    if (d.table_arg_var[i] >= 0)
      out += "table#" + std::to_string(i) + " switches on " + name(d.table_arg_var[i]) + "\n";
  return out;
}

}  // namespace taylorc
