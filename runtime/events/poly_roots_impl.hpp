// Definitions for poly_roots.hpp (templates; double and long double are
// instantiated once in root_finders.cpp).
#pragma once

#include <limits>
#include <vector>

#include "runtime/events/bracket_polish.hpp"
#include "runtime/events/poly_roots.hpp"

namespace taylorc::events {
namespace detail {

template <class T>
constexpr int mantissa_digits() {
#ifdef TAYLORC_HAS_FLOAT128
  if constexpr (std::is_same_v<T, __float128>) return FLT128_MANT_DIG;
  else
#endif
    return std::numeric_limits<T>::digits;
}

// Reused buffers (one set per thread), so that repeated calls do not allocate.
template <class T>
struct PolyRootScratch {
  struct Node {
    T a, b;  // interval in x = s/h
    int depth;
  };
  std::vector<T> pool;      // local polynomial of stack entry i at i * n
  std::vector<T> counting;  // Descartes transform
  std::vector<T> work;      // re-centred copy for exact zeros
  std::vector<Node> stack;
  std::vector<Node> leaves;
  std::vector<PolyRoot<T>> crossings;
};

template <class T>
PolyRootScratch<T>& poly_root_scratch() {
  thread_local PolyRootScratch<T> scratch;
  return scratch;
}

// Upper bound (capped at 2) on the roots of q in (0, 1), by Descartes' rule
// on (1+y)^n q(1/(1+y)).
template <class T>
int descartes_bound(std::span<const T> q, std::span<T> tmp) {
  if (sign_changes(q, 1) == 0) return 0;  // not even a root in (0, inf)
  const std::size_t n = q.size();
  for (std::size_t k = 0; k < n; ++k) tmp[k] = q[n - 1 - k];
  taylor_shift_by_one(tmp);
  return sign_changes(std::span<const T>(tmp), 2);
}

struct IsolationStats {
  RootStatus status = RootStatus::ok;
  int nodes = 0;
};

// Leaves: a partition of [0, 1] into intervals holding at most one root,
// in increasing x (depth first, left child first).
template <class T>
IsolationStats isolate(std::span<const T> g, T h, PolyRootScratch<T>& ws) {
  using Node = typename PolyRootScratch<T>::Node;
  const std::size_t n = g.size();
  const int max_depth = mantissa_digits<T>();
  const int max_nodes = 16 * max_depth * static_cast<int>(n);
  ws.pool.resize(static_cast<std::size_t>(max_depth + 2) * n);
  ws.counting.resize(n);
  ws.stack.clear();
  ws.leaves.clear();
  auto slot = [&](std::size_t i) { return std::span<T>(ws.pool.data() + i * n, n); };

  IsolationStats stats;
  rescale_to_unit(g, h, slot(0));
  ws.stack.push_back(Node{T(0), T(1), 0});
  while (!ws.stack.empty()) {
    const std::size_t top = ws.stack.size() - 1;
    const Node node = ws.stack.back();
    if (stats.nodes >= max_nodes) {
      stats.status = RootStatus::iteration_limit;  // classify what is left as is
      ws.leaves.push_back(node);
      ws.stack.pop_back();
      continue;
    }
    ++stats.nodes;
    const std::span<T> q = slot(top);
    if (node.depth >= max_depth || descartes_bound(std::span<const T>(q), std::span<T>(ws.counting)) < 2) {
      ws.leaves.push_back(node);
      ws.stack.pop_back();
      continue;
    }
    // Left half: q(y/2) (exact scaling). Right half: the left one shifted by 1.
    const std::span<T> left = slot(top + 1);
    T scale = T(1);
    for (std::size_t k = 0; k < n; ++k, scale *= T(0.5)) left[k] = q[k] * scale;
    for (std::size_t k = 0; k < n; ++k) q[k] = left[k];
    taylor_shift_by_one(q);
    const T mid = node.a + (node.b - node.a) / T(2);
    ws.stack.back() = Node{mid, node.b, node.depth + 1};
    ws.stack.push_back(Node{node.a, mid, node.depth + 1});
  }
  return stats;
}

// All crossings, in increasing |s|, before the direction filter.
template <class T>
IsolationStats find_crossings(std::span<const T> g, T h, PolyRootScratch<T>& ws) {
  IsolationStats stats = isolate(g, h, ws);
  ws.work.resize(g.size());
  ws.crossings.clear();
  const bool forward = h > T(0);
  auto sides_at = [&](T s, T value) {
    if (value != T(0)) return ZeroSides{sign_of(value), sign_of(value)};
    return zero_sides(g, s, std::span<T>(ws.work));
  };
  auto add_point_crossing = [&](T s, T value, ZeroSides sides) {
    if (value == T(0) && sides.before != 0 && sides.after != 0 && sides.before != sides.after)
      ws.crossings.push_back({s, crossing_with_sign_after(sides.after)});
  };

  const int max_polish = 4 * mantissa_digits<T>();
  T s_a = T(0), v_a = g[0];
  ZeroSides sides_a = sides_at(s_a, v_a);
  add_point_crossing(s_a, v_a, sides_a);
  for (const auto& leaf : ws.leaves) {
    const T s_b = leaf.b == T(1) ? h : h * leaf.b;
    const T v_b = poly_eval(g, s_b);
    const ZeroSides sides_b = sides_at(s_b, v_b);
    // Signs just inside the leaf at each end.
    const int in_a = forward ? sides_a.after : sides_a.before;
    const int in_b = forward ? sides_b.before : sides_b.after;
    if (in_a != 0 && in_b != 0 && in_a != in_b) {
      const T lo = forward ? s_a : s_b, hi = forward ? s_b : s_a;
      const int sign_lo = forward ? in_a : in_b;
      const PolishResult<T> p =
          polish_bracketed(g, lo, hi, forward ? v_a : v_b, forward ? v_b : v_a, sign_lo, T(0), max_polish);
      if (!p.converged) stats.status = RootStatus::iteration_limit;
      ws.crossings.push_back({p.s, crossing_with_sign_after(-sign_lo)});
    }
    add_point_crossing(s_b, v_b, sides_b);
    s_a = s_b;
    v_a = v_b;
    sides_a = sides_b;
  }

  // A down-up (or up-down) pair whose dip is within g's rounding error is a
  // double root split by rounding, not two events.
  const T noise_factor = T(2 * g.size()) * math::epsilon<T>();
  std::size_t kept = 0;
  for (const PolyRoot<T>& c : ws.crossings) {
    if (kept > 0 && ws.crossings[kept - 1].crossing != c.crossing) {
      const T mid = ws.crossings[kept - 1].s + (c.s - ws.crossings[kept - 1].s) / T(2);
      if (math::fabs(poly_eval(g, mid)) <= noise_factor * poly_eval_abs(g, mid)) {
        --kept;
        continue;
      }
    }
    ws.crossings[kept++] = c;
  }
  ws.crossings.resize(kept);
  return stats;
}

// Common checks; true if the search must go on.
template <class T>
bool screen(std::span<const T> g, T h, RootStatus& status) {
  status = RootStatus::ok;
  if (excludes_roots(g, h)) return false;
  if (g.empty() || all_zero(g)) {
    status =
        (g.empty() || all_finite(g)) && math::isfinite(h) ? RootStatus::zero_polynomial : RootStatus::non_finite_input;
    return false;
  }
  if (!math::isfinite(h) || !all_finite(g)) {
    status = RootStatus::non_finite_input;
    return false;
  }
  return h != T(0) && g.size() > 1;  // an empty step, or a non-zero constant
}

}  // namespace detail

template <class T>
PolyRoots<T> poly_roots(std::span<const T> g, T h, Direction direction) {
  PolyRoots<T> out;
  if (!detail::screen(g, h, out.status)) return out;
  auto& ws = detail::poly_root_scratch<T>();
  const detail::IsolationStats stats = detail::find_crossings(g, h, ws);
  out.status = stats.status;
  out.nodes = stats.nodes;
  for (const PolyRoot<T>& c : ws.crossings)
    if (accepts(direction, c.crossing)) out.roots.push_back(c);
  return out;
}

template <class T>
RootResult<T> poly_earliest_root(std::span<const T> g, T h, Direction direction) {
  RootResult<T> r;
  if (!detail::screen(g, h, r.status)) return r;
  auto& ws = detail::poly_root_scratch<T>();
  const detail::IsolationStats stats = detail::find_crossings(g, h, ws);
  r.status = stats.status;
  r.iterations = stats.nodes;
  for (const PolyRoot<T>& c : ws.crossings) {
    if (!accepts(direction, c.crossing)) continue;
    r.found = true;
    r.s = c.s;
    r.crossing = c.crossing;
    break;
  }
  return r;
}

}  // namespace taylorc::events
