// The register-tile GEMM kernels (see tile_gemm.h) and their plain references.
#include "nn/tile_gemm.h"

#include <algorithm>
#include <cstdint>

#include "nn/simd.h"

namespace nn {

namespace {

using simd::kLanes;
using simd::V;

// register tile: MR rows × NV vectors of accumulators (AVX-512: 8 × 48 floats in 24 of the 32
// registers; AVX2: 6 × 16 in 12 of 16; generic: 4 × 8)
#if defined(__AVX512F__)
constexpr int kMR = 8, kNV = 3;
#elif defined(__AVX2__) && defined(__FMA__)
constexpr int kMR = 6, kNV = 2;
#else
constexpr int kMR = 4, kNV = 2;
#endif

// one register tile: c[i][v] = ep.init(...), += Σ_k a(i, k) b(k, v-th vector), ep.store(...).
// a(i, k) = A[i·ars + k·acs] (A at the tile's first row), b(k, ·) = B[k·brs + ·] (B at the tile's
// first column); with TAIL the last vector holds nlast valid lanes.
template <int MR, int NV, bool TAIL, class Epi>
inline __attribute__((always_inline)) void tile(int K, const float* A, long ars, long acs,
                                                const float* B, long brs, int nlast, int i0, int j0,
                                                const Epi& ep) {
  V c[MR][NV];
#pragma GCC unroll 16
  for (int i = 0; i < MR; ++i)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v)
      c[i][v] = ep.init(i0 + i, j0 + v * kLanes, TAIL && v == NV - 1 ? nlast : kLanes);
  for (int k = 0; k < K; ++k) {
    V b[NV];
    const float* bk = B + k * brs;
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v)
      b[v] =
          TAIL && v == NV - 1 ? simd::load_n(bk + v * kLanes, nlast) : simd::load(bk + v * kLanes);
    const float* ak = A + k * acs;
#pragma GCC unroll 16
    for (int i = 0; i < MR; ++i) {
      const V ai = simd::bcast(ak[i * ars]);
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v) c[i][v] = simd::fmadd(ai, b[v], c[i][v]);
    }
  }
#pragma GCC unroll 16
  for (int i = 0; i < MR; ++i)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v)
      ep.store(i0 + i, j0 + v * kLanes, TAIL && v == NV - 1 ? nlast : kLanes, c[i][v]);
}

// the rows of one column panel: full kMR-row tiles, then one tile of the remaining rows
template <int NV, bool TAIL, class Epi, int R = kMR - 1>
inline void tail_rows(int rem, int K, const float* A, long ars, long acs, const float* B, long brs,
                      int nlast, int i0, int j0, const Epi& ep) {
  if constexpr (R >= 1) {
    if (rem == R) {
      tile<R, NV, TAIL>(K, A, ars, acs, B, brs, nlast, i0, j0, ep);
      return;
    }
    tail_rows<NV, TAIL, Epi, R - 1>(rem, K, A, ars, acs, B, brs, nlast, i0, j0, ep);
  }
}

// next (nullable): the next panel's B, whose rows are fetched into L2 a slice per row tile, so
// that panel does not start on memory latency (≈ 10% of a cold 128 × 400 × 400 GEMM)
template <int NV, bool TAIL, class Epi>
void panel(int M, int K, const float* A, long ars, long acs, const float* B, long brs, int nlast,
           int j0, const Epi& ep, const float* next) {
  const int tiles = M / kMR;
  int i = 0;
  for (int m = 0; i + kMR <= M; i += kMR, ++m) {
    if (next)
      for (int k = (int)((long)K * m / tiles), k1 = (int)((long)K * (m + 1) / tiles); k < k1; ++k)
        for (int l = 0; l < NV * kLanes; l += 16)
          _mm_prefetch((const char*)(next + k * brs + l), _MM_HINT_T1);
    tile<kMR, NV, TAIL>(K, A + i * ars, ars, acs, B, brs, nlast, i, j0, ep);
  }
  if (i < M) tail_rows<NV, TAIL>(M - i, K, A + i * ars, ars, acs, B, brs, nlast, i, j0, ep);
}

// C-shaped output (M, N) = Σ_k a(i,k) b(k,j) through ep, column panels of kNV vectors outside
// (the panel of B stays in cache across the row tiles), then one narrower panel for the rest
template <class Epi, int NVT = kNV>
inline void tail_panel(int nv, int M, int K, const float* A, long ars, long acs, const float* B,
                       long brs, int nlast, int j0, const Epi& ep) {
  if constexpr (NVT >= 1) {
    if (nv == NVT) {
      panel<NVT, true>(M, K, A, ars, acs, B + j0, brs, nlast, j0, ep, nullptr);
      return;
    }
    tail_panel<Epi, NVT - 1>(nv, M, K, A, ars, acs, B, brs, nlast, j0, ep);
  }
}

template <class Epi>
void run(int M, int N, int K, const float* A, long ars, long acs, const float* B, long brs,
         const Epi& ep) {
  if (M <= 0 || N <= 0) return;
  constexpr int NR = kNV * kLanes;
  int j = 0;
  for (; j + NR <= N; j += NR)
    panel<kNV, false>(M, K, A, ars, acs, B + j, brs, kLanes, j, ep,
                      j + NR < N ? B + j + NR : nullptr);
  if (j < N) {
    const int r = N - j, nv = (r + kLanes - 1) / kLanes;
    tail_panel(nv, M, K, A, ars, acs, B, brs, r - (nv - 1) * kLanes, j, ep);
  }
}

inline V load_part(const float* p, int n) {
  return n == kLanes ? simd::load(p) : simd::load_n(p, n);
}
inline void store_part(float* p, V a, int n) {
  if (n == kLanes)
    simd::store(p, a);
  else
    simd::store_n(p, a, n);
}

// forward: start from the bias, ReLU on the way out
struct LinearEpi {
  const float* b;
  bool relu;
  float* Y;
  long ldy;
  V init(int, int j, int n) const { return b ? load_part(b + j, n) : simd::zero(); }
  void store(int i, int j, int n, V c) const {
    store_part(Y + i * ldy + j, relu ? simd::relu(c) : c, n);
  }
};

// input grad: zero where the layer input was not positive
struct InputGradEpi {
  const float* Xm;
  long ldxm;
  float* dX;
  long lddx;
  V init(int, int, int) const { return simd::zero(); }
  void store(int i, int j, int n, V c) const {
    if (Xm) c = simd::keep_where_positive(c, load_part(Xm + i * ldxm + j, n));
    store_part(dX + i * lddx + j, c, n);
  }
};

// weight grad: overwrite or accumulate C
struct AtBEpi {
  bool accumulate;
  float* C;
  long ldc;
  V init(int i, int j, int n) const {
    return accumulate ? load_part(C + i * ldc + j, n) : simd::zero();
  }
  void store(int i, int j, int n, V c) const { store_part(C + i * ldc + j, c, n); }
};

}  // namespace

const char* tile_gemm_isa() { return simd::kIsa; }

void tg_linear(int M, int N, int K, const float* X, int ldx, const float* W, int ldw,
               const float* b, bool relu, float* Y, int ldy) {
  run(M, N, K, X, ldx, 1, W, ldw, LinearEpi{b, relu, Y, ldy});
}

void tg_input_grad(int M, int N, int K, const float* dY, int lddy, const float* Wt, int ldwt,
                   const float* Xm, int ldxm, float* dX, int lddx) {
  run(M, N, K, dY, lddy, 1, Wt, ldwt, InputGradEpi{Xm, ldxm, dX, lddx});
}

void tg_at_b(int M, int N, int K, const float* A, int lda, const float* B, int ldb, bool accumulate,
             float* C, int ldc) {
  run(M, N, K, A, 1, lda, B, ldb, AtBEpi{accumulate, C, ldc});
}

#if defined(__AVX512F__)
namespace {

// r[0..16) = the 16 rows of a 16 × 16 block; on return r[c] holds column c (64 shuffles)
inline void transpose16(__m512 r[16]) {
  __m512 t[16], u[16];
  // pairs of rows interleaved within each 128-bit lane
  for (int i = 0; i < 8; ++i) {
    t[2 * i] = _mm512_unpacklo_ps(r[2 * i], r[2 * i + 1]);
    t[2 * i + 1] = _mm512_unpackhi_ps(r[2 * i], r[2 * i + 1]);
  }
  // u[4i + m], lane L: column 4L + m of rows 4i .. 4i+3
  for (int i = 0; i < 4; ++i) {
    const __m512d a = _mm512_castps_pd(t[4 * i]), b = _mm512_castps_pd(t[4 * i + 1]);
    const __m512d c = _mm512_castps_pd(t[4 * i + 2]), d = _mm512_castps_pd(t[4 * i + 3]);
    u[4 * i + 0] = _mm512_castpd_ps(_mm512_unpacklo_pd(a, c));
    u[4 * i + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(a, c));
    u[4 * i + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(b, d));
    u[4 * i + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(b, d));
  }
  // gather lane L of u[m], u[4+m], u[8+m], u[12+m] into column 4L + m
  for (int m = 0; m < 4; ++m) {
    const __m512 x = _mm512_shuffle_f32x4(u[m], u[4 + m], 0x88);
    const __m512 y = _mm512_shuffle_f32x4(u[m], u[4 + m], 0xdd);
    const __m512 x2 = _mm512_shuffle_f32x4(u[8 + m], u[12 + m], 0x88);
    const __m512 y2 = _mm512_shuffle_f32x4(u[8 + m], u[12 + m], 0xdd);
    r[m] = _mm512_shuffle_f32x4(x, x2, 0x88);
    r[8 + m] = _mm512_shuffle_f32x4(x, x2, 0xdd);
    r[4 + m] = _mm512_shuffle_f32x4(y, y2, 0x88);
    r[12 + m] = _mm512_shuffle_f32x4(y, y2, 0xdd);
  }
}

}  // namespace
#endif

void transpose(int rows, int cols, const float* src, int lds, float* dst, int ldd) {
#if defined(__AVX512F__)
  // full 16 × 16 blocks in registers, the ragged edges by the loop below
  const int r16 = rows / 16 * 16, c16 = cols / 16 * 16;
  for (int r0 = 0; r0 < r16; r0 += 16)
    for (int c0 = 0; c0 < c16; c0 += 16) {
      __m512 b[16];
      for (int i = 0; i < 16; ++i) b[i] = _mm512_loadu_ps(src + (long)(r0 + i) * lds + c0);
      transpose16(b);
      for (int i = 0; i < 16; ++i) _mm512_storeu_ps(dst + (long)(c0 + i) * ldd + r0, b[i]);
    }
  for (int r = 0; r < rows; ++r)
    for (int c = r < r16 ? c16 : 0; c < cols; ++c) dst[(long)c * ldd + r] = src[(long)r * lds + c];
  return;
#endif
  // 16 × 16 blocks: both the rows read and the rows written stay in L1 within a block
  constexpr int B = 16;
  for (int r0 = 0; r0 < rows; r0 += B)
    for (int c0 = 0; c0 < cols; c0 += B) {
      const int r1 = std::min(rows, r0 + B), c1 = std::min(cols, c0 + B);
      for (int c = c0; c < c1; ++c)
        for (int r = r0; r < r1; ++r) dst[(long)c * ldd + r] = src[(long)r * lds + c];
    }
}

void compose_rows(int in, int out, int K, int T, const float* phi, const float* w, float* W,
                  float* Wt, int i0, int i1) {
  const long E = (long)in * out;
#if defined(__AVX512F__)
  // the register path; its stores bypass the caches (non-temporal): the composed weights of every
  // net are written before any is read, more than the caches hold, so write-allocating them would
  // only add a read of each line. Needs 64-byte aligned rows.
  const bool aligned = ((uintptr_t)W | (uintptr_t)(Wt ? Wt : W) | (uintptr_t)phi) % 64 == 0;
  if (aligned && in % 16 == 0 && out % 16 == 0 && i0 % 16 == 0 && i1 % 16 == 0) {
    for (int r0 = i0; r0 < i1; r0 += 16)
      for (int c0 = 0; c0 < out; c0 += 16)
        for (int t = 0; t < T; ++t) {
          // this task's 16 × 16 block, Σ_k in the order k = 0 .. K-1 (the same as the plain loop)
          __m512 b[16];
          const float* wt = w + (long)t * K;
          for (int i = 0; i < 16; ++i) {
            const float* p = phi + (long)(r0 + i) * out + c0;
            __m512 acc = _mm512_mul_ps(_mm512_set1_ps(wt[0]), _mm512_loadu_ps(p));
            for (int k = 1; k < K; ++k)
              acc = _mm512_fmadd_ps(_mm512_set1_ps(wt[k]), _mm512_loadu_ps(p + k * E), acc);
            b[i] = acc;
            _mm512_stream_ps(W + t * E + (long)(r0 + i) * out + c0, acc);
          }
          if (!Wt) continue;
          transpose16(b);
          for (int i = 0; i < 16; ++i)
            _mm512_stream_ps(Wt + t * E + (long)(c0 + i) * in + r0, b[i]);
        }
    _mm_sfence();  // the streamed stores are visible before the caller reads W
    return;
  }
#endif
  // plain loops: the same sums (first set multiplied, the others fused in), then the transpose
  for (int t = 0; t < T; ++t) {
    const float* wt = w + (long)t * K;
    for (int i = i0; i < i1; ++i) {
      float* dst = W + t * E + (long)i * out;
      const float* p = phi + (long)i * out;
      for (int j = 0; j < out; ++j) dst[j] = wt[0] * p[j];
      for (int k = 1; k < K; ++k)
        for (int j = 0; j < out; ++j) dst[j] = __builtin_fmaf(wt[k], p[k * E + j], dst[j]);
    }
    if (Wt) transpose(i1 - i0, out, W + t * E + (long)i0 * out, out, Wt + t * E + i0, in);
  }
}

void compose_rows_ref(int in, int out, int K, int T, const float* phi, const float* w, float* W,
                      float* Wt, int i0, int i1) {
  const long E = (long)in * out;
  for (int t = 0; t < T; ++t)
    for (int i = i0; i < i1; ++i)
      for (int j = 0; j < out; ++j) {
        double acc = 0;
        for (int k = 0; k < K; ++k)
          acc += (double)w[(long)t * K + k] * phi[k * E + (long)i * out + j];
        W[t * E + (long)i * out + j] = (float)acc;
        if (Wt) Wt[t * E + (long)j * in + i] = (float)acc;
      }
}

void tg_linear_ref(int M, int N, int K, const float* X, int ldx, const float* W, int ldw,
                   const float* b, bool relu, float* Y, int ldy) {
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      double acc = b ? b[j] : 0.0;
      for (int k = 0; k < K; ++k) acc += (double)X[(long)i * ldx + k] * W[(long)k * ldw + j];
      Y[(long)i * ldy + j] = (float)(relu && acc < 0 ? 0.0 : acc);
    }
}

void tg_input_grad_ref(int M, int N, int K, const float* dY, int lddy, const float* Wt, int ldwt,
                       const float* Xm, int ldxm, float* dX, int lddx) {
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      double acc = 0;
      for (int k = 0; k < K; ++k) acc += (double)dY[(long)i * lddy + k] * Wt[(long)k * ldwt + j];
      if (Xm && !(Xm[(long)i * ldxm + j] > 0.f)) acc = 0;
      dX[(long)i * lddx + j] = (float)acc;
    }
}

void tg_at_b_ref(int M, int N, int K, const float* A, int lda, const float* B, int ldb,
                 bool accumulate, float* C, int ldc) {
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      double acc = accumulate ? C[(long)i * ldc + j] : 0.0;
      for (int k = 0; k < K; ++k) acc += (double)A[(long)k * lda + i] * B[(long)k * ldb + j];
      C[(long)i * ldc + j] = (float)acc;
    }
}

}  // namespace nn
