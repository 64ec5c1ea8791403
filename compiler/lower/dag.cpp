#include "compiler/lower/dag.hpp"

#include <algorithm>
#include <bit>
#include <functional>

namespace taylorc::lower {

namespace {

void combine(std::size_t& seed, std::size_t v) { seed ^= v + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2); }

bool commutative(AuxOp op) { return op == AuxOp::Add || op == AuxOp::Mul; }

}  // namespace

std::size_t NodeHash::operator()(const Node& n) const {
  std::size_t h = std::hash<int>{}(static_cast<int>(n.op));
  combine(h, n.is_state ? 1u : 0u);
  for (int a : n.args) combine(h, std::hash<int>{}(a));
  combine(h, std::hash<int>{}(static_cast<int>(n.scalar.kind)));
  combine(h, std::hash<double>{}(n.scalar.value));
  combine(h, std::hash<int>{}(n.scalar.index));
  combine(h, n.scalar.reciprocal ? 1u : 0u);
  combine(h, std::hash<double>{}(n.exponent));
  combine(h, std::hash<int>{}(n.index));
  return h;
}

int Dag::intern(Node n) {
  if (commutative(n.op) && !n.is_state) std::sort(n.args.begin(), n.args.end());
  auto [it, inserted] = ids_.try_emplace(n, size());
  if (inserted) nodes_.push_back(std::move(n));
  return it->second;
}

int Dag::state(int i) {
  Node n;
  n.is_state = true;
  n.index = i;
  return intern(std::move(n));
}

}  // namespace taylorc::lower
