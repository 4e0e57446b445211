// CRC-32C: the fast path and its plain reference.
#include "util/crc32c.h"

#include <cstring>

#if defined(__SSE4_2__)
#include <nmmintrin.h>
#endif

namespace util {

// the 256-entry table of the reflected Castagnoli polynomial
static const uint32_t* crc_table() {
  static uint32_t t[256];
  static bool ready = false;
  if (!ready) {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : (c >> 1);
      t[i] = c;
    }
    ready = true;
  }
  return t;
}

uint32_t crc32c_reference(const void* data, size_t n) {
  const uint8_t* p = (const uint8_t*)data;
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : (c >> 1);
  }
  return c ^ 0xFFFFFFFFu;
}

uint32_t crc32c(const void* data, size_t n, uint32_t crc) {
  const uint8_t* p = (const uint8_t*)data;
  uint32_t c = crc ^ 0xFFFFFFFFu;
#if defined(__SSE4_2__)
  // the SSE4.2 crc32 instruction computes exactly CRC-32C, 8 bytes at a time
  uint64_t c64 = c;
  while (n >= 8) {
    uint64_t w;
    std::memcpy(&w, p, 8);
    c64 = _mm_crc32_u64(c64, w);
    p += 8;
    n -= 8;
  }
  c = (uint32_t)c64;
  while (n--) c = _mm_crc32_u8(c, *p++);
#else
  const uint32_t* t = crc_table();
  while (n--) c = t[(c ^ *p++) & 0xFF] ^ (c >> 8);
#endif
  (void)crc_table;
  return c ^ 0xFFFFFFFFu;
}

}  // namespace util
