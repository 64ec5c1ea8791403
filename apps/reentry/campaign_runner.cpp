#include "apps/reentry/campaign_runner.hpp"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

namespace taylorc::reentry {

ChunkQueue::ChunkQueue(std::int64_t begin, std::int64_t end, std::int64_t size)
    : next_(begin), end_(end), size_(std::max<std::int64_t>(1, size)) {}

std::optional<Chunk> ChunkQueue::next() {
  if (stopped_.load()) return std::nullopt;
  const std::int64_t first = next_.fetch_add(size_);
  if (first >= end_) return std::nullopt;
  return Chunk{first, std::min(size_, end_ - first)};
}

std::int64_t default_chunk_size(std::int64_t n, int workers, int batch_width) {
  // About 16 chunks per worker, at most 64 trajectories (~0.1 s) each; in
  // batch mode at least 16 batches, so that the ragged last rounds of a
  // chunk (lanes idle when no trajectory is left) cost little.
  const std::int64_t chunk = std::clamp<std::int64_t>(n / (16 * std::max(1, workers)), 1, 64);
  return batch_width > 1 ? std::max<std::int64_t>(chunk, 16 * batch_width) : chunk;
}

int resolve_threads(int threads) { return threads > 0 ? threads : tbb::info::default_concurrency(); }

void fly_chunks(const Campaign& campaign, ChunkQueue& queue, int threads, const ChunkSink& sink,
                const std::atomic<bool>* stop) {
  const int T = resolve_threads(threads);
  std::mutex sink_mutex;
  const auto worker = [&] {
    for (;;) {
      if (stop && stop->load()) queue.stop();
      const std::optional<Chunk> c = queue.next();
      if (!c) return;
      std::vector<CampaignRow> rows = campaign.fly_rows(c->first, c->count);
      const std::lock_guard<std::mutex> lock(sink_mutex);
      try {
        sink(*c, std::move(rows));
      } catch (...) {
        queue.stop();  // the other workers end after their chunk
        throw;
      }
    }
  };
  // T workers pulling chunks in index order (a parallel_for would split the
  // range and finish its halves far apart: the ordered writer would hold rows).
  run_on_threads(T, worker);
}

void run_on_threads(int threads, const std::function<void()>& worker) {
  const int T = resolve_threads(threads);
  tbb::task_arena arena(T);
  arena.execute([&] {
    tbb::task_group g;
    for (int t = 0; t < T; ++t) g.run(worker);
    g.wait();
  });
}

std::vector<CampaignRow> fly_chunk(const Campaign& campaign, const Chunk& chunk, int threads) {
  std::vector<CampaignRow> rows(static_cast<std::size_t>(chunk.count));
  tbb::task_arena arena(resolve_threads(threads));
  arena.execute([&] {
    // Ranges of at least a batch, flown by fly_rows.
    const auto grain = static_cast<std::int64_t>(campaign.batch_width());
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, chunk.count, grain),
                      [&](const tbb::blocked_range<std::int64_t>& r) {
                        std::vector<CampaignRow> part = campaign.fly_rows(chunk.first + r.begin(), r.size());
                        std::move(part.begin(), part.end(), rows.begin() + r.begin());
                      });
  });
  return rows;
}

}  // namespace taylorc::reentry
