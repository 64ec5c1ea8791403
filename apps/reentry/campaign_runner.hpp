// Flying a campaign on every core: indices handed out in chunks, in index
// order, to the threads of a TBB arena (no lock while flying; one per
// finished chunk), each finished chunk to a sink. The same chunks are what
// the MPI ranks are handed (campaign_mpi.hpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "apps/reentry/campaign.hpp"

namespace taylorc::reentry {

struct Chunk {
  std::int64_t first = 0, count = 0;
};

// The chunks of the indices [begin, end) of `size` indices each, handed
// out in index order (thread-safe). Once stop() is called it hands out no more.
class ChunkQueue {
 public:
  ChunkQueue(std::int64_t begin, std::int64_t end, std::int64_t size);
  std::optional<Chunk> next();
  void stop() { stopped_.store(true); }
  bool stopped() const { return stopped_.load(); }

 private:
  std::atomic<std::int64_t> next_;
  std::int64_t end_, size_;
  std::atomic<bool> stopped_{false};
};

// A chunk size for n indices on `workers` threads: small enough to balance
// and to show progress, large enough to cost nothing (1 ... 64; with
// batch_width > 1 at least 16 batches).
std::int64_t default_chunk_size(std::int64_t n, int workers, int batch_width = 1);

// Where finished chunks go; called from any thread, one call at a time.
using ChunkSink = std::function<void(const Chunk&, std::vector<CampaignRow>&&)>;

// Flies every chunk `queue` hands out on `threads` threads (0: all cores),
// returns when the queue is empty or stopped (chunks begun are finished).
// `stop` (may be null) is polled between trajectories' chunks: when set,
// the queue is stopped.
void fly_chunks(const Campaign& campaign, ChunkQueue& queue, int threads, const ChunkSink& sink,
                const std::atomic<bool>* stop = nullptr);

// The rows of one chunk, flown on `threads` threads (an MPI rank's chunk).
std::vector<CampaignRow> fly_chunk(const Campaign& campaign, const Chunk& chunk, int threads);

// The number of threads `threads` means (0: TBB's default, all cores).
int resolve_threads(int threads);

// `worker` on `threads` threads of a TBB arena at once; returns when all
// return (rethrows the first exception).
void run_on_threads(int threads, const std::function<void()>& worker);

}  // namespace taylorc::reentry
