// Compiled objects on disk, so that a second process (the next Monte Carlo
// batch, the next test run) links instead of compiling.
//
// One file per key, <model>-<key prefix>.tjo:
//   header: magic "TAYLORCJ", format version, header size, the full key,
//           payload size, payload checksum (xxh3-64), IR instruction count,
//           header checksum
//   payload: the relocatable object file
// A file that does not check out in every field (truncated, flipped bytes,
// another format version or key) is reported on stderr
//   taylorc: warning: cache entry PATH is corrupt (WHY); rebuilding
// and never loaded. Entries are written to a unique temporary file and
// renamed into place, so concurrent processes see either nothing or a
// complete entry.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "compiler/backend/llvm/cache_key.hpp"

namespace taylorc::llvm_backend {

struct DiskEntry {
  std::string object;
  std::size_t ir_instructions = 0;
};

class DiskCache {
 public:
  explicit DiskCache(std::filesystem::path dir) : dir_(std::move(dir)) {}

  // The directory JitOptions select (see jit_options.hpp), or none if the
  // disk cache is disabled.
  static std::optional<std::filesystem::path> directory_for(const JitOptions& opts);

  std::filesystem::path entry_path(const CacheKey& key, const std::string& model_name) const;

  // nullopt if there is no entry or it is corrupt (then with the warning).
  std::optional<DiskEntry> load(const CacheKey& key, const std::string& model_name) const;
  // Failures to write only warn: the cache is an optimisation.
  void store(const CacheKey& key, const std::string& model_name, const DiskEntry& entry) const;

  static void warn_corrupt(const std::filesystem::path& path, const std::string& why);

 private:
  std::filesystem::path dir_;
};

}  // namespace taylorc::llvm_backend
