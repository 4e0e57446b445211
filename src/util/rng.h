// Deterministic random streams: one root seed derives named, independent streams (per env instance,
// eval, replay, init, ...). A stream is never tied to a thread, so results do not depend on the
// number of threads. The full state is 4 words: checkpoints save and restore it exactly.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace util {

// splitmix64 step: used to expand seeds and hash stream names
inline uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// FNV-1a 64 of a stream name
inline uint64_t hash_name(const char* s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (; *s; ++s) h = (h ^ (unsigned char)*s) * 0x100000001b3ull;
  return h;
}

// FNV-1a 64 of a byte range; `h` chains calls (fingerprints, e.g. of a compiled scene)
inline uint64_t fnv1a64(const void* data, size_t n, uint64_t h = 0xcbf29ce484222325ull) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

// xoshiro256** generator with helpers for uniform and normal draws
struct Rng {
  uint64_t s[4];  // the whole state (checkpointed as-is)

  // stream `name`/`index` derived from `seed`: distinct names or indices give independent streams
  static Rng stream(uint64_t seed, const char* name, uint64_t index = 0) {
    Rng r;
    uint64_t x = seed ^ hash_name(name);
    x ^= splitmix64(x) + index * 0xD1B54A32D192ED03ull;
    for (auto& w : r.s) w = splitmix64(x);
    return r;
  }

  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  uint64_t next() {
    const uint64_t result = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }

  // uniform double in [0, 1) with 53 random bits
  double uniform() { return (next() >> 11) * 0x1.0p-53; }
  // uniform double in [lo, hi)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // uniform integer in [0, n)
  uint64_t below(uint64_t n) { return (uint64_t)(uniform() * (double)n) % n; }
  // standard normal (Box-Muller, one value per call: no cached state to checkpoint)
  double normal() {
    double u1 = uniform(), u2 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  // n standard normals, both of each Box-Muller pair (half the work of n normal() calls; a
  // different sequence)
  void normal_fill(float* out, size_t n) {
    for (size_t i = 0; i < n; i += 2) {
      double u1 = uniform(), u2 = uniform();
      if (u1 < 1e-300) u1 = 1e-300;
      const double r = std::sqrt(-2.0 * std::log(u1)), t = 6.283185307179586 * u2;
      out[i] = (float)(r * std::cos(t));
      if (i + 1 < n) out[i + 1] = (float)(r * std::sin(t));
    }
  }
};

}  // namespace util
