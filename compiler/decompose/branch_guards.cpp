// Branch guards: which rows only one piecewise branch needs.
//
// A piecewise definition is a Select over all its branches' rows, but at any
// time only the active branch is read. Walking the rows from the last to the
// first, each row collects the conditions under which its users need it:
// always (a root, or any unconditional user) or "piecewise i is in branch j"
// (the j-th operand of Select i, or a user with that guard). Two different
// conditions make the row unconditional. A guard may be weaker than the exact
// condition (nested piecewise keep only the innermost), never stronger, so a
// guarded row is computed whenever it is needed.
#include <algorithm>

#include "compiler/decompose/decomposition.hpp"

namespace taylorc {

namespace {

struct Need {
  enum class Kind { None, Always, Branch } kind = Kind::None;
  int piecewise = -1;
  int branch = -1;

  static Need always() { return {Kind::Always, -1, -1}; }
  static Need when(int piecewise, int branch) { return {Kind::Branch, piecewise, branch}; }

  void add(const Need& other) {
    if (other.kind == Kind::None || kind == Kind::Always) return;
    if (kind == Kind::None) {
      *this = other;
      return;
    }
    if (other.kind == Kind::Always || other.piecewise != piecewise || other.branch != branch) *this = always();
  }
};

}  // namespace

void assign_branch_guards(Decomposition& d) {
  std::vector<Need> need(static_cast<std::size_t>(d.n_vars()));
  auto root = [&](int v) {
    if (v >= 0) need[static_cast<std::size_t>(v)] = Need::always();
  };
  for (const auto* rows : {&d.der_var, &d.output_var, &d.event_var, &d.piecewise_arg_var, &d.table_arg_var})
    for (int v : *rows) root(v);

  for (int v = d.n_vars() - 1; v >= d.n_states; --v) {
    AuxVar& a = d.aux[static_cast<std::size_t>(v - d.n_states)];
    Need& mine = need[static_cast<std::size_t>(v)];
    // A pair is computed by its first row: both rows share one condition
    // (all users of both come after the pair, so both needs are final here).
    if (a.partner >= 0) {
      mine.add(need[static_cast<std::size_t>(a.partner)]);
      need[static_cast<std::size_t>(a.partner)].add(mine);
    }
    if (mine.kind == Need::Kind::None) mine = Need::always();  // not expected; be safe
    a.guard = mine.kind == Need::Kind::Branch ? mine.piecewise : -1;
    a.guard_branch = mine.kind == Need::Kind::Branch ? mine.branch : -1;
    for (std::size_t j = 0; j < a.args.size(); ++j) {
      const int arg = a.args[j];
      const bool sole_branch_operand = a.op == AuxOp::Select && std::count(a.args.begin(), a.args.end(), arg) == 1;
      need[static_cast<std::size_t>(arg)].add(sole_branch_operand ? Need::when(a.index, static_cast<int>(j)) : mine);
    }
  }
}

}  // namespace taylorc
