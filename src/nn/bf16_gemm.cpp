// The bf16 × bf16 → fp32 register-tile kernels (see bf16_gemm.h) and their plain references.
#include "nn/bf16_gemm.h"

#include <cmath>
#include <cstring>

#include "nn/bf16_tile.h"

// GCC 12 flags its own <avx512fintrin.h> set1 helpers with -Wmaybe-uninitialized
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

namespace nn {

uint16_t to_bf16(float x) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  // NaN stays a (quiet) NaN; denormals go to a signed zero, as the vector conversion does
  if ((u & 0x7f800000u) == 0x7f800000u && (u & 0x007fffffu) != 0)
    return (uint16_t)((u >> 16) | 0x40);
  if ((u & 0x7f800000u) == 0) return (uint16_t)((u >> 16) & 0x8000);
  // round to nearest, ties to even
  u += 0x7fffu + ((u >> 16) & 1u);
  return (uint16_t)(u >> 16);
}

float from_bf16(uint16_t h) {
  const uint32_t u = (uint32_t)h << 16;
  float x;
  std::memcpy(&x, &u, 4);
  return x;
}

#if defined(__AVX512BF16__) && defined(__AVX512BW__)

bool bf16_native() { return true; }

namespace {

using bf16_detail::kLanes;
using bf16_detail::lane_mask;
using bf16_detail::tile;
constexpr int kMR = 8, kNV = 3;  // register tile: 8 rows × 48 columns, 24 accumulators

// the rows of one column panel left after the full tiles: one tile of rem (< kMR) rows
template <int NV, bool TAIL, class Epi, int R = kMR - 1>
inline void tail_rows(int rem, int K2, const uint16_t* A, long ars, long acs, const uint16_t* Bp,
                      long bps, int nlast, int i0, int j0, const Epi& ep) {
  if constexpr (R >= 1) {
    if (rem == R) {
      tile<R, NV, TAIL>(K2, A, ars, acs, Bp, bps, nlast, i0, j0, ep);
      return;
    }
    tail_rows<NV, TAIL, Epi, R - 1>(rem, K2, A, ars, acs, Bp, bps, nlast, i0, j0, ep);
  }
}

// all M rows of one column panel (the panel of Bp stays in cache across the row tiles)
template <int NV, bool TAIL, class Epi>
void panel(int M, int K2, const uint16_t* A, long ars, long acs, const uint16_t* Bp, long bps,
           int nlast, int j0, const Epi& ep) {
  int i = 0;
  for (; i + kMR <= M; i += kMR)
    tile<kMR, NV, TAIL>(K2, A + i * ars, ars, acs, Bp, bps, nlast, i, j0, ep);
  if (i < M) tail_rows<NV, TAIL>(M - i, K2, A + i * ars, ars, acs, Bp, bps, nlast, i, j0, ep);
}

// one stretch of rows sharing B: M rows of A through ep
template <class Epi>
struct Rows {
  int M;
  const uint16_t* A;
  Epi ep;
};

// every stretch's (M, N) output, a column panel of Bp at a time for all of them; pair q of A's
// row i at A + i·ars + q·acs (a row-major A: ars = lda, acs = 2)
template <class Epi>
void run(int nseg, const Rows<Epi>* seg, int N, int K, long ars, long acs, const uint16_t* Bp,
         long ldb) {
  if (N <= 0) return;
  const int K2 = K / 2;
  const long bps = 2L * ldb;
  constexpr int NR = kNV * kLanes;
  int j = 0;
  for (; j + NR <= N; j += NR)
    for (int s = 0; s < nseg; ++s)
      if (seg[s].M > 0)
        panel<kNV, false>(seg[s].M, K2, seg[s].A, ars, acs, Bp + 2 * j, bps, kLanes, j, seg[s].ep);
  if (j == N) return;
  const int r = N - j, nv = (r + kLanes - 1) / kLanes, nlast = r - (nv - 1) * kLanes;
  for (int s = 0; s < nseg; ++s) {
    if (seg[s].M <= 0) continue;
    if (nv == 1)
      panel<1, true>(seg[s].M, K2, seg[s].A, ars, acs, Bp + 2 * j, bps, nlast, j, seg[s].ep);
    else if (nv == 2)
      panel<2, true>(seg[s].M, K2, seg[s].A, ars, acs, Bp + 2 * j, bps, nlast, j, seg[s].ep);
    else
      panel<3, true>(seg[s].M, K2, seg[s].A, ars, acs, Bp + 2 * j, bps, nlast, j, seg[s].ep);
  }
}

inline __m512 load_part(const float* p, int n) {
  return n == kLanes ? _mm512_loadu_ps(p) : _mm512_maskz_loadu_ps(lane_mask(n), p);
}
inline void store_part(float* p, __m512 a, int n) {
  if (n == kLanes)
    _mm512_storeu_ps(p, a);
  else
    _mm512_mask_storeu_ps(p, lane_mask(n), a);
}

// forward: start from the bias, ReLU on the way out (max(0, c) keeps a NaN)
struct LinearEpi {
  const float* b;
  bool relu;
  float* Y;
  long ldy;
  __m512 init(int, int j, int n) const { return b ? load_part(b + j, n) : _mm512_setzero_ps(); }
  void store(int i, int j, int n, __m512 c) const {
    store_part(Y + i * ldy + j, relu ? _mm512_max_ps(_mm512_setzero_ps(), c) : c, n);
  }
};

// input grad: zero where the layer input was not positive
struct InputGradEpi {
  const float* Xm;
  long ldxm;
  float* dX;
  long lddx;
  __m512 init(int, int, int) const { return _mm512_setzero_ps(); }
  void store(int i, int j, int n, __m512 c) const {
    if (Xm)
      c = _mm512_maskz_mov_ps(
          _mm512_cmp_ps_mask(load_part(Xm + i * ldxm + j, n), _mm512_setzero_ps(), _CMP_GT_OQ), c);
    store_part(dX + i * lddx + j, c, n);
  }
};

// weight grad: overwrite or accumulate C
struct AtBEpi {
  bool accumulate;
  float* C;
  long ldc;
  __m512 init(int i, int j, int n) const {
    return accumulate ? load_part(C + i * ldc + j, n) : _mm512_setzero_ps();
  }
  void store(int i, int j, int n, __m512 c) const { store_part(C + i * ldc + j, c, n); }
};

}  // namespace

void bf16_at_b(int M, int N, int K, const uint16_t* Ap, int lda, const uint16_t* Bp, int ldb,
               bool accumulate, float* C, int ldc) {
  if (M <= 0) return;
  // row i of the output is column i of A: its pair q at Ap + 2i + q·2·lda
  const Rows<AtBEpi> one{M, Ap, AtBEpi{accumulate, C, ldc}};
  run(1, &one, N, K, 2, 2L * lda, Bp, ldb);
}

void bf16_round_rows(int rows, int cols, const float* src, int lds, uint16_t* dst, int ldd) {
  for (int r = 0; r < rows; ++r) {
    const float* s = src + (long)r * lds;
    uint16_t* d = dst + (long)r * ldd;
    int j = 0;
    for (; j + kLanes <= cols; j += kLanes)
      _mm256_storeu_si256((__m256i*)(d + j), (__m256i)_mm512_cvtneps_pbh(_mm512_loadu_ps(s + j)));
    if (j < cols) {
      const int n = cols - j;
      const __m256i h = (__m256i)_mm512_cvtneps_pbh(_mm512_maskz_loadu_ps(lane_mask(n), s + j));
      _mm256_mask_storeu_epi16(d + j, lane_mask(n), h);
    }
  }
}

void bf16_pack_pairs(int K, int N, const float* B, int ldb, uint16_t* Bp) {
  // pairs (row 2q, row 2q+1) of 16 columns: convert both (row 2q in the low half), interleave
  alignas(64) static const uint16_t kInterleave[32] = {0,  16, 1,  17, 2,  18, 3,  19, 4,  20, 5,
                                                       21, 6,  22, 7,  23, 8,  24, 9,  25, 10, 26,
                                                       11, 27, 12, 28, 13, 29, 14, 30, 15, 31};
  const __m512i idx = _mm512_load_si512(kInterleave);
  for (int q = 0; q < K / 2; ++q) {
    const float* r0 = B + (long)(2 * q) * ldb;
    const float* r1 = r0 + ldb;
    uint16_t* d = Bp + (long)q * 2 * N;
    for (int j = 0; j < N; j += kLanes) {
      const int n = N - j < kLanes ? N - j : kLanes;
      const __m512 x0 = load_part(r0 + j, n), x1 = load_part(r1 + j, n);
      const __m512i h = _mm512_permutexvar_epi16(idx, (__m512i)_mm512_cvtne2ps_pbh(x1, x0));
      if (n == kLanes)
        _mm512_storeu_si512(d + 2 * j, h);
      else
        _mm512_mask_storeu_epi16(d + 2 * j, (__mmask32)((1ull << (2 * n)) - 1ull), h);
    }
  }
}

void bf16_linear(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp,
                 const float* b, bool relu, float* Y, int ldy) {
  if (M <= 0) return;
  const Rows<LinearEpi> one{M, A, LinearEpi{b, relu, Y, ldy}};
  run(1, &one, N, K, lda, 2, Bp, N);
}

void bf16_linear_pair(int M1, const uint16_t* A1, float* Y1, int M2, const uint16_t* A2, float* Y2,
                      int N, int K, int lda, const uint16_t* Bp, const float* b, bool relu,
                      int ldy) {
  const Rows<LinearEpi> seg[2] = {{M1, A1, LinearEpi{b, relu, Y1, ldy}},
                                  {M2, A2, LinearEpi{b, relu, Y2, ldy}}};
  run(2, seg, N, K, lda, 2, Bp, N);
}

void bf16_input_grad(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp, int ldb,
                     const float* Xm, int ldxm, float* dX, int lddx) {
  if (M <= 0) return;
  const Rows<InputGradEpi> one{M, A, InputGradEpi{Xm, ldxm, dX, lddx}};
  run(1, &one, N, K, lda, 2, Bp, ldb);
}

#else  // plain loops: the same rounding, each pair's two products added in turn in float

bool bf16_native() { return false; }

namespace {
float dot_pairs(int K, const uint16_t* a, const uint16_t* Bp, long bps, int j, float acc) {
  for (int q = 0; q < K / 2; ++q) {
    const uint16_t* bq = Bp + q * bps + 2 * j;
    acc += from_bf16(a[2 * q]) * from_bf16(bq[0]);
    acc += from_bf16(a[2 * q + 1]) * from_bf16(bq[1]);
  }
  return acc;
}
}  // namespace

void bf16_round_rows(int rows, int cols, const float* src, int lds, uint16_t* dst, int ldd) {
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < cols; ++j) dst[(long)r * ldd + j] = to_bf16(src[(long)r * lds + j]);
}

void bf16_pack_pairs(int K, int N, const float* B, int ldb, uint16_t* Bp) {
  for (int q = 0; q < K / 2; ++q)
    for (int j = 0; j < N; ++j)
      for (int h = 0; h < 2; ++h)
        Bp[(long)q * 2 * N + 2 * j + h] = to_bf16(B[(long)(2 * q + h) * ldb + j]);
}

void bf16_linear(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp,
                 const float* b, bool relu, float* Y, int ldy) {
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      const float y = dot_pairs(K, A + (long)i * lda, Bp, 2L * N, j, b ? b[j] : 0.f);
      Y[(long)i * ldy + j] = relu && y < 0.f ? 0.f : y;
    }
}

void bf16_linear_pair(int M1, const uint16_t* A1, float* Y1, int M2, const uint16_t* A2, float* Y2,
                      int N, int K, int lda, const uint16_t* Bp, const float* b, bool relu,
                      int ldy) {
  bf16_linear(M1, N, K, A1, lda, Bp, b, relu, Y1, ldy);
  bf16_linear(M2, N, K, A2, lda, Bp, b, relu, Y2, ldy);
}

void bf16_input_grad(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp, int ldb,
                     const float* Xm, int ldxm, float* dX, int lddx) {
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      const float d = dot_pairs(K, A + (long)i * lda, Bp, 2L * ldb, j, 0.f);
      dX[(long)i * lddx + j] = Xm && !(Xm[(long)i * ldxm + j] > 0.f) ? 0.f : d;
    }
}

void bf16_at_b(int M, int N, int K, const uint16_t* Ap, int lda, const uint16_t* Bp, int ldb,
               bool accumulate, float* C, int ldc) {
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      float acc = accumulate ? C[(long)i * ldc + j] : 0.f;
      for (int q = 0; q < K / 2; ++q) {
        const uint16_t* a = Ap + (long)q * 2 * lda + 2 * i;
        const uint16_t* b = Bp + (long)q * 2 * ldb + 2 * j;
        acc += from_bf16(a[0]) * from_bf16(b[0]);
        acc += from_bf16(a[1]) * from_bf16(b[1]);
      }
      C[(long)i * ldc + j] = acc;
    }
}

#endif

void bf16_at_b_ref(int M, int N, int K, const uint16_t* Ap, int lda, const uint16_t* Bp, int ldb,
                   bool accumulate, float* C, int ldc) {
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      double acc = accumulate ? C[(long)i * ldc + j] : 0.0;
      for (int k = 0; k < K; ++k)
        acc += (double)from_bf16(Ap[(long)(k / 2) * 2 * lda + 2 * i + (k & 1)]) *
               from_bf16(Bp[(long)(k / 2) * 2 * ldb + 2 * j + (k & 1)]);
      C[(long)i * ldc + j] = (float)acc;
    }
}

namespace {
// Y (M, N) = A B (+ b) in double, Bp with ldb columns per pair row
void linear_ref(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp, long ldb,
                const float* b, bool relu, float* Y, int ldy) {
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      double acc = b ? b[j] : 0.0;
      for (int k = 0; k < K; ++k)
        acc += (double)from_bf16(A[(long)i * lda + k]) *
               from_bf16(Bp[(long)(k / 2) * 2 * ldb + 2 * j + (k & 1)]);
      Y[(long)i * ldy + j] = (float)(relu && acc < 0 ? 0.0 : acc);
    }
}
}  // namespace

void bf16_linear_ref(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp,
                     const float* b, bool relu, float* Y, int ldy) {
  linear_ref(M, N, K, A, lda, Bp, N, b, relu, Y, ldy);
}

void bf16_input_grad_ref(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp,
                         int ldb, const float* Xm, int ldxm, float* dX, int lddx) {
  linear_ref(M, N, K, A, lda, Bp, ldb, nullptr, false, dX, lddx);
  if (Xm)
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < N; ++j)
        if (!(Xm[(long)i * ldxm + j] > 0.f)) dX[(long)i * lddx + j] = 0.f;
}

}  // namespace nn
