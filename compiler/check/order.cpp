// Dependency order of consts, lets and outputs (any order in the file is
// allowed), found by an iterative depth-first search so that long chains of
// definitions cannot exhaust the stack.
#include <set>

#include "compiler/check/definitions.hpp"

namespace taylorc::check {

namespace {

// The names an expression reads as values (not called, not indexed: those
// are functions, tables and arrays, never definitions).
class NameCollector {
 public:
  explicit NameCollector(std::vector<const ast::Name*>& out) : out_(out) {}

  void operator()(const ast::Expr& e) {
    product(e.first);
    for (const auto& op : e.rest) product(op.operand);
  }
  void operator()(const ast::Number&) {}
  void operator()(const ast::Name& n) { out_.push_back(&n); }
  void operator()(const x3::forward_ast<ast::Call>& c) {
    for (const auto& a : c.get().args) (*this)(a);
  }
  void operator()(const x3::forward_ast<ast::Index>& i) { (*this)(i.get().index); }
  void operator()(const x3::forward_ast<ast::Piecewise>& p) {
    (*this)(p.get().argument);
    for (const auto& b : p.get().branches) {
      (*this)(b.bound);
      (*this)(b.value);
    }
    (*this)(p.get().otherwise);
  }
  void operator()(const x3::forward_ast<ast::Expr>& e) { (*this)(e.get()); }

 private:
  void product(const ast::Product& p) {
    power(p.first);
    for (const auto& op : p.rest) power(op.operand);
  }
  void power(const ast::Power& p) {
    boost::apply_visitor(*this, p.first.operand);
    for (const auto& op : p.rest) boost::apply_visitor(*this, op.operand.operand);
  }

  std::vector<const ast::Name*>& out_;
};

std::string cycle_message(const NamedExprs& defs, const std::vector<int>& cycle) {
  std::set<SymbolKind> kinds;
  std::string path;
  for (int i : cycle) kinds.insert(defs[i].kind);
  for (int i : cycle) path += defs[i].source.decl->name.text + " -> ";
  path += defs[cycle.front()].source.decl->name.text;
  const std::string among = kinds.size() > 1 ? "definitions" : std::string(kind_name(*kinds.begin())) + "s";
  return "cycle among " + among + ": " + path;
}

}  // namespace

std::vector<int> dependency_order(const NamedExprs& defs, const Scope& scope) {
  const int n = static_cast<int>(defs.size());
  std::vector<std::vector<int>> uses(n);
  for (int i = 0; i < n; ++i) {
    std::vector<const ast::Name*> names;
    NameCollector{names}(defs[i].source.decl->value);
    for (const ast::Name* name : names) {
      const Symbol* s = scope.find(name->text);
      if (s && (s->kind == SymbolKind::Const || s->kind == SymbolKind::Let || s->kind == SymbolKind::Output))
        uses[i].push_back(s->index);
    }
  }

  enum class Mark { New, Open, Done };
  std::vector<Mark> mark(n, Mark::New);
  std::vector<int> order;
  order.reserve(n);
  struct Frame {
    int def;
    std::size_t next;  // next entry of uses[def] to visit
  };
  std::vector<Frame> path;
  for (int root = 0; root < n; ++root) {
    if (mark[root] != Mark::New) continue;
    mark[root] = Mark::Open;
    path.push_back({root, 0});
    while (!path.empty()) {
      Frame& top = path.back();
      if (top.next == uses[top.def].size()) {
        mark[top.def] = Mark::Done;
        order.push_back(top.def);
        path.pop_back();
        continue;
      }
      const int used = uses[top.def][top.next++];
      if (mark[used] == Mark::Done) continue;
      if (mark[used] == Mark::Open) {
        std::vector<int> cycle;
        std::size_t k = 0;
        while (path[k].def != used) ++k;
        for (; k < path.size(); ++k) cycle.push_back(path[k].def);
        const auto& first = defs[cycle.front()].source;
        throw CompileError(first.loc(first.decl->name), cycle_message(defs, cycle));
      }
      mark[used] = Mark::Open;
      path.push_back({used, 0});
    }
  }
  return order;
}

}  // namespace taylorc::check
