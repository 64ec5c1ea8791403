// campaign_mpi.hpp in a build without MPI (TAYLORC_WITH_MPI off): one process.
#include <cstdlib>
#include <stdexcept>

#include "apps/reentry/campaign_mpi.hpp"

namespace taylorc::reentry {

bool built_with_mpi() { return false; }

MpiSession::MpiSession() {
  const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (n && std::atoi(n) > 1)
    throw std::runtime_error("this reentry was built without MPI (TAYLORC_WITH_MPI=OFF): run it without mpirun");
}

MpiSession::~MpiSession() = default;

int fly_chunks_mpi(const MpiSession&, const Campaign& campaign, ChunkQueue& queue, int threads, const ChunkSink& sink,
                   const std::atomic<bool>* stop) {
  fly_chunks(campaign, queue, threads, sink, stop);
  return resolve_threads(threads);
}

}  // namespace taylorc::reentry
