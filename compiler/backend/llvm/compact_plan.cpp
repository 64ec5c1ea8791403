#include "compiler/backend/llvm/compact_plan.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <map>
#include <numeric>
#include <tuple>
#include <utility>

namespace taylorc::llvm_backend {

namespace {

bool has_scalar(AuxOp op) {
  switch (op) {
    case AuxOp::FromScalar:
    case AuxOp::AddScalar:
    case AuxOp::SubScalar:
    case AuxOp::ScalarSub:
    case AuxOp::MulScalar:
    case AuxOp::DivScalar:
    case AuxOp::ScalarDiv: return true;
    default: return false;
  }
}

// Sorts by guard, keeping the order of equal guards (what std::stable_sort
// does; its temporary buffer is deprecated in GCC 12's libstdc++ and warns).
template <class Items>
void order_by_guard(Items& items) {
  std::vector<std::size_t> order(items.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (items[a].guard < items[b].guard) return true;
    if (items[b].guard < items[a].guard) return false;
    return a < b;
  });
  Items sorted;
  sorted.reserve(items.size());
  for (std::size_t i : order) sorted.push_back(std::move(items[i]));
  items = std::move(sorted);
}

class SlotTable {
 public:
  explicit SlotTable(std::vector<CompactPlan::Slot>& slots) : slots_(slots) { constant(0.0); }

  int time() {
    if (time_ < 0) {
      time_ = static_cast<int>(slots_.size());
      slots_.push_back({true, {}});
    }
    return time_;
  }
  int constant(double v) { return scalar(Scalar{Scalar::Kind::Const, v, -1}); }
  int scalar(const Scalar& s, bool negate = false) {
    // -c is the constant -c (1/(-v) == -(1/v): rounding is symmetric).
    if (negate && s.kind == Scalar::Kind::Const) {
      Scalar minus = s;
      minus.value = -s.value;
      return scalar(minus);
    }
    // Constants by bit pattern (so -0.0 and 0.0 stay distinct) and
    // reciprocal flag, others by index.
    const bool is_const = s.kind == Scalar::Kind::Const;
    const auto key = std::make_tuple(static_cast<int>(s.kind), is_const ? std::bit_cast<std::uint64_t>(s.value) : 0u,
                                     is_const ? (s.reciprocal ? 1 : 0) : s.index, negate);
    auto [it, inserted] = ids_.emplace(key, static_cast<int>(slots_.size()));
    if (inserted) slots_.push_back({false, s, negate});
    return it->second;
  }

 private:
  std::vector<CompactPlan::Slot>& slots_;
  std::map<std::tuple<int, std::uint64_t, int, bool>, int> ids_;
  int time_ = -1;
};

}  // namespace

CompactPlan plan_compact(const Decomposition& d) {
  CompactPlan plan;
  SlotTable slots(plan.slots);
  std::vector<int> level(static_cast<std::size_t>(d.n_vars()), 0);
  // Per level: (op, guard) -> group index, keeping groups in first-appearance order.
  using GroupKey = std::pair<AuxOp, CompactPlan::Guard>;
  std::vector<std::map<GroupKey, std::size_t>> step_groups, output_groups;

  for (int v = d.n_states; v < d.n_vars(); ++v) {
    const AuxVar& a = d.var(v);
    // Output rows run after all step rows are done: only output operands
    // count for their level.
    const bool output = v >= d.n_step_vars;
    int lv = 1;
    for (int arg : a.args)
      if (!output || arg >= d.n_step_vars) lv = std::max(lv, level[static_cast<std::size_t>(arg)] + 1);
    level[static_cast<std::size_t>(v)] = lv;
    // The second row of a pair is computed with the first.
    if (a.op == AuxOp::Cos || a.op == AuxOp::Cosh) continue;

    auto& levels = output ? plan.output_levels : plan.step_levels;
    auto& group_of = output ? output_groups : step_groups;
    const auto li = static_cast<std::size_t>(lv - 1);
    if (levels.size() <= li) {
      levels.resize(li + 1);
      group_of.resize(li + 1);
    }
    CompactPlan::Level& L = levels[li];
    const CompactPlan::Guard guard{a.guard, a.guard < 0 ? -1 : a.guard_branch};
    if (a.op == AuxOp::Select) {
      L.selections.push_back({v, a.index, a.args, guard});
      continue;
    }
    CompactPlan::Entry e;
    e.w = v;
    auto arg = [&](std::size_t i) { return i < a.args.size() ? a.args[i] : 0; };
    e.a = arg(0);
    e.b = arg(1);
    e.c = (a.op == AuxOp::Sin || a.op == AuxOp::Sinh) ? a.partner : arg(2);
    if (a.op == AuxOp::Time) e.slot = slots.time();
    else if (a.op == AuxOp::Pow) e.slot = slots.constant(a.exponent);
    else if (has_scalar(a.op)) e.slot = slots.scalar(a.scalar);
    for (const LinTerm& t : a.terms)
      e.terms.push_back(
          {t.var, t.var >= 0 && !t.scaled ? slots.constant(t.negate ? -1.0 : 1.0) : slots.scalar(t.scalar, t.negate)});

    auto [it, inserted] = group_of[li].emplace(GroupKey{a.op, guard}, L.groups.size());
    if (inserted) L.groups.push_back({a.op, guard, {}});
    L.groups[it->second].entries.push_back(e);
  }
  for (auto* levels : {&plan.step_levels, &plan.output_levels})
    for (CompactPlan::Level& L : *levels) {
      order_by_guard(L.groups);
      order_by_guard(L.selections);
    }
  return plan;
}

}  // namespace taylorc::llvm_backend
