// campaign_mpi.hpp with Open MPI (TAYLORC_WITH_MPI).
#include "apps/reentry/campaign_mpi.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "apps/reentry/campaign_csv.hpp"

namespace taylorc::reentry {

namespace {

constexpr int kRequestTag = 1, kReplyTag = 2;

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// [first, count] then the rows' CSV lines.
std::string encode(const Chunk& c, const std::vector<CampaignRow>& rows) {
  std::string msg(2 * sizeof(std::int64_t), '\0');
  const std::int64_t head[2] = {c.first, c.count};
  std::memcpy(msg.data(), head, sizeof head);
  for (const CampaignRow& r : rows) msg += format_campaign_row(r);
  return msg;
}

std::vector<CampaignRow> decode_rows(const std::string& msg, Chunk& c) {
  if (msg.size() < 2 * sizeof(std::int64_t)) throw std::runtime_error("MPI: a short message");
  std::int64_t head[2];
  std::memcpy(head, msg.data(), sizeof head);
  c = {head[0], head[1]};
  std::vector<CampaignRow> rows;
  std::size_t pos = sizeof head;
  while (pos < msg.size()) {
    const std::size_t nl = msg.find('\n', pos);
    CampaignRow r;
    if (nl == std::string::npos || !parse_campaign_row(msg.substr(pos, nl - pos), r))
      throw std::runtime_error("MPI: a malformed row from a rank");
    rows.push_back(std::move(r));
    pos = nl + 1;
  }
  if (static_cast<std::int64_t>(rows.size()) != c.count) throw std::runtime_error("MPI: a chunk with missing rows");
  return rows;
}

int rank0(const Campaign& campaign, ChunkQueue& queue, int threads, const ChunkSink& sink,
          const std::atomic<bool>* stop, int remote_threads) {
  std::mutex sink_mutex;
  const ChunkSink locked = [&](const Chunk& c, std::vector<CampaignRow>&& rows) {
    const std::lock_guard<std::mutex> lock(sink_mutex);
    sink(c, std::move(rows));
  };
  std::exception_ptr local_error;
  std::thread local([&] {
    try {
      fly_chunks(campaign, queue, threads, locked, stop);
    } catch (...) {
      local_error = std::current_exception();
      queue.stop();
    }
  });
  std::exception_ptr server_error;
  try {
    std::string buf;
    int remaining = remote_threads;
    while (remaining > 0) {
      if (stop && stop->load()) queue.stop();
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kRequestTag, MPI_COMM_WORLD, &flag, &st);
      if (!flag) {
        std::this_thread::sleep_for(std::chrono::microseconds(100));
        continue;
      }
      int bytes = 0;
      MPI_Get_count(&st, MPI_BYTE, &bytes);
      buf.resize(static_cast<std::size_t>(bytes));
      MPI_Recv(buf.data(), bytes, MPI_BYTE, st.MPI_SOURCE, kRequestTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      Chunk done;
      std::vector<CampaignRow> rows = decode_rows(buf, done);
      if (done.count > 0) locked(done, std::move(rows));
      const std::optional<Chunk> next = queue.next();
      const std::int64_t reply[2] = {next ? next->first : 0, next ? next->count : 0};
      MPI_Send(reply, 2, MPI_INT64_T, st.MPI_SOURCE, kReplyTag, MPI_COMM_WORLD);
      if (!next) --remaining;
    }
  } catch (...) {
    server_error = std::current_exception();
    queue.stop();
  }
  local.join();
  if (local_error) std::rethrow_exception(local_error);
  if (server_error) std::rethrow_exception(server_error);
  return resolve_threads(threads) + remote_threads;
}

void worker_rank(const Campaign& campaign, int threads) {
  std::mutex mpi_mutex;  // MPI_THREAD_SERIALIZED: one request/answer pair at a time
  const auto worker = [&] {
    Chunk last;
    std::vector<CampaignRow> rows;
    for (;;) {
      const std::string msg = encode(last, rows);
      std::int64_t reply[2];
      {
        const std::lock_guard<std::mutex> lock(mpi_mutex);
        MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_BYTE, 0, kRequestTag, MPI_COMM_WORLD);
        MPI_Recv(reply, 2, MPI_INT64_T, 0, kReplyTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      }
      if (reply[1] == 0) return;
      last = {reply[0], reply[1]};
      rows.clear();
      rows = campaign.fly_rows(last.first, last.count);
    }
  };
  run_on_threads(threads, worker);
}

}  // namespace

bool built_with_mpi() { return true; }

MpiSession::MpiSession() {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_SERIALIZED && size_ > 1) {
    if (rank_ == 0) std::fprintf(stderr, "reentry: error: the MPI library does not support MPI_THREAD_SERIALIZED\n");
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
}

MpiSession::~MpiSession() {
  if (!initialised_) return;
  if (std::uncaught_exceptions() > 0 && size_ > 1) MPI_Abort(MPI_COMM_WORLD, 2);
  MPI_Finalize();
}

int fly_chunks_mpi(const MpiSession& mpi, const Campaign& campaign, ChunkQueue& queue, int threads,
                   const ChunkSink& sink, const std::atomic<bool>* stop) {
  if (mpi.size() == 1) {
    fly_chunks(campaign, queue, threads, sink, stop);
    return resolve_threads(threads);
  }
  // Every rank's thread count to rank 0 (how many "no more" answers it sends).
  const int mine = resolve_threads(threads);
  std::vector<int> all(static_cast<std::size_t>(mpi.size()));
  MPI_Gather(&mine, 1, MPI_INT, all.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (mpi.rank() != 0) {
    worker_rank(campaign, threads);
    return mine;
  }
  int remote = 0;
  for (std::size_t r = 1; r < all.size(); ++r) remote += all[r];
  return rank0(campaign, queue, threads, sink, stop, remote);
}

}  // namespace taylorc::reentry
