// Ctrl-C (SIGINT) and SIGTERM as a request to stop cleanly: while an
// InterruptGuard lives, the first signal sets a flag long runs poll (the
// campaign finishes the chunks it has begun and writes a valid file); a
// second one terminates as usual.
#pragma once

#include <atomic>

namespace taylorc::reentry {

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  static const std::atomic<bool>& flag();
  static bool requested() { return flag().load(); }
};

}  // namespace taylorc::reentry
