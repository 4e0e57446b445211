// Mixed-precision GEMM kernels (opt-in, `precision = bf16`): both operands rounded to bfloat16
// (8-bit mantissa, round to nearest even), products summed in float32. On a CPU with AVX-512 BF16
// one instruction (vdpbf16ps) does 32 multiply-adds where an fp32 FMA does 16, and the operands
// take half the memory; elsewhere plain loops compute the same sums (slowly).
//
// Layout: bf16 values are uint16_t bit patterns. The reduction index k runs over pairs: an A row
// (M, K) is plain row-major bf16 (K even, pairs (2q, 2q+1) adjacent), and B (K, N) is stored
// pair-packed, Bp (K/2, N, 2): Bp[q][j] = (B[2q][j], B[2q+1][j]). Every output element is one
// fixed-order sum over k, so results do not depend on how callers split the work across threads.
// Plain reference versions (double accumulation of the same bf16 inputs) sit beside each for tests.
#pragma once
#include <cstdint>

namespace nn {

// whether the kernels run on AVX-512 BF16 instructions in this build (false: the plain loops)
bool bf16_native();

// the bfloat16 nearest to x (ties to even; NaN stays NaN), and its value as a float
uint16_t to_bf16(float x);
float from_bf16(uint16_t h);

// dst (rows, cols) bf16 = src (rows, cols) rounded; cols even
void bf16_round_rows(int rows, int cols, const float* src, int lds, uint16_t* dst, int ldd);

// Bp (K/2, N, 2) = B (K, N) rounded and pair-packed (rows 2q and 2q+1 interleaved); K even
void bf16_pack_pairs(int K, int N, const float* B, int ldb, uint16_t* Bp);

// Y (M, N) = A (M, K) · B + b (N), then ReLU if relu; A bf16 with row stride lda, Bp (K/2, N, 2)
// the pair-packed B; b may be null
void bf16_linear(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp,
                 const float* b, bool relu, float* Y, int ldy);

// the same for two row blocks on one B (B is read from memory once): Y1 from A1, Y2 from A2
void bf16_linear_pair(int M1, const uint16_t* A1, float* Y1, int M2, const uint16_t* A2, float* Y2,
                      int N, int K, int lda, const uint16_t* Bp, const float* b, bool relu,
                      int ldy);

// dX (M, N) = A (M, K) · B, then zeroed where Xm (M, N) ≤ 0 when Xm is given (a ReLU mask); the
// input grad dY · Wᵀ with A = dY in bf16 and Bp = Wᵀ pair-packed with ldb (≥ N) columns per
// pair row, offset to the first column wanted
void bf16_input_grad(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp, int ldb,
                     const float* Xm, int ldxm, float* dX, int lddx);

// the weight grad C (M, N) = Aᵀ B, or C += Aᵀ B when accumulate, for A (K, M) and B (K, N) both
// pair-packed along K: Ap (K/2, lda, 2) and Bp (K/2, ldb, 2), each offset to its first column
void bf16_at_b(int M, int N, int K, const uint16_t* Ap, int lda, const uint16_t* Bp, int ldb,
               bool accumulate, float* C, int ldc);

// the same contracts with plain loops in double over the same bf16 values
void bf16_linear_ref(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp,
                     const float* b, bool relu, float* Y, int ldy);
void bf16_input_grad_ref(int M, int N, int K, const uint16_t* A, int lda, const uint16_t* Bp,
                         int ldb, const float* Xm, int ldxm, float* dX, int lddx);
void bf16_at_b_ref(int M, int N, int K, const uint16_t* Ap, int lda, const uint16_t* Bp, int ldb,
                   bool accumulate, float* C, int ldc);

}  // namespace nn
