#include "apps/reentry/campaign_batch_width.hpp"

namespace taylorc::reentry {

int choose_batch_width(const BatchWidthQuery& q) {
  if (q.requested != 0) return q.requested;
  if (!q.batchable || q.host_width <= 1) return 1;
  if (q.compiles && !q.cached && q.trajectories < kBatchCompilePaysFrom) return 1;
  return q.host_width;
}

}  // namespace taylorc::reentry
