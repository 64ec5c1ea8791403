#include "compiler/backend/llvm/jit_options.hpp"

namespace taylorc {

const char* to_string(JitShape s) {
  switch (s) {
    case JitShape::Auto: return "auto";
    case JitShape::Unrolled: return "unrolled";
    case JitShape::Compact: return "compact";
  }
  return "?";
}

const char* to_string(JitCacheHit c) {
  switch (c) {
    case JitCacheHit::None: return "miss";
    case JitCacheHit::Memory: return "memory";
    case JitCacheHit::Disk: return "disk";
  }
  return "?";
}

}  // namespace taylorc
