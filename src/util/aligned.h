// Cache-line-aligned std::vector storage for the numeric buffers: the tile kernels load and store
// whole 64-byte vectors, and glibc's large (mmap) blocks start 16 bytes past a page, so every
// vector access would otherwise straddle two cache lines.
#pragma once
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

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
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Align)));
  }
  void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t(Align)); }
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
