// Our own single-threaded GEMM kernels for the shapes of the compositional layer, with the work
// around each GEMM fused into it: bias and ReLU into the forward, the ReLU mask into the input
// grad. They read the operands in place (no packing): a register tile of MR rows × NV vectors
// accumulates Σ_k a(i,k)·b(k,j) with a broadcast from A and vector loads of one row of B, so B must
// be contiguous along the output columns (the forward reads W (in, out), the input grad reads Wᵀ
// (out, in), the weight grad reads dY (rows, out)). Every output element is one fixed-order sum
// over k, so results do not depend on how callers split the work across threads.
// Measured on this machine (Zen 5, 1 thread, 128×400×400, hot caches): 228 GFLOP/s against
// OpenBLAS's 192 (NN) and 230 against 205 (TN), the FMA peak being ≈ 230.
// Plain reference versions (double accumulation) sit beside each for tests.
#pragma once
#include <cstdint>

namespace nn {

// instruction set the kernels were built for ("avx512", "avx2", "generic")
const char* tile_gemm_isa();

// Y (M, N) = X (M, K) · W (K, N) + b (N), then ReLU if relu; b may be null (no bias). prefetch
// (nullable): the next call's W (same K rows and ldw), whose first panel is fetched into L2 while
// this call's last panel runs
void tg_linear(int M, int N, int K, const float* X, int ldx, const float* W, int ldw,
               const float* b, bool relu, float* Y, int ldy, const float* prefetch = nullptr);

// the same for two row blocks on one W: Y1 (M1, N) from X1 (M1, K) and Y2 (M2, N) from X2, a
// panel of W at a time for both (W is read from memory once); ldx and ldy shared
void tg_linear_pair(int M1, const float* X1, float* Y1, int M2, const float* X2, float* Y2, int N,
                    int K, int ldx, const float* W, int ldw, const float* b, bool relu, int ldy,
                    const float* prefetch = nullptr);

// dX (M, N) = dY (M, K) · Wt (K, N), then zeroed where Xm (M, N) ≤ 0 when Xm is given (the ReLU
// mask of the layer input); Wt is the transposed weight (out, in), offset to the first column
// wanted
void tg_input_grad(int M, int N, int K, const float* dY, int lddy, const float* Wt, int ldwt,
                   const float* Xm, int ldxm, float* dX, int lddx);

// C (M, N) = Aᵀ B, or C += Aᵀ B when accumulate; A (K, M), B (K, N): the weight grad Xᵀ dY
void tg_at_b(int M, int N, int K, const float* A, int lda, const float* B, int ldb, bool accumulate,
             float* C, int ldc);

// The compositional weight grad fused with its mixing, over one block of the weight, rows
// [i0, i1) × columns [j0, j1) of (M, N) = (in, out). Task τ owns rows [offset[τ], offset[τ+1]) of
// X (rows, M) and dY (rows, N); its grad dW_τ = X_τᵀ dY_τ is computed a register tile at a time
// and never stored: each tile of every task is mixed at once, in L1, into
//   dΦ_k = Σ_τ w_τk dW_τ      (phi, dphi (K, M, N); = or += by accumulate; skipped if dphi null)
//   dwv[τ·K + k] += ⟨Φ_k, dW_τ⟩ over the block, as lane vectors of tg_lanes() floats (the caller
//                   sums the lanes; skipped if dwv is null)
// Tasks with no rows are skipped, the others are summed in increasing τ, so a fixed block split
// gives the same bits on any thread count.
struct AtBMix {
  int M = 0, N = 0, K = 0, T = 0;
  const int* offset = nullptr;  // (T + 1) row groups
  const float* X = nullptr;     // (rows, ldx) layer input
  int ldx = 0;
  const float* dY = nullptr;  // (rows, lddy) grad of the pre-activation output
  int lddy = 0;
  const float* w = nullptr;    // (T, K)
  const float* phi = nullptr;  // (K, M, N)
  float* dphi = nullptr;       // (K, M, N) or null
  bool accumulate = false;
  float* dwv = nullptr;  // (T, K, tg_lanes()) or null
  // bf16 (AVX-512 BF16 builds; ignored elsewhere): X and dY pair-packed along the rows, (rows/2,
  // M, 2) and (rows/2, N, 2), task τ's pairs from row offset[τ] (every group even); dW_τ is then
  // summed from these instead of X and dY
  const uint16_t* Xp = nullptr;
  const uint16_t* dYp = nullptr;
};
void tg_at_b_mix(const AtBMix& a, int i0, int i1, int j0, int j1);
// floats per vector of the kernels (the lane count of dwv) and the columns of one register tile
int tg_lanes();
int tg_tile_cols();

// dst (cols, rows) = srcᵀ, src (rows, cols)
void transpose(int rows, int cols, const float* src, int lds, float* dst, int ldd);
// the same, then zeroed where Xm (cols, rows) ≤ 0 (a ReLU mask in dst's orientation) unless Xm
// is null
void transpose_masked(int rows, int cols, const float* src, int lds, const float* Xm, int ldm,
                      float* dst, int ldd);

// rows [i0, i1) of every task's composed weight W_τ = Σ_k w_τk Φ_k: phi (K, in, out), w (T, K),
// W (T, in, out) and, unless Wt is null, its transpose Wt (T, out, in). One pass over Φ: each
// 16 × 16 block of the K sets is loaded once, mixed for every task in registers, and stored in both
// orientations (AVX-512 and in, out multiples of 16; otherwise plain loops). Callers split the
// rows across threads (any split gives the same result).
void compose_rows(int in, int out, int K, int T, const float* phi, const float* w, float* W,
                  float* Wt, int i0, int i1);
void compose_rows_ref(int in, int out, int K, int T, const float* phi, const float* w, float* W,
                      float* Wt, int i0, int i1);
// the same composition written straight into the bf16 operands of the bf16 GEMMs (bf16_gemm.h):
// Wp (T, in/2, out, 2), W_τ pair-packed along in (the forward's B), and, unless Wdx is null,
// Wdx (T, out/2, in, 2), W_τᵀ pair-packed along out (the input grad's B). Each value is the fp32
// sum compose_rows makes, rounded once. in, out, i0 and i1 even; AVX-512 and in, out multiples
// of 16 take the register path (one 16 × 16 block of every task at a time), others plain loops.
void compose_rows_bf16(int in, int out, int K, int T, const float* phi, const float* w,
                       uint16_t* Wp, uint16_t* Wdx, int i0, int i1);

// the same contracts with plain loops in double
void tg_linear_ref(int M, int N, int K, const float* X, int ldx, const float* W, int ldw,
                   const float* b, bool relu, float* Y, int ldy);
void tg_input_grad_ref(int M, int N, int K, const float* dY, int lddy, const float* Wt, int ldwt,
                       const float* Xm, int ldxm, float* dX, int lddx);
// dΦ and ⟨Φ_k, dW_τ⟩ for the whole weight in double (dw (T, K) accumulated as plain floats)
void tg_at_b_mix_ref(const AtBMix& a, float* dw);
void tg_at_b_ref(int M, int N, int K, const float* A, int lda, const float* B, int ldb,
                 bool accumulate, float* C, int ldc);

}  // namespace nn
