// Counts malloc/calloc/realloc (which operator new and Eigen's allocator
// both end in) for the no-allocation tests. glibc only: the counter
// interposes the three functions and forwards to glibc's own, so include
// this in exactly one translation unit of a test executable. Where it is
// available TAYLORC_COUNT_MALLOC is defined and g_allocations counts calls.
#pragma once

#include <atomic>
#include <cstddef>

// Not under a sanitizer that replaces malloc itself: GCC says so with
// __SANITIZE_ADDRESS__, clang only through __has_feature (interposing there
// aborts in ASan's start-up: "CHECK failed: asan_posix.cpp ... tsd_key_inited").
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TAYLORC_SANITIZER_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define TAYLORC_SANITIZER_MALLOC 1
#endif
#endif

#if defined(__GLIBC__) && !defined(TAYLORC_SANITIZER_MALLOC)
#define TAYLORC_COUNT_MALLOC 1
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}
#endif
