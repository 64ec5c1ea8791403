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
// and never loaded. Entries are written to a unique private (0600) temporary
// file and renamed into place, so concurrent processes and threads see either
// nothing or a complete entry. An entry that is not a regular file owned by
// the user and writable by nobody else is not loaded either (it is executable
// code, see cache_directory.hpp and docs/jit-cache.md). A failed write (full
// disk, read-only directory) warns once per directory and process; the
// kernel compiled in memory is used. After each write the least recently
// used entries go until the directory holds at most cache_max_bytes().
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "compiler/backend/llvm/cache_key.hpp"
#include "compiler/backend/llvm/jit_options.hpp"

namespace taylorc::llvm_backend {

struct DiskEntry {
  std::string object;
  std::size_t ir_instructions = 0;
};

// The entry file's bytes, and back: nullopt with `why` (as in the warning)
// unless every field checks out for `key`. Total on any input (fuzzed:
// fuzz/fuzz_disk_cache.cpp).
std::string encode_entry(const CacheKey& key, const DiskEntry& entry);
std::optional<DiskEntry> decode_entry(const std::string& bytes, const CacheKey& key, std::string& why);

class DiskCache {
 public:
  // `dir` must exist and be trusted (open() checks both).
  DiskCache(std::filesystem::path dir, std::uintmax_t max_bytes) : dir_(std::move(dir)), max_bytes_(max_bytes) {}

  // The directory JitOptions select (see jit_options.hpp), or none if the
  // disk cache is disabled.
  static std::optional<std::filesystem::path> directory_for(const JitOptions& opts);
  // The cache of that directory, created and checked (open_cache_directory),
  // bounded by cache_max_bytes(); none if disabled or unusable (warned once).
  static std::optional<DiskCache> open(const JitOptions& opts);

  std::filesystem::path entry_path(const CacheKey& key, const std::string& model_name) const;

  // nullopt if there is no entry or it is corrupt (then with the warning).
  std::optional<DiskEntry> load(const CacheKey& key, const std::string& model_name) const;
  // Failures to write only warn: the cache is an optimisation.
  void store(const CacheKey& key, const std::string& model_name, const DiskEntry& entry) const;

  static void warn_corrupt(const std::filesystem::path& path, const std::string& why);

 private:
  std::filesystem::path dir_;
  std::uintmax_t max_bytes_;
};

}  // namespace taylorc::llvm_backend
