// One Taylor cell of `reentry tables --batch W` (tables.hpp): the trajectories
// of a chunk flown W at a time in the lanes of a BatchTaylorIntegrator
// (docs/batch.md), each one the scalar flight's propagate_until (the
// integrator alone, as the paper times it). The batch kernel's lanes are the
// scalar kernel bit for bit, so every flight ends as Simulator::fly's does.
#pragma once

#include <cstdint>
#include <vector>

#include "apps/reentry/campaign.hpp"

namespace taylorc::reentry {

// How each flight of a cell ended.
struct LaneCellFlights {
  double cpu_s = 0;                  // the whole cell on this thread's CPU clock
  std::vector<char> terminal, taem;  // per trajectory of the chunk
};

// Flies trajectories [first, first + count) of `campaign` (batch_width() > 1)
// with TSI at tolerance `eps` and fixed order `order` (0: automatic).
// Drawing the trajectories and their winds is not timed; their starts
// (tables from the controls and the wind) are, as in Simulator::fly.
LaneCellFlights fly_cell_in_lanes(const Campaign& campaign, const std::vector<FlightSpec>& specs, double eps,
                                  int order);

}  // namespace taylorc::reentry
