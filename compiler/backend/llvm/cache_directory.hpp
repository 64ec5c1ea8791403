// The disk cache's directory: where it is, whether it may be trusted, how big
// it may grow. An entry is machine code that a later run loads and executes,
// so whoever can write the directory can run code as its user (the trust
// model is in docs/jit-cache.md).
//
// A directory is used only if, after creating it (mode 0700) when missing,
// it is a directory owned by the effective user and neither group- nor
// world-writable -- the rule ssh and pip apply. Otherwise the process
// compiles in memory and says so once per directory:
//   taylorc: warning: cache directory D is not safe (WHY); compiling in memory
#pragma once

#include <sys/stat.h>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace taylorc::llvm_backend {

// Why a file or directory with this status may not be trusted by the
// effective user (owned by another user, group- or world-writable), or empty.
std::string untrusted_because(const struct stat& st);

// `dir` created if missing (0700), checked; nullopt (after the one warning)
// if it cannot be created or is not safe.
std::optional<std::filesystem::path> open_cache_directory(const std::filesystem::path& dir);

// "taylorc: warning: MESSAGE" on stderr, once per process for each `topic`.
void warn_once(const std::string& topic, const std::string& message);

// The size bound: $TAYLORC_CACHE_MAX_MB (a positive number of MiB, decimals
// allowed), else kDefaultCacheMaxMb. A bad value warns once and uses the default.
inline constexpr double kDefaultCacheMaxMb = 256.0;
std::uintmax_t cache_max_bytes();

// Least recently used first (an entry's mtime is its last use: loads touch
// it), removes entries (*.tjo) until the directory's entries total at most
// `max_bytes`; `keep` (the entry just written) is never removed. Temporary
// files of writers that died (older than an hour) go too. Entries that other
// processes remove meanwhile are skipped.
void evict_least_recently_used(const std::filesystem::path& dir, std::uintmax_t max_bytes,
                               const std::filesystem::path& keep);

}  // namespace taylorc::llvm_backend
