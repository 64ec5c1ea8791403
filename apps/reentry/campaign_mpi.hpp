// A campaign over MPI ranks (`mpirun -np P reentry montecarlo ...`): rank 0
// hands out the chunks of its ChunkQueue on request -- to its own threads
// and to every thread of the other ranks, one chunk at a time, so a slow
// rank takes fewer -- and receives the rows (as campaign CSV lines, which
// read back as the same doubles) into the same sink as its own; the other
// ranks only fly. The file is therefore the single-process file.
// Protocol (MPI_COMM_WORLD): a worker thread sends [first, count, rows of
// its last chunk] (tag 1), rank 0 answers [first, count] of the next chunk
// (tag 2; count 0: no more). MPI_THREAD_SERIALIZED: the threads of a rank
// take turns for each request/answer pair.
// Built without MPI (TAYLORC_WITH_MPI off), a process is rank 0 of 1 and
// one started by mpirun with several ranks says so and stops.
#pragma once

#include <atomic>

#include "apps/reentry/campaign_runner.hpp"

namespace taylorc::reentry {

// MPI_Init_thread when started by an MPI launcher (its environment), else
// nothing: rank 0 of 1. MPI_Finalize at the end (MPI_Abort when leaving by
// an exception, so the other ranks do not wait forever).
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
};

// Whether this build has MPI.
bool built_with_mpi();

// Flies every chunk `queue` (rank 0's) hands out over all ranks, `threads`
// per rank; `sink` is called on rank 0 only, one call at a time. Returns the
// sum of the threads over the ranks (on rank 0; its own on the others).
int fly_chunks_mpi(const MpiSession& mpi, const Campaign& campaign, ChunkQueue& queue, int threads,
                   const ChunkSink& sink, const std::atomic<bool>* stop);

}  // namespace taylorc::reentry
