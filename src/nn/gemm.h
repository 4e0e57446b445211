// Row-major float32 GEMM through a library: OpenBLAS cblas_sgemm run single-threaded (or Eigen), so
// callers can parallelise over task groups with OpenMP. The networks no longer use it (their own
// kernels in tile_gemm.h ran faster on these shapes); it serves the bare-sgemm probe of `bench
// update` and the tests. A plain reference version sits beside it.
#pragma once

namespace nn {

// which kernel library runs sgemm. Measured on this machine (AMD EPYC Zen 5, 1 thread, 128-row
// per-task GEMMs): OpenBLAS's AVX-512 (Cooperlake) kernels and Eigen 3.4 are within ±10% on
// 400×400, OpenBLAS is ~1.7× faster on the thin 39→400 / 400→8 shapes, but with
// OPENBLAS_CORETYPE=Haswell (AVX2 kernels) OpenBLAS halves while Eigen is unaffected.
enum class GemmBackend {
  automatic,  // eigen when OpenBLAS runs without AVX-512 kernels on an AVX-512 CPU, else openblas
  openblas,
  eigen,
};

// once per process (idempotent, thread-safe): pins OpenBLAS and Eigen to one thread so that GEMMs
// called inside OpenMP regions do not oversubscribe the cores, and resolves the automatic backend
// (a fixed rule on the OpenBLAS core name and the CPU, never a timing: results stay reproducible).
// Whatever the backend, row-major NN calls with N mod 16 in 1..8 run on Eigen (OpenBLAS allocates
// on each of those calls; see gemm.cpp).
void gemm_setup();
// choose the backend (automatic resolves as above); call before the hot loop, not inside it
void gemm_set_backend(GemmBackend b);
GemmBackend gemm_backend();       // the resolved backend in use
const char* gemm_backend_name();  // "openblas (Cooperlake)", "eigen", ...

// C (M, N) = alpha * op(A) op(B) + beta * C, row-major; op(A) is (M, Kd), op(B) is (Kd, N).
// trans_a: A stored (Kd, M); trans_b: B stored (N, Kd). beta == 0 ignores C's old contents
// (NaN-safe).
void sgemm(bool trans_a, bool trans_b, int M, int N, int Kd, float alpha, const float* A, int lda,
           const float* B, int ldb, float beta, float* C, int ldc);

// the same contract with plain loops (double accumulation): the reference for tests
void sgemm_ref(bool trans_a, bool trans_b, int M, int N, int Kd, float alpha, const float* A,
               int lda, const float* B, int ldb, float beta, float* C, int ldc);

}  // namespace nn
