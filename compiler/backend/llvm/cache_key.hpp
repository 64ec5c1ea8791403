// What identifies compiled code: the decompositions (every field that
// changes the code, numbers by bit pattern), the resolved options, the
// backend's format version and the host (LLVM version, CPU, features).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "compiler/decompose/decomposition.hpp"

namespace taylorc::llvm_backend {

struct ModuleSpec;  // ir_emitter.hpp (LLVM-free here: the disk cache's tests include this)

// Bump whenever the generated code or the disk entry layout changes (9: the
// n-ary linear rows and the fused sums together; 8 was either one alone;
// 10: quick modules without the O3 module pipeline; 11: pow of +-1.5 from
// a root).
inline constexpr std::uint32_t kCodeFormatVersion = 11;

struct CacheKey {
  std::array<std::uint8_t, 32> digest{};  // SHA-256
  std::string hex() const;
  bool operator==(const CacheKey&) const = default;
};

// Exact, line-oriented text of a decomposition (not the readable to_string:
// that names parameters instead of indexing them).
std::string canonical_text(const Decomposition& d);

CacheKey make_cache_key(const LoweredModel& lowered, const ModuleSpec& spec, const std::string& host_description);

}  // namespace taylorc::llvm_backend
