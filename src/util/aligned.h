// Cache-line-aligned std::vector storage for the numeric buffers: the tile kernels load and store
// whole 64-byte vectors, and glibc's large (mmap) blocks start 16 bytes past a page, so every
// vector access would otherwise straddle two cache lines. Every allocation is charged to the
// process's memory budget (util/memory.h), so an oversized configuration fails in one line.
#pragma once
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "util/memory.h"

namespace util {

template <class T, size_t Align = 64>
struct AlignedAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = AlignedAllocator<U, Align>;
  };
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U, Align>&) {}
  T* allocate(size_t n) {
    if (n > (size_t)-1 / sizeof(T)) throw std::bad_alloc();
    charge_memory(n * sizeof(T));
    try {
      return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Align)));
    } catch (...) {
      release_memory(n * sizeof(T));
      throw;
    }
  }
  void deallocate(T* p, size_t n) {
    release_memory(n * sizeof(T));
    ::operator delete(p, std::align_val_t(Align));
  }
  template <class U>
  bool operator==(const AlignedAllocator<U, Align>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const AlignedAllocator<U, Align>&) const {
    return false;
  }
};

// (n) floats starting on a cache line
using FloatBuffer = std::vector<float, AlignedAllocator<float>>;
// (n) bfloat16 bit patterns starting on a cache line (the bf16 GEMM operands)
using Bf16Buffer = std::vector<uint16_t, AlignedAllocator<uint16_t>>;

}  // namespace util
