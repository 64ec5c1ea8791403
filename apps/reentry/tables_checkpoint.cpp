// reentry tables --checkpoint (tables_checkpoint.hpp).
#include "apps/reentry/tables_checkpoint.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace taylorc::reentry {

namespace {

constexpr const char* kFormat = "taylorc-tables-checkpoint-1";

nlohmann::ordered_json chunk_json(const ChunkSums& c) {
  nlohmann::ordered_json cells = nlohmann::ordered_json::array();
  for (const CellSums& s : c.cells) cells.push_back({s.cpu_s, s.terminal, s.taem});
  return {{"wind", c.wind ? "random" : "none"}, {"first", c.first}, {"count", c.count}, {"cells", cells}};
}

ChunkSums parse_chunk(const nlohmann::ordered_json& j) {
  ChunkSums c;
  c.wind = j.at("wind").get<std::string>() == "random";
  c.first = j.at("first").get<std::int64_t>();
  c.count = j.at("count").get<std::int64_t>();
  for (const auto& s : j.at("cells"))
    c.cells.push_back({s.at(0).get<double>(), s.at(1).get<std::int64_t>(), s.at(2).get<std::int64_t>()});
  if (c.first < 0 || c.count <= 0) throw std::invalid_argument("bad chunk range");
  return c;
}

}  // namespace

TablesCheckpoint::TablesCheckpoint(std::string path, const nlohmann::ordered_json& identity, Mode mode)
    : path_(std::move(path)) {
  const nlohmann::ordered_json header = {{"format", kFormat}, {"options", identity}};
  std::string kept;  // the header and every complete chunk line, rewritten below
  if (mode == Mode::read && !std::filesystem::exists(path_))
    throw std::invalid_argument("--checkpoint: '" + path_ + "' does not exist");
  if (mode != Mode::create && std::filesystem::exists(path_)) {
    std::ifstream in(path_);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      const bool complete = !in.eof();  // a last line without its newline was torn by a kill
      if (!complete) break;
      nlohmann::ordered_json j;
      try {
        j = nlohmann::ordered_json::parse(line);
        if (number == 1) {
          if (j.value("format", "") != kFormat) throw std::invalid_argument("not a tables checkpoint");
          if (identity != j.at("options"))
            throw std::invalid_argument("it was written with other options: " + j.at("options").dump());
        } else {
          chunks_.push_back(parse_chunk(j));
        }
      } catch (const std::exception& e) {
        throw std::invalid_argument("--resume: '" + path_ + "' line " + std::to_string(number) + ": " + e.what());
      }
      kept += line + '\n';
    }
    if (number == 0) throw std::invalid_argument("--resume: '" + path_ + "' is empty");
    if (mode == Mode::read) return;
    // Drop a torn last line so that the next append starts a line of its own.
    std::filesystem::resize_file(path_, kept.size());
  } else {
    if (std::filesystem::exists(path_))
      throw std::invalid_argument("--checkpoint: '" + path_ + "' exists (add --resume to go on with it, or remove it)");
    std::ofstream create(path_);
    create << header.dump() << '\n';
    if (!create) throw std::runtime_error("cannot write '" + path_ + "'");
  }
  out_.open(path_, std::ios::app);
  if (!out_) throw std::runtime_error("cannot write '" + path_ + "'");
}

void TablesCheckpoint::append(const ChunkSums& c) {
  if (!out_.is_open()) throw std::logic_error("TablesCheckpoint::append on a file opened to read");
  out_ << chunk_json(c).dump() << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write '" + path_ + "'");
  chunks_.push_back(c);
}

}  // namespace taylorc::reentry
