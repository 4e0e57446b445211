// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78): checkpoints' trailer and TensorBoard's
// record framing. SSE4.2's crc32 instruction where the build has it, a table otherwise.
#pragma once
#include <cstddef>
#include <cstdint>

namespace util {

// CRC-32C of n bytes; `crc` chains calls (start with 0)
uint32_t crc32c(const void* data, size_t n, uint32_t crc = 0);
// plain bitwise reference of crc32c (for tests)
uint32_t crc32c_reference(const void* data, size_t n);

}  // namespace util
