#include "compiler/backend/llvm/disk_cache.hpp"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include <llvm/Support/xxhash.h>

namespace taylorc::llvm_backend {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'T', 'A', 'Y', 'L', 'O', 'R', 'C', 'J'};

// Fixed-size, no padding; native byte order (the key names the triple, so an
// entry is never read on a machine of another byte order).
struct Header {
  char magic[8];
  std::uint32_t format_version;
  std::uint32_t header_bytes;
  std::uint8_t key[32];
  std::uint64_t payload_bytes;
  std::uint64_t payload_checksum;
  std::uint64_t ir_instructions;
  std::uint64_t header_checksum;  // of every byte before it
};
static_assert(sizeof(Header) == 80, "the on-disk header must have no padding");
static_assert(std::is_trivially_copyable_v<Header>);

std::uint64_t checksum(const void* data, std::size_t n) {
  return llvm::xxh3_64bits(llvm::ArrayRef<std::uint8_t>(static_cast<const std::uint8_t*>(data), n));
}

std::uint64_t header_checksum(const Header& h) { return checksum(&h, offsetof(Header, header_checksum)); }

std::string sanitise(const std::string& name) {
  std::string s;
  for (char c : name.substr(0, 40))
    s += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
  return s.empty() ? "model" : s;
}

void warn(const std::string& message) { std::fprintf(stderr, "taylorc: warning: %s\n", message.c_str()); }

// Why the bytes are not a valid entry for `key`, or empty if they are.
std::string validate(const std::string& bytes, const CacheKey& key, Header& h) {
  if (bytes.size() < sizeof(Header))
    return "truncated: " + std::to_string(bytes.size()) + " bytes, shorter than its header";
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) return "not a taylorc cache entry";
  if (h.header_checksum != header_checksum(h)) return "header checksum mismatch";
  if (h.format_version != kCodeFormatVersion || h.header_bytes != sizeof(Header))
    return "stale: format version " + std::to_string(h.format_version) + ", expected " +
           std::to_string(kCodeFormatVersion);
  if (std::memcmp(h.key, key.digest.data(), sizeof h.key) != 0) return "stale: written for another key";
  if (bytes.size() - sizeof(Header) != h.payload_bytes)
    return "truncated: " + std::to_string(bytes.size() - sizeof(Header)) + " of " + std::to_string(h.payload_bytes) +
           " payload bytes";
  if (checksum(bytes.data() + sizeof(Header), h.payload_bytes) != h.payload_checksum)
    return "payload checksum mismatch";
  return {};
}

}  // namespace

std::optional<fs::path> DiskCache::directory_for(const JitOptions& opts) {
  if (!opts.use_disk_cache) return std::nullopt;
  const char* env = std::getenv("TAYLORC_CACHE");
  if (env && (std::strcmp(env, "off") == 0 || std::strcmp(env, "0") == 0)) return std::nullopt;
  if (!opts.cache_dir.empty()) return fs::path(opts.cache_dir);
  if (env && *env) return fs::path(env);
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "taylorc";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "taylorc";
  return std::nullopt;
}

fs::path DiskCache::entry_path(const CacheKey& key, const std::string& model_name) const {
  return dir_ / (sanitise(model_name) + "-" + key.hex().substr(0, 32) + ".tjo");
}

void DiskCache::warn_corrupt(const fs::path& path, const std::string& why) {
  warn("cache entry " + path.string() + " is corrupt (" + why + "); rebuilding");
}

std::optional<DiskEntry> DiskCache::load(const CacheKey& key, const std::string& model_name) const {
  const fs::path path = entry_path(key, model_name);
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;  // no entry yet
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    warn_corrupt(path, "unreadable");
    return std::nullopt;
  }
  Header h{};
  if (std::string why = validate(bytes, key, h); !why.empty()) {
    warn_corrupt(path, why);
    return std::nullopt;
  }
  return DiskEntry{bytes.substr(sizeof(Header)), static_cast<std::size_t>(h.ir_instructions)};
}

void DiskCache::store(const CacheKey& key, const std::string& model_name, const DiskEntry& entry) const {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.format_version = kCodeFormatVersion;
  h.header_bytes = sizeof(Header);
  std::memcpy(h.key, key.digest.data(), sizeof h.key);
  h.payload_bytes = entry.object.size();
  h.payload_checksum = checksum(entry.object.data(), entry.object.size());
  h.ir_instructions = entry.ir_instructions;
  h.header_checksum = header_checksum(h);

  const fs::path path = entry_path(key, model_name);
  static std::atomic<unsigned> counter{0};
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return warn("cannot create cache directory " + dir_.string() + ": " + ec.message());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.write(entry.object.data(), static_cast<std::streamsize>(entry.object.size()));
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      return warn("cannot write cache entry " + tmp.string());
    }
  }
  fs::rename(tmp, path, ec);  // atomic replacement on POSIX
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    warn("cannot install cache entry " + path.string() + ": " + why);
  }
}

}  // namespace taylorc::llvm_backend
