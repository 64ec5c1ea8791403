// The grid of a propagate_grid call, checked the same way by every
// integrator (Taylor, RKF5(6), odeint).
#pragma once

#include <cstddef>
#include <vector>

#include "runtime/kernel/scalar_math.hpp"

namespace taylorc {

// The direction of integration (+1 or -1) the grid implies from the current
// time, or 0 for an invalid grid: empty, a non-finite time, a first time
// behind the current one, or not monotone in that direction (repeated times
// are allowed). distance_to(t) is t minus the current time
// (ExtendedTime::distance_to, so that a double-length time compares exactly).
template <class T, class DistanceTo>
int grid_direction(const std::vector<T>& grid, DistanceTo&& distance_to) {
  if (grid.empty()) return 0;
  for (const T& g : grid)
    if (!math::isfinite(g)) return 0;
  const int direction = distance_to(grid.back()) < T(0) ? -1 : 1;
  if (!(T(direction) * distance_to(grid.front()) >= T(0))) return 0;
  for (std::size_t j = 1; j < grid.size(); ++j)
    if (!(T(direction) * (grid[j] - grid[j - 1]) >= T(0))) return 0;
  return direction;
}

}  // namespace taylorc
