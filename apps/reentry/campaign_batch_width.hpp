// `reentry montecarlo --batch auto`: how many trajectories per kernel call
// (docs/batch.md). The batch kernel is worth its compilation only when the
// campaign is long enough to earn it back; once it is in the JIT's cache
// (memory or disk) it costs milliseconds and the widest native width wins.
#pragma once

#include <cstdint>

namespace taylorc::reentry {

// Below this many trajectories a cold batch kernel costs more wall time
// than it saves (HORUS: a compilation of ~0.3-1 s against ~0.3-0.6 ms saved
// per trajectory at W = 4, docs/batch.md).
inline constexpr std::int64_t kBatchCompilePaysFrom = 2000;

struct BatchWidthQuery {
  int requested = 0;       // CampaignOptions::batch: 0 auto, else the width
  bool batchable = false;  // tsi on a backend with batch kernels
  bool compiles = false;   // the batch kernel is JIT code (the interpreter needs none)
  bool cached = false;     // ... and its code is in the cache (batch_kernel_cached)
  int host_width = 1;      // host_batch_width()
  std::int64_t trajectories = 0;
};

// The width to fly with: the requested one, else (auto) 1 if not batchable
// or if a cold compilation would not pay, else the host's widest.
int choose_batch_width(const BatchWidthQuery& q);

}  // namespace taylorc::reentry
