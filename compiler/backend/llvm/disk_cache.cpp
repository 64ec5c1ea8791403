#include "compiler/backend/llvm/disk_cache.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <utility>

#include <llvm/Support/xxhash.h>

#include "compiler/backend/llvm/cache_directory.hpp"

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

// Closes a file descriptor on every path out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// The whole file behind `fd` (of `size` bytes), or nullopt on a read error.
std::optional<std::string> read_all(int fd, std::size_t size) {
  std::string bytes(size, '\0');
  std::size_t got = 0;
  while (got < size) {
    const ssize_t n = ::read(fd, bytes.data() + got, size - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::nullopt;
    if (n == 0) break;  // shorter than fstat said: validate() reports it
    got += static_cast<std::size_t>(n);
  }
  bytes.resize(got);
  return bytes;
}

// False (errno set) unless every byte was written.
bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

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

std::string encode_entry(const CacheKey& key, const DiskEntry& entry) {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.format_version = kCodeFormatVersion;
  h.header_bytes = sizeof(Header);
  std::memcpy(h.key, key.digest.data(), sizeof h.key);
  h.payload_bytes = entry.object.size();
  h.payload_checksum = checksum(entry.object.data(), entry.object.size());
  h.ir_instructions = entry.ir_instructions;
  h.header_checksum = header_checksum(h);
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  return bytes + entry.object;
}

std::optional<DiskEntry> decode_entry(const std::string& bytes, const CacheKey& key, std::string& why) {
  Header h{};
  why = validate(bytes, key, h);
  if (!why.empty()) return std::nullopt;
  return DiskEntry{bytes.substr(sizeof(Header)), static_cast<std::size_t>(h.ir_instructions)};
}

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

std::optional<DiskCache> DiskCache::open(const JitOptions& opts) {
  const auto dir = directory_for(opts);
  if (!dir) return std::nullopt;
  const auto usable = open_cache_directory(*dir);
  if (!usable) return std::nullopt;
  return DiskCache(*usable, cache_max_bytes());
}

fs::path DiskCache::entry_path(const CacheKey& key, const std::string& model_name) const {
  return dir_ / (sanitise(model_name) + "-" + key.hex().substr(0, 32) + ".tjo");
}

void DiskCache::warn_corrupt(const fs::path& path, const std::string& why) {
  warn("cache entry " + path.string() + " is corrupt (" + why + "); rebuilding");
}

std::optional<DiskEntry> DiskCache::load(const CacheKey& key, const std::string& model_name) const {
  const fs::path path = entry_path(key, model_name);
  // Not through a symbolic link: the entry itself must be ours.
  Fd in{::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC)};
  if (in.fd < 0) {
    if (errno == ENOENT) return std::nullopt;  // no entry yet
    warn("cache entry " + path.string() + " is not safe (" +
         (errno == ELOOP ? std::string("a symbolic link") : std::string(std::strerror(errno))) +
         "); not loaded, rebuilding");
    return std::nullopt;
  }
  struct stat st {};
  if (::fstat(in.fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    warn("cache entry " + path.string() + " is not safe (not a regular file); not loaded, rebuilding");
    return std::nullopt;
  }
  if (std::string why = untrusted_because(st); !why.empty()) {
    warn("cache entry " + path.string() + " is not safe (" + why + "); not loaded, rebuilding");
    return std::nullopt;
  }
  const auto bytes = read_all(in.fd, static_cast<std::size_t>(st.st_size));
  if (!bytes) {
    warn_corrupt(path, "unreadable");
    return std::nullopt;
  }
  std::string why;
  auto entry = decode_entry(*bytes, key, why);
  if (!entry) {
    warn_corrupt(path, why);
    return std::nullopt;
  }
  ::futimens(in.fd, nullptr);  // last use, for the eviction order (read-only caches: best effort)
  return entry;
}

void DiskCache::store(const CacheKey& key, const std::string& model_name, const DiskEntry& entry) const {
  const std::string bytes = encode_entry(key, entry);
  // A private (0600), uniquely named temporary file, renamed into place when
  // complete: readers see no entry or a whole one, never a torn one.
  const fs::path path = entry_path(key, model_name);
  std::string tmp = path.string() + ".tmp.XXXXXX";
  auto fail = [&](const std::string& what) {
    warn_once("cache write " + dir_.string(),
              "cannot write the cache directory " + dir_.string() + " (" + what + "); compiling in memory");
  };
  Fd out{::mkstemp(tmp.data())};
  if (out.fd < 0) return fail(std::strerror(errno));
  const bool written = write_all(out.fd, bytes.data(), bytes.size());
  const int write_errno = errno;
  if (::close(std::exchange(out.fd, -1)) != 0 || !written) {
    ::unlink(tmp.c_str());
    return fail(std::strerror(written ? errno : write_errno));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {  // atomic replacement on POSIX
    const int e = errno;
    ::unlink(tmp.c_str());
    return fail(std::strerror(e));
  }
  evict_least_recently_used(dir_, max_bytes_, path);
}

}  // namespace taylorc::llvm_backend
