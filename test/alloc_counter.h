// Counts heap allocations made by any library (malloc, calloc, realloc; operator new goes through
// malloc) while g_count_allocs is set: the hot paths must not allocate. The hooks replace glibc's
// entry points, so include this header in exactly one file of a test binary.
#pragma once
#include <atomic>
#include <cstddef>

static std::atomic<bool> g_count_allocs{false};
static std::atomic<long> g_allocs{0};

// AddressSanitizer owns malloc: under it (make sanitize, never CI) nothing is counted
#ifndef __SANITIZE_ADDRESS__
extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* malloc(size_t n) {
  if (g_count_allocs.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  if (g_count_allocs.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_count_allocs.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_realloc(p, n);
}
#endif
