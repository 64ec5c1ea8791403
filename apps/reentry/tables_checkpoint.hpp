// reentry tables --checkpoint: the chunks flown so far, one JSON line each,
// after a header line with the options they were flown with. A run with
// --resume reads them back (a torn last line, from a kill mid-write, is
// dropped) and flies only the chunks that are missing.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace taylorc::reentry {

// One cell's sums over the trajectories of a chunk.
struct CellSums {
  double cpu_s = 0;
  std::int64_t terminal = 0, taem = 0;
};

// One chunk of one wind case: every cell's sums over trajectories [first, first + count).
struct ChunkSums {
  bool wind = false;
  std::int64_t first = 0, count = 0;
  std::vector<CellSums> cells;  // in the cell plan's order
};

class TablesCheckpoint {
 public:
  // create: a new file (it must not exist: say --resume or remove it);
  // resume: reads it and goes on appending; read: reads it only (safe while
  // another run appends to it). resume and read throw std::invalid_argument
  // if it was written with other options than `identity`.
  enum class Mode { create, resume, read };
  TablesCheckpoint(std::string path, const nlohmann::ordered_json& identity, Mode mode);
  const std::vector<ChunkSums>& chunks() const { return chunks_; }
  // Appends one chunk and flushes it to the file (not in Mode::read).
  void append(const ChunkSums& c);

 private:
  std::string path_;
  std::vector<ChunkSums> chunks_;
  std::ofstream out_;
};

}  // namespace taylorc::reentry
