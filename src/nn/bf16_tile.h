// The register tile of the bf16 kernels (AVX-512 BF16 builds only), shared by bf16_gemm.cpp and
// the fused weight grad of tile_gemm.cpp. Internal to src/nn.
#pragma once
#if defined(__AVX512BF16__) && defined(__AVX512BW__)
#include <cstdint>
#include <cstring>

// GCC 12 flags its own <avx512fintrin.h> set1 helpers with -Wmaybe-uninitialized
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

namespace nn::bf16_detail {

constexpr int kLanes = 16;  // fp32 outputs per vector (= column pairs of one B vector)

inline __mmask16 lane_mask(int n) { return (__mmask16)((1u << n) - 1u); }

// one register tile: c[i][v] = ep.init(...), += Σ_q a(i, pair q) · b(pair q, v-th vector),
// ep.store(...). Pair q of row i at A + i·ars + q·acs (A at the tile's first row), Bp at the
// tile's first column (row stride bps elements); with TAIL the last vector holds nlast valid
// columns. ep: __m512 init(i, j, n) and store(i, j, n, __m512).
template <int MR, int NV, bool TAIL, class Epi>
inline __attribute__((always_inline)) void tile(int K2, const uint16_t* A, long ars, long acs,
                                                const uint16_t* Bp, long bps, int nlast, int i0,
                                                int j0, const Epi& ep) {
  __m512 c[MR][NV];
#pragma GCC unroll 16
  for (int i = 0; i < MR; ++i)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v)
      c[i][v] = ep.init(i0 + i, j0 + v * kLanes, TAIL && v == NV - 1 ? nlast : kLanes);
  for (int q = 0; q < K2; ++q) {
    __m512bh b[NV];
    const uint16_t* bq = Bp + q * bps;
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v)
      b[v] = TAIL && v == NV - 1
                 ? (__m512bh)_mm512_maskz_loadu_epi32(lane_mask(nlast), bq + v * 2 * kLanes)
                 : (__m512bh)_mm512_loadu_si512(bq + v * 2 * kLanes);
#pragma GCC unroll 16
    for (int i = 0; i < MR; ++i) {
      int32_t pair;
      std::memcpy(&pair, A + i * ars + q * acs, 4);
      const __m512bh ai = (__m512bh)_mm512_set1_epi32(pair);
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v) c[i][v] = _mm512_dpbf16_ps(c[i][v], ai, b[v]);
    }
  }
#pragma GCC unroll 16
  for (int i = 0; i < MR; ++i)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v)
      ep.store(i0 + i, j0 + v * kLanes, TAIL && v == NV - 1 ? nlast : kLanes, c[i][v]);
}

}  // namespace nn::bf16_detail

#endif
