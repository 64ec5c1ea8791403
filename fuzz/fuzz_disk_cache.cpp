// Fuzz target: arbitrary bytes as a disk-cache entry (decode_entry, the
// reader behind DiskCache::load). Two properties:
//  - any bytes: no crash, and an accepted entry re-encodes to the same bytes;
//  - a valid entry with one fuzz-chosen edit (a byte changed, or cut short)
//    is rejected, unless the edit changed nothing.
// The input's first byte picks the mode; the rest is the entry (mode 0) or
// the payload of the valid entry, followed by the edit (mode 1).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "compiler/backend/llvm/disk_cache.hpp"

using namespace taylorc::llvm_backend;

namespace {

CacheKey fuzz_key() {
  CacheKey k;
  for (std::size_t i = 0; i < k.digest.size(); ++i) k.digest[i] = static_cast<std::uint8_t>(i * 37 + 11);
  return k;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const CacheKey key = fuzz_key();
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::string why;
  if (data[0] % 2 == 0) {
    const auto entry = decode_entry(rest, key, why);
    if (entry && encode_entry(key, *entry) != rest) std::abort();
    if (!entry && why.empty()) std::abort();  // a rejection always says why
    return 0;
  }
  // Mode 1: payload, then 5 bytes of edit (offset: 4 bytes, value: 1 byte;
  // value 0 means "cut the entry at offset").
  if (rest.size() < 5) return 0;
  const std::string payload = rest.substr(0, rest.size() - 5);
  const auto* edit = reinterpret_cast<const std::uint8_t*>(rest.data() + payload.size());
  const std::uint32_t offset = edit[0] | edit[1] << 8 | edit[2] << 16 | static_cast<std::uint32_t>(edit[3]) << 24;
  const std::string good = encode_entry(key, DiskEntry{payload, payload.size() * 3});
  std::string bad = good;
  const std::size_t at = offset % (good.size() + 1);
  if (edit[4] == 0) bad.resize(at);
  else if (at < bad.size()) bad[at] = static_cast<char>(bad[at] ^ edit[4]);
  const auto entry = decode_entry(bad, key, why);
  if ((entry.has_value()) != (bad == good)) std::abort();
  if (entry && (entry->object != payload || entry->ir_instructions != payload.size() * 3)) std::abort();
  return 0;
}
