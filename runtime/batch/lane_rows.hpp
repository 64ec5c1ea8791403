// The rows a lane's step reads, split out of a batch tape for every lane at
// once, right after the batch jet (BatchTaylorIntegrator::compute_jets):
// each coefficient's W lanes are one contiguous load, and the tape's lines
// are read while the jet has just written them, where a gather per lane
// read each line W times, spread over the round. A lane's rows land
// contiguously, so its jet call copies them whole (LaneKernel::jet).
#pragma once

#include <cstddef>
#include <vector>

namespace taylorc {

namespace detail {
template <int W, class T>
void split_lane_rows(const T* batch, const std::vector<int>& rows, std::size_t n, std::size_t w, T* const* lanes) {
  const std::size_t width = W > 0 ? static_cast<std::size_t>(W) : w;
  std::size_t at = 0;  // row i, coefficient k of a lane: at = i n + k
  for (int v : rows) {
    const T* src = batch + static_cast<std::size_t>(v) * n * width;
    for (std::size_t k = 0; k < n; ++k, ++at, src += width)
      for (std::size_t j = 0; j < width; ++j) lanes[j][at] = src[j];
  }
}
}  // namespace detail

// lanes[j][i (order + 1) + k] = coefficient k of row rows[i], lane j of the
// lane-minor batch tape `batch` (width lanes).
template <class T>
void split_lane_rows(const T* batch, const std::vector<int>& rows, int order, int width, T* const* lanes) {
  const std::size_t n = static_cast<std::size_t>(order + 1), w = static_cast<std::size_t>(width);
  switch (width) {
    case 2: return detail::split_lane_rows<2>(batch, rows, n, w, lanes);
    case 4: return detail::split_lane_rows<4>(batch, rows, n, w, lanes);
    case 8: return detail::split_lane_rows<8>(batch, rows, n, w, lanes);
    default: return detail::split_lane_rows<0>(batch, rows, n, w, lanes);
  }
}

}  // namespace taylorc
