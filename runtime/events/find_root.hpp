// One entry point for every finder: the earliest crossing of the event
// function's step polynomial g(s) = sum_k g_k s^k over s between 0 and h.
//
//   polynomial  every crossing in the step, including a dip below zero and
//               back (poly_roots.hpp); the default.
//   ratio, muller, newton
//               the paper's finders: only where g(0) and g(h) differ in sign
//               (end_point_bracket.hpp); with several roots inside they find
//               one of them, not necessarily the earliest.
#pragma once

#include "runtime/events/muller_finder.hpp"
#include "runtime/events/newton_finder.hpp"
#include "runtime/events/poly_roots.hpp"
#include "runtime/events/ratio_finder.hpp"

namespace taylorc::events {

template <class T>
RootResult<T> find_root(FinderKind kind, std::span<const T> g, T h, Direction direction,
                        const RootOptions<T>& options = {}) {
  switch (kind) {
    case FinderKind::polynomial: return poly_earliest_root(g, h, direction);
    case FinderKind::ratio: return ratio_root(g, h, direction, options);
    case FinderKind::muller: return muller_root(g, h, direction, options);
    case FinderKind::newton: return newton_root(g, h, direction, options);
  }
  return {};
}

}  // namespace taylorc::events
