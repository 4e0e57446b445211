// Row-major float32 GEMM: OpenBLAS cblas_sgemm run single-threaded, so callers can parallelise over
// task groups or fixed tiles with OpenMP (ten 128-row GEMMs run faster that way than with threaded
// BLAS, and a fixed tiling keeps results bit-identical for any thread count). A plain reference
// version sits beside it for tests.
#pragma once

namespace nn {

// once per process (idempotent, thread-safe): pins OpenBLAS to one thread so that BLAS calls made
// inside OpenMP regions do not oversubscribe the cores
void gemm_setup();

// C (M, N) = alpha * op(A) op(B) + beta * C, row-major; op(A) is (M, Kd), op(B) is (Kd, N).
// trans_a: A stored (Kd, M); trans_b: B stored (N, Kd). beta == 0 ignores C's old contents (NaN-safe).
void sgemm(bool trans_a, bool trans_b, int M, int N, int Kd, float alpha, const float* A, int lda,
           const float* B, int ldb, float beta, float* C, int ldc);

// the same contract with plain loops (double accumulation): the reference for tests
void sgemm_ref(bool trans_a, bool trans_b, int M, int N, int Kd, float alpha, const float* A,
               int lda, const float* B, int ldb, float beta, float* C, int ldc);

}  // namespace nn
