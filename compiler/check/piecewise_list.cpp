#include <unordered_map>
#include <unordered_set>

#include "compiler/check/expr_builder.hpp"

namespace taylorc::check {

std::shared_ptr<const model::Expr> PiecewiseList::add(model::Piecewise entry) {
  auto node = std::make_shared<model::Expr>();
  node->kind = model::Expr::Kind::Piecewise;
  node->loc = entry.loc;
  pending_.push_back({node, std::move(entry)});
  return node;
}

void PiecewiseList::finish(model::Model& model) {
  std::unordered_map<const model::Expr*, std::size_t> pending_of;
  for (std::size_t i = 0; i < pending_.size(); ++i) pending_of[pending_[i].node.get()] = i;

  // Everything the model evaluates, walked once per shared node.
  std::vector<const model::Expr*> stack;
  const auto root = [&](const model::ExprPtr& e) {
    if (e) stack.push_back(e.get());
  };
  for (const auto& s : model.states) {
    root(s.initial);
    root(s.der);
  }
  for (const auto& o : model.outputs) root(o.expr);
  for (const auto& ev : model.events) {
    root(ev.function);
    for (const auto& a : ev.actions) root(a.value);
  }

  std::vector<bool> used(pending_.size(), false);
  std::unordered_set<const model::Expr*> seen;
  while (!stack.empty()) {
    const model::Expr* e = stack.back();
    stack.pop_back();
    if (!seen.insert(e).second) continue;
    for (const auto& a : e->args) stack.push_back(a.get());
    if (e->kind != model::Expr::Kind::Piecewise) continue;
    const std::size_t i = pending_of.at(e);
    used[i] = true;
    root(pending_[i].entry.argument);
    for (const auto& b : pending_[i].entry.branches) root(b);
  }

  for (std::size_t i = 0; i < pending_.size(); ++i) {
    if (!used[i]) continue;
    pending_[i].node->index = static_cast<int>(model.piecewise.size());
    model.piecewise.push_back(std::move(pending_[i].entry));
  }
  pending_.clear();
}

}  // namespace taylorc::check
