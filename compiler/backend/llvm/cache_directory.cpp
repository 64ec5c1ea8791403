#include "compiler/backend/llvm/cache_directory.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>
#include <system_error>
#include <vector>

namespace taylorc::llvm_backend {

namespace fs = std::filesystem;

std::string untrusted_because(const struct stat& st) {
  if (st.st_uid != ::geteuid())
    return "owned by uid " + std::to_string(st.st_uid) + ", not by uid " + std::to_string(::geteuid());
  if (st.st_mode & S_IWOTH) return "world-writable";
  if (st.st_mode & S_IWGRP) return "group-writable";
  return {};
}

void warn_once(const std::string& topic, const std::string& message) {
  static std::mutex mutex;
  static std::set<std::string> said;
  {
    std::lock_guard lock(mutex);
    if (!said.insert(topic).second) return;
  }
  std::fprintf(stderr, "taylorc: warning: %s\n", message.c_str());
}

std::optional<fs::path> open_cache_directory(const fs::path& dir) {
  const std::string topic = "cache directory " + dir.string();
  auto refuse = [&](const std::string& why) -> std::optional<fs::path> {
    warn_once(topic, topic + " is not usable (" + why + "); compiling in memory");
    return std::nullopt;
  };
  // Parents with the usual permissions, the cache itself private.
  std::error_code ec;
  if (dir.has_parent_path()) fs::create_directories(dir.parent_path(), ec);
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
    return refuse(std::string("cannot create it: ") + std::strerror(errno));
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) return refuse(std::strerror(errno));
  if (!S_ISDIR(st.st_mode)) return refuse("not a directory");
  if (std::string why = untrusted_because(st); !why.empty()) {
    warn_once(topic, topic + " is not safe (" + why + "); compiling in memory");
    return std::nullopt;
  }
  return dir;
}

std::uintmax_t cache_max_bytes() {
  double mb = kDefaultCacheMaxMb;
  if (const char* env = std::getenv("TAYLORC_CACHE_MAX_MB"); env && *env) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && *end == '\0' && std::isfinite(v) && v > 0.0 && v < 1e12) mb = v;
    else
      warn_once("TAYLORC_CACHE_MAX_MB", "TAYLORC_CACHE_MAX_MB='" + std::string(env) +
                                            "' is not a positive number of MiB; using " +
                                            std::to_string(static_cast<int>(kDefaultCacheMaxMb)));
  }
  return static_cast<std::uintmax_t>(mb * 1024.0 * 1024.0);
}

void evict_least_recently_used(const fs::path& dir, std::uintmax_t max_bytes, const fs::path& keep) {
  struct Entry {
    fs::file_time_type used;
    std::uintmax_t bytes;
    fs::path path;
  };
  std::vector<Entry> entries;
  std::uintmax_t total = 0;
  std::error_code ec;
  const auto stale_before = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code e;
    const fs::path& p = it->path();
    const auto used = fs::last_write_time(p, e);
    const auto bytes = e ? 0 : fs::file_size(p, e);
    if (e || !it->is_regular_file(e)) continue;  // removed meanwhile, or not ours
    const std::string name = p.filename().string();
    if (name.find(".tjo.tmp.") != std::string::npos) {
      if (used < stale_before) fs::remove(p, e);
      continue;
    }
    if (p.extension() != ".tjo") continue;
    total += bytes;
    if (p != keep) entries.push_back({used, bytes, p});
  }
  if (total <= max_bytes) return;
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.used < b.used; });
  for (const Entry& e : entries) {
    if (total <= max_bytes) break;
    std::error_code rm;
    fs::remove(e.path, rm);  // another process may have removed it first
    total -= e.bytes;
  }
}

}  // namespace taylorc::llvm_backend
