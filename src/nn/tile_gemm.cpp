// The register-tile GEMM kernels (see tile_gemm.h) and their plain references.
#include "nn/tile_gemm.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "nn/bf16_gemm.h"
#include "nn/bf16_tile.h"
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
                       long brs, int nlast, int j0, const Epi& ep, const float* next) {
  if constexpr (NVT >= 1) {
    if (nv == NVT) {
      panel<NVT, true>(M, K, A, ars, acs, B + j0, brs, nlast, j0, ep, next);
      return;
    }
    tail_panel<Epi, NVT - 1>(nv, M, K, A, ars, acs, B, brs, nlast, j0, ep, next);
  }
}

// one stretch of rows sharing the B operand: M rows of A through ep
template <class Epi>
struct Rows {
  int M;
  const float* A;
  Epi ep;
};

// every stretch's C-shaped output (M, N) = Σ_k a(i,k) b(k,j), a panel of B at a time for all of
// them (the panel stays in cache across all their row tiles)
template <class Epi>
void run(int nseg, const Rows<Epi>* seg, int N, int K, long ars, long acs, const float* B, long brs,
         const float* next_after = nullptr) {
  if (N <= 0) return;
  constexpr int NR = kNV * kLanes;
  // a last panel of one vector holds a third of the accumulators: with three-vector panels, the
  // last full one and it become two of two vectors (e.g. 64 = 32 + 32 rather than 48 + 16)
  const int end_full =
      kNV == 3 && N > NR && N % NR != 0 && N % NR <= kLanes ? N / NR * NR - NR : N / NR * NR;
  int j = 0;
  // each panel fetches the next one into L2 as it goes; the last one fetches next_after
  for (; j < end_full; j += NR)
    for (int q = 0; q < nseg; ++q)
      panel<kNV, false>(seg[q].M, K, seg[q].A, ars, acs, B + j, brs, kLanes, j, seg[q].ep,
                        q != 0       ? nullptr
                        : j + NR < N ? B + j + NR
                                     : next_after);
  if constexpr (kNV == 3)
    if (N - j > NR) {
      for (int q = 0; q < nseg; ++q)
        panel<2, false>(seg[q].M, K, seg[q].A, ars, acs, B + j, brs, kLanes, j, seg[q].ep,
                        q == 0 ? B + j + 2 * kLanes : nullptr);
      j += 2 * kLanes;
    }
  if (j < N) {
    const int r = N - j, nv = (r + kLanes - 1) / kLanes;
    for (int q = 0; q < nseg; ++q)
      tail_panel(nv, seg[q].M, K, seg[q].A, ars, acs, B, brs, r - (nv - 1) * kLanes, j, seg[q].ep,
                 q == 0 ? next_after : nullptr);
  }
}

template <class Epi>
void run(int M, int N, int K, const float* A, long ars, long acs, const float* B, long brs,
         const Epi& ep) {
  if (M <= 0) return;
  const Rows<Epi> one{M, A, ep};
  run(1, &one, N, K, ars, acs, B, brs);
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

// R rows of Y (M, 1) = X w + b: one dot product per row, a vector of k at a time (R independent
// sums), its lanes added at the end
template <int R>
inline void row_dots(int K, const float* X, long ldx, const float* w, float b, bool relu, float* Y,
                     long ldy) {
  V acc[R];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) acc[r] = simd::zero();
  int k = 0;
  for (; k + kLanes <= K; k += kLanes) {
    const V wv = simd::load(w + k);
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) acc[r] = simd::fmadd(simd::load(X + r * ldx + k), wv, acc[r]);
  }
  if (k < K) {
    const int n = K - k;
    const V wv = simd::load_n(w + k, n);
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) acc[r] = simd::fmadd(simd::load_n(X + r * ldx + k, n), wv, acc[r]);
  }
  // y < 0 is false for a NaN: ReLU keeps it, as the tile epilogue does
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
    const float y = b + simd::hsum(acc[r]);
    Y[r * ldy] = relu && y < 0.f ? 0.f : y;
  }
}

}  // namespace

const char* tile_gemm_isa() { return simd::kIsa; }

void tg_linear(int M, int N, int K, const float* X, int ldx, const float* W, int ldw,
               const float* b, bool relu, float* Y, int ldy, const float* prefetch) {
  if (M <= 0) return;
  // one output column held contiguously (a value head): dot products along k fill the lanes,
  // where a register tile would use one lane of each vector
  if (N == 1 && ldw == 1) {
    const float b0 = b ? b[0] : 0.f;
    int i = 0;
    for (; i + kMR <= M; i += kMR)
      row_dots<kMR>(K, X + (long)i * ldx, ldx, W, b0, relu, Y + (long)i * ldy, ldy);
    for (; i < M; ++i) row_dots<1>(K, X + (long)i * ldx, ldx, W, b0, relu, Y + (long)i * ldy, ldy);
    return;
  }
  const Rows<LinearEpi> one{M, X, LinearEpi{b, relu, Y, ldy}};
  run(1, &one, N, K, ldx, 1, W, ldw, prefetch);
}

void tg_linear_pair(int M1, const float* X1, float* Y1, int M2, const float* X2, float* Y2, int N,
                    int K, int ldx, const float* W, int ldw, const float* b, bool relu, int ldy,
                    const float* prefetch) {
  if (N == 1 && ldw == 1) {
    tg_linear(M1, 1, K, X1, ldx, W, ldw, b, relu, Y1, ldy);
    tg_linear(M2, 1, K, X2, ldx, W, ldw, b, relu, Y2, ldy);
    return;
  }
  const Rows<LinearEpi> seg[2] = {{M1, X1, LinearEpi{b, relu, Y1, ldy}},
                                  {M2, X2, LinearEpi{b, relu, Y2, ldy}}};
  run(2, seg, N, K, ldx, 1, W, ldw, prefetch);
}

void tg_input_grad(int M, int N, int K, const float* dY, int lddy, const float* Wt, int ldwt,
                   const float* Xm, int ldxm, float* dX, int lddx) {
  run(M, N, K, dY, lddy, 1, Wt, ldwt, InputGradEpi{Xm, ldxm, dX, lddx});
}

void tg_at_b(int M, int N, int K, const float* A, int lda, const float* B, int ldb, bool accumulate,
             float* C, int ldc) {
  // one contiguous output column (a value head's weight): computed as the row Cᵀ (1, M) = Bᵀ A,
  // vectors along M (the same sums in the same order; the N-wide tiles would use one lane each)
  if (N == 1 && ldc == 1) {
    run(1, M, K, B, 0, ldb, A, lda, AtBEpi{accumulate, C, 0});
    return;
  }
  run(M, N, K, A, 1, lda, B, ldb, AtBEpi{accumulate, C, ldc});
}

int tg_lanes() { return kLanes; }
int tg_tile_cols() { return kNV * kLanes; }

namespace {

// tasks whose tiles are buffered together before mixing (a bound on the L1 buffer: 16 tiles)
constexpr int kMixTasks = 16;

// one task's register tile into its slot of the buffer: (MR, NV) vectors, row-major
struct BufEpi {
  V* buf;
  int nv;
  V init(int, int, int) const { return simd::zero(); }
  void store(int i, int j, int, V c) const { buf[i * nv + j / kLanes] = c; }
};

template <int MR, int NV, bool TAIL>
void task_tile(int rows, const float* A, long lda, const float* B, long ldb, int nlast, V* buf) {
  tile<MR, NV, TAIL>(rows, A, 1, lda, B, ldb, nlast, 0, 0, BufEpi{buf, NV});
}
using TaskTileFn = void (*)(int, const float*, long, const float*, long, int, V*);

template <int MR, int NV = kNV>
TaskTileFn pick_nv(int nv, bool tail) {
  if constexpr (NV >= 1) {
    if (nv == NV) return tail ? &task_tile<MR, NV, true> : &task_tile<MR, NV, false>;
    return pick_nv<MR, NV - 1>(nv, tail);
  }
  return nullptr;
}
template <int MR = kMR>
TaskTileFn pick_task_tile(int mr, int nv, bool tail) {
  if constexpr (MR >= 1) {
    if (mr == MR) return pick_nv<MR>(nv, tail);
    return pick_task_tile<MR - 1>(mr, nv, tail);
  }
  return nullptr;
}

#if defined(__AVX512BF16__) && defined(__AVX512BW__)
// the same task tile summed from bf16 pairs: A (pairs of rows, M, 2) at the tile's first column,
// B (pairs of rows, N, 2) at its first column; K2 pairs of rows
struct BufEpiBf16 {
  V* buf;
  int nv;
  __m512 init(int, int, int) const { return _mm512_setzero_ps(); }
  void store(int i, int j, int, __m512 c) const { buf[i * nv + j / kLanes] = V{c}; }
};
template <int MR, int NV, bool TAIL>
void task_tile_bf16(int K2, const uint16_t* A, long acs, const uint16_t* B, long bps, int nlast,
                    V* buf) {
  bf16_detail::tile<MR, NV, TAIL>(K2, A, 2, acs, B, bps, nlast, 0, 0, BufEpiBf16{buf, NV});
}
using TaskTileBf16Fn = void (*)(int, const uint16_t*, long, const uint16_t*, long, int, V*);
template <int MR, int NV = kNV>
TaskTileBf16Fn pick_nv_bf16(int nv, bool tail) {
  if constexpr (NV >= 1) {
    if (nv == NV) return tail ? &task_tile_bf16<MR, NV, true> : &task_tile_bf16<MR, NV, false>;
    return pick_nv_bf16<MR, NV - 1>(nv, tail);
  }
  return nullptr;
}
template <int MR = kMR>
TaskTileBf16Fn pick_task_tile_bf16(int mr, int nv, bool tail) {
  if constexpr (MR >= 1) {
    if (mr == MR) return pick_nv_bf16<MR>(nv, tail);
    return pick_task_tile_bf16<MR - 1>(mr, nv, tail);
  }
  return nullptr;
}
#endif

// the geometry of one output tile inside the (M, N) weight: rows [i, i + mr), nv vectors from
// column j, the last holding nlast lanes
struct TileAt {
  int i, j, mr, nv, nlast;
  long E, N;  // set stride (M·N) and row stride
  long off(int r, int v) const { return (long)(i + r) * N + j + v * kLanes; }
  int lanes(int v) const { return v == nv - 1 ? nlast : kLanes; }
};

// dΦ_k tile (+)= Σ_a w_τa,k buf_a for the na buffered tasks; init from dphi when from_dphi. KK
// sets at once, NV vectors of a row at once (KK·NV independent sums).
template <int KK, int NV>
void mix_dphi(const TileAt& t, int na, const int* task, const float* w, int K, const V* buf,
              bool from_dphi, float* dphi) {
  const int P = t.mr * NV;
  for (int r = 0; r < t.mr; ++r) {
    V acc[KK][NV];
#pragma GCC unroll 8
    for (int k = 0; k < KK; ++k)
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v)
        acc[k][v] = from_dphi ? load_part(dphi + k * t.E + t.off(r, v), t.lanes(v)) : simd::zero();
    for (int a = 0; a < na; ++a) {
      const V* b = buf + (long)a * P + r * NV;
      const float* wa = w + (long)task[a] * K;
#pragma GCC unroll 8
      for (int k = 0; k < KK; ++k) {
        const V wk = simd::bcast(wa[k]);
#pragma GCC unroll 4
        for (int v = 0; v < NV; ++v) acc[k][v] = simd::fmadd(wk, b[v], acc[k][v]);
      }
    }
#pragma GCC unroll 8
    for (int k = 0; k < KK; ++k)
#pragma GCC unroll 4
      for (int v = 0; v < NV; ++v) store_part(dphi + k * t.E + t.off(r, v), acc[k][v], t.lanes(v));
  }
}

// dwv[τ_a·K + k] += Φ_k tile · buf_a (lane-wise) for TC buffered tasks from a0 (TC·KK sums)
template <int KK, int TC>
void mix_dw(const TileAt& t, int a0, const int* task, int K, const V* buf, int P, const float* phi,
            float* dwv) {
  V acc[TC][KK];
#pragma GCC unroll 20
  for (int c = 0; c < TC; ++c)
#pragma GCC unroll 8
    for (int k = 0; k < KK; ++k)
      acc[c][k] = simd::load(dwv + ((long)task[a0 + c] * K + k) * kLanes);
  for (int r = 0; r < t.mr; ++r)
    for (int v = 0; v < t.nv; ++v) {
      V ph[KK];
#pragma GCC unroll 8
      for (int k = 0; k < KK; ++k) ph[k] = load_part(phi + k * t.E + t.off(r, v), t.lanes(v));
#pragma GCC unroll 20
      for (int c = 0; c < TC; ++c) {
        const V b = buf[(long)(a0 + c) * P + r * t.nv + v];
#pragma GCC unroll 8
        for (int k = 0; k < KK; ++k) acc[c][k] = simd::fmadd(ph[k], b, acc[c][k]);
      }
    }
#pragma GCC unroll 20
  for (int c = 0; c < TC; ++c)
#pragma GCC unroll 8
    for (int k = 0; k < KK; ++k)
      simd::store(dwv + ((long)task[a0 + c] * K + k) * kLanes, acc[c][k]);
}

// the remainder of the tasks, TC at a time then fewer
template <int KK, int TC>
void mix_dw_tasks(const TileAt& t, int a0, int na, const int* task, int K, const V* buf, int P,
                  const float* phi, float* dwv) {
  for (; a0 + TC <= na; a0 += TC) mix_dw<KK, TC>(t, a0, task, K, buf, P, phi, dwv);
  if constexpr (TC > 1)
    if (a0 < na) mix_dw_tasks<KK, TC - 1>(t, a0, na, task, K, buf, P, phi, dwv);
}

// the mixing of one buffered tile into KK sets known at compile time; K is the stride of w's rows
// and of dwv's tasks (K = KK, or the whole K when these KK sets are a slice of it)
template <int KK>
void mix_tile_k(const TileAt& t, int na, const int* task, const float* w, int K, const V* buf,
                bool from_dphi, const float* phi, float* dphi, float* dwv) {
  constexpr int TC = 20 / KK > 0 ? 20 / KK : 1;
  if (dphi) {
    // whole rows of a full-width tile at once when the sums fit the registers
    bool done = false;
    if constexpr (KK * kNV <= 24) {
      done = t.nv == kNV;
      if (done) mix_dphi<KK, kNV>(t, na, task, w, K, buf, from_dphi, dphi);
    }
    // otherwise a vector of the row at a time, on a view with nv = 1
    for (int v = 0; !done && v < t.nv; ++v) {
      // buffered vectors of column v: gather them to a one-vector-per-row layout
      V col[kMixTasks * kMR];
      for (int a = 0; a < na; ++a)
        for (int r = 0; r < t.mr; ++r)
          col[a * t.mr + r] = buf[(long)a * t.mr * t.nv + r * t.nv + v];
      TileAt tv = t;
      tv.j = t.j + v * kLanes;
      tv.nv = 1;
      tv.nlast = t.lanes(v);
      mix_dphi<KK, 1>(tv, na, task, w, K, col, from_dphi, dphi);
    }
  }
  if (dwv) mix_dw_tasks<KK, TC>(t, 0, na, task, K, buf, t.mr * t.nv, phi, dwv);
}

// the sets kk = 1 .. kMaxSets of one call, compiled for each count; K the stride (see mix_tile_k)
constexpr int kMaxSets = 8;
template <int KK = kMaxSets>
void mix_tile_sets(int kk, const TileAt& t, int na, const int* task, const float* w, int K,
                   const V* buf, bool from_dphi, const float* phi, float* dphi, float* dwv) {
  if constexpr (KK >= 1) {
    if (kk == KK) return mix_tile_k<KK>(t, na, task, w, K, buf, from_dphi, phi, dphi, dwv);
    mix_tile_sets<KK - 1>(kk, t, na, task, w, K, buf, from_dphi, phi, dphi, dwv);
  }
}

// one buffered tile into all K sets: K <= kMaxSets at once; more (PaCo's K = 20 on MT50) in
// slices of as even a size as possible (20 = 6 + 7 + 7), each a compiled count. Every dΦ_k
// element and every lane of ⟨Φ_k, dW_τ⟩ is its own sum over the tasks (dΦ) or the tile's
// elements (dw) in the same order whatever the slicing, so any slicing gives the same bits (the
// plain per-element loops the slices replaced summed in that order too).
void mix_tile(const TileAt& t, int na, const int* task, const float* w, int K, const V* buf,
              bool from_dphi, const float* phi, float* dphi, float* dwv) {
  const int slices = (K + kMaxSets - 1) / kMaxSets;
  for (int s = 0, k0 = 0; s < slices; ++s) {
    const int kk = (K - k0) / (slices - s);  // the remaining sets over the remaining slices
    const long o = (long)k0 * t.E;
    mix_tile_sets(kk, t, na, task, w + k0, K, buf, from_dphi, phi + o, dphi ? dphi + o : nullptr,
                  dwv ? dwv + (long)k0 * kLanes : nullptr);
    k0 += kk;
  }
}

}  // namespace

void tg_at_b_mix(const AtBMix& a, int i0, int i1, int j0, int j1) {
  if (i0 >= i1 || j0 >= j1) return;
  // tasks with rows, in increasing order
  int task[256];
  int na = 0;
  for (int t = 0; t < a.T && na < 256; ++t)
    if (a.offset[t + 1] > a.offset[t]) task[na++] = t;
  const long E = (long)a.M * a.N;
  V buf[kMixTasks * kMR * kNV];
  constexpr int NR = kNV * kLanes;
  // one output tile of every task: the tasks a buffer at a time, their register tiles (tile_of(τ,
  // first row, rows, slot)), then the mixing (later buffers add to dΦ)
  auto tile_of_tasks = [&](const TileAt& at, auto&& tile_of) {
    for (int c0 = 0; c0 < na || c0 == 0; c0 += kMixTasks) {
      const int nc = std::min(kMixTasks, na - c0);
      for (int q = 0; q < nc; ++q) {
        const int r0 = a.offset[task[c0 + q]], rows = a.offset[task[c0 + q] + 1] - r0;
        tile_of(r0, rows, buf + (long)q * at.mr * at.nv);
      }
      mix_tile(at, nc, task + c0, a.w, a.K, buf, a.accumulate || c0 > 0, a.phi, a.dphi, a.dwv);
      if (na == 0) break;
    }
  };
  // a one-column weight (a value head) runs transposed: dW_τ is the row dy_τᵀ X_τ over the inputs
  // [i0, i1), tiles of one row × up to kNV vectors (the N-wide tiles would use one lane each)
  if (a.N == 1) {
    for (int i = i0; i < i1; i += NR) {
      const int cols = std::min(NR, i1 - i), nv = (cols + kLanes - 1) / kLanes;
      const TileAt at{0, i, 1, nv, cols - (nv - 1) * kLanes, E, a.M};
      const TaskTileFn fn = pick_task_tile(1, nv, at.nlast != kLanes);
      tile_of_tasks(at, [&](int r0, int rows, V* slot) {
        fn(rows, a.dY + (long)r0 * a.lddy, a.lddy, a.X + (long)r0 * a.ldx + i, a.ldx, at.nlast,
           slot);
      });
    }
    return;
  }
#if defined(__AVX512BF16__) && defined(__AVX512BW__)
  if (a.Xp && a.dYp) {
    for (int j = j0; j < j1; j += NR)
      for (int i = i0; i < i1; i += kMR) {
        const int cols = std::min(NR, j1 - j), nv = (cols + kLanes - 1) / kLanes;
        const TileAt at{i, j, std::min(kMR, i1 - i), nv, cols - (nv - 1) * kLanes, E, a.N};
        const TaskTileBf16Fn fn = pick_task_tile_bf16(at.mr, nv, at.nlast != kLanes);
        tile_of_tasks(at, [&](int r0, int rows, V* slot) {
          fn(rows / 2, a.Xp + (long)r0 * a.M + 2 * i, 2L * a.M, a.dYp + (long)r0 * a.N + 2 * j,
             2L * a.N, at.nlast, slot);
        });
      }
    return;
  }
#endif
  for (int j = j0; j < j1; j += NR)
    for (int i = i0; i < i1; i += kMR) {
      const int cols = std::min(NR, j1 - j), nv = (cols + kLanes - 1) / kLanes;
      const TileAt at{i, j, std::min(kMR, i1 - i), nv, cols - (nv - 1) * kLanes, E, a.N};
      const TaskTileFn fn = pick_task_tile(at.mr, nv, at.nlast != kLanes);
      tile_of_tasks(at, [&](int r0, int rows, V* slot) {
        fn(rows, a.X + (long)r0 * a.ldx + i, a.ldx, a.dY + (long)r0 * a.lddy + j, a.lddy, at.nlast,
           slot);
      });
    }
}

void tg_at_b_mix_ref(const AtBMix& a, float* dw) {
  const long E = (long)a.M * a.N;
  std::vector<double> dW(E);
  std::vector<double> dphi(a.dphi ? (size_t)a.K * E : 0, 0.0);
  if (a.dphi && a.accumulate)
    for (long e = 0; e < (long)a.K * E; ++e) dphi[e] = a.dphi[e];
  for (int t = 0; t < a.T; ++t) {
    std::fill(dW.begin(), dW.end(), 0.0);
    for (int r = a.offset[t]; r < a.offset[t + 1]; ++r)
      for (int i = 0; i < a.M; ++i) {
        const double x = a.X[(long)r * a.ldx + i];
        for (int j = 0; j < a.N; ++j) dW[(long)i * a.N + j] += x * a.dY[(long)r * a.lddy + j];
      }
    for (int k = 0; k < a.K; ++k) {
      double d = 0;
      for (long e = 0; e < E; ++e) {
        d += (double)a.phi[k * E + e] * dW[e];
        if (a.dphi) dphi[k * E + e] += (double)a.w[(long)t * a.K + k] * dW[e];
      }
      if (dw) dw[(long)t * a.K + k] += (float)d;
    }
  }
  if (a.dphi)
    for (long e = 0; e < (long)a.K * E; ++e) a.dphi[e] = (float)dphi[e];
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

namespace {

// dst (cols, rows) = srcᵀ, with MASK zeroed where Xm (cols, rows) ≤ 0
template <bool MASK>
void transpose_blocks(int rows, int cols, const float* src, int lds, const float* Xm, int ldm,
                      float* dst, int ldd) {
  // the value of dst(c, r): src(r, c), or 0 where the mask is not positive
  auto kept = [&](int r, int c) {
    const float x = src[(long)r * lds + c];
    return MASK && !(Xm[(long)c * ldm + r] > 0.f) ? 0.f : x;
  };
#if defined(__AVX512F__)
  // full 16 × 16 blocks in registers (masked on the way out), the ragged edges by the loop below
  const int r16 = rows / 16 * 16, c16 = cols / 16 * 16;
  for (int r0 = 0; r0 < r16; r0 += 16)
    for (int c0 = 0; c0 < c16; c0 += 16) {
      __m512 b[16];
      for (int i = 0; i < 16; ++i) b[i] = _mm512_loadu_ps(src + (long)(r0 + i) * lds + c0);
      transpose16(b);
      for (int i = 0; i < 16; ++i) {
        V v{b[i]};
        if constexpr (MASK)
          v = simd::keep_where_positive(v, simd::load(Xm + (long)(c0 + i) * ldm + r0));
        simd::store(dst + (long)(c0 + i) * ldd + r0, v);
      }
    }
  for (int r = 0; r < rows; ++r)
    for (int c = r < r16 ? c16 : 0; c < cols; ++c) dst[(long)c * ldd + r] = kept(r, c);
#else
  // 16 × 16 blocks: both the rows read and the rows written stay in L1 within a block
  constexpr int B = 16;
  for (int r0 = 0; r0 < rows; r0 += B)
    for (int c0 = 0; c0 < cols; c0 += B) {
      const int r1 = std::min(rows, r0 + B), c1 = std::min(cols, c0 + B);
      for (int c = c0; c < c1; ++c)
        for (int r = r0; r < r1; ++r) dst[(long)c * ldd + r] = kept(r, c);
    }
#endif
}

}  // namespace

void transpose(int rows, int cols, const float* src, int lds, float* dst, int ldd) {
  transpose_blocks<false>(rows, cols, src, lds, nullptr, 0, dst, ldd);
}

void transpose_masked(int rows, int cols, const float* src, int lds, const float* Xm, int ldm,
                      float* dst, int ldd) {
  if (Xm)
    transpose_blocks<true>(rows, cols, src, lds, Xm, ldm, dst, ldd);
  else
    transpose_blocks<false>(rows, cols, src, lds, nullptr, 0, dst, ldd);
}

#if defined(__AVX512F__)
// one task's 16 × 16 block of W_τ = Σ_k w_τ[k] Φ_k into b (16 rows of 16 columns), from the block
// of Φ_0 at p (row stride `out`, set stride E = in·out); k = 0 multiplied, the others fused in
// in the order k = 1 .. K-1 (the plain loop's order); the 16 row sums are independent chains
static inline void compose_block16(const float* p, long out, long E, const float* wt, int K,
                                   __m512 b[16]) {
  const __m512 w0 = _mm512_set1_ps(wt[0]);
#pragma GCC unroll 16
  for (int i = 0; i < 16; ++i) b[i] = _mm512_mul_ps(w0, _mm512_loadu_ps(p + i * out));
  for (int k = 1; k < K; ++k) {
    const __m512 wk = _mm512_set1_ps(wt[k]);
    const float* pk = p + k * E;
#pragma GCC unroll 16
    for (int i = 0; i < 16; ++i) b[i] = _mm512_fmadd_ps(wk, _mm512_loadu_ps(pk + i * out), b[i]);
  }
}
#endif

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
          // this task's 16 × 16 block, Σ_k in the order k = 0 .. K-1 (the same as the plain
          // loop); the sets outside, the 16 rows inside: 16 independent sums in flight (one row's
          // chain of K dependent FMAs at a time waited on the FMA latency)
          __m512 b[16];
          compose_block16(phi + (long)r0 * out + c0, out, E, w + (long)t * K, K, b);
#pragma GCC unroll 16
          for (int i = 0; i < 16; ++i)
            _mm512_stream_ps(W + t * E + (long)(r0 + i) * out + c0, b[i]);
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

void compose_rows_bf16(int in, int out, int K, int T, const float* phi, const float* w,
                       uint16_t* Wp, uint16_t* Wdx, int i0, int i1) {
  const long E = (long)in * out;
#if defined(__AVX512BF16__) && defined(__AVX512BW__)
  // the register path: a 16 × 16 block of W_τ in registers; pairs of its rows interleaved into Wp,
  // pairs of its transpose's rows into Wdx; streamed stores, as compose_rows
  const bool aligned = ((uintptr_t)Wp | (uintptr_t)(Wdx ? Wdx : Wp) | (uintptr_t)phi) % 64 == 0;
  if (aligned && in % 16 == 0 && out % 16 == 0 && i0 % 16 == 0 && i1 % 16 == 0) {
    // bf16 lanes (a0, b0, a1, b1, ...) from cvtne2ps_pbh(b, a) = (a0 .. a15, b0 .. b15)
    alignas(64) static const uint16_t kInterleave[32] = {0,  16, 1,  17, 2,  18, 3,  19, 4,  20, 5,
                                                         21, 6,  22, 7,  23, 8,  24, 9,  25, 10, 26,
                                                         11, 27, 12, 28, 13, 29, 14, 30, 15, 31};
    const __m512i idx = _mm512_load_si512(kInterleave);
    auto pairs = [&](__m512 a, __m512 b) {
      return _mm512_permutexvar_epi16(idx, (__m512i)_mm512_cvtne2ps_pbh(b, a));
    };
    for (int r0 = i0; r0 < i1; r0 += 16)
      for (int c0 = 0; c0 < out; c0 += 16)
        for (int t = 0; t < T; ++t) {
          // this task's 16 × 16 block, Σ_k in the order k = 0 .. K-1 (as compose_rows, and as
          // there the sets outside and the 16 independent row sums inside)
          __m512 b[16];
          compose_block16(phi + (long)r0 * out + c0, out, E, w + (long)t * K, K, b);
          // Wp row (r0/2 + q): columns c0 .. c0+15 of rows r0+2q, r0+2q+1
          for (int q = 0; q < 8; ++q)
            _mm512_stream_si512((__m512i*)(Wp + t * E + (long)(r0 / 2 + q) * 2 * out + 2 * c0),
                                pairs(b[2 * q], b[2 * q + 1]));
          if (!Wdx) continue;
          transpose16(b);  // b[j]: column c0 + j of rows r0 .. r0+15
          for (int q = 0; q < 8; ++q)
            _mm512_stream_si512((__m512i*)(Wdx + t * E + (long)(c0 / 2 + q) * 2 * in + 2 * r0),
                                pairs(b[2 * q], b[2 * q + 1]));
        }
    _mm_sfence();
    return;
  }
#endif
  // plain loops: each value the same fp32 sum, rounded into both layouts
  for (int t = 0; t < T; ++t) {
    const float* wt = w + (long)t * K;
    for (int i = i0; i < i1; ++i) {
      const float* p = phi + (long)i * out;
      for (int j = 0; j < out; ++j) {
        float v = wt[0] * p[j];
        for (int k = 1; k < K; ++k) v = __builtin_fmaf(wt[k], p[k * E + j], v);
        const uint16_t h = to_bf16(v);
        Wp[t * E + (long)(i / 2) * 2 * out + 2 * j + (i & 1)] = h;
        if (Wdx) Wdx[t * E + (long)(j / 2) * 2 * in + 2 * i + (j & 1)] = h;
      }
    }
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
