// OpenBLAS sgemm wrapper (single-threaded BLAS) and its plain reference.
#include "nn/gemm.h"

#include <cblas.h>

#include <mutex>

namespace nn {

void gemm_setup() {
  static std::once_flag once;
  std::call_once(once, [] { openblas_set_num_threads(1); });
}

void sgemm(bool trans_a, bool trans_b, int M, int N, int Kd, float alpha, const float* A, int lda,
           const float* B, int ldb, float beta, float* C, int ldc) {
  if (M <= 0 || N <= 0) return;
  // an empty reduction still has to apply beta to C
  if (Kd <= 0) {
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < N; ++j) {
        float& c = C[(size_t)i * ldc + j];
        c = beta == 0.f ? 0.f : beta * c;
      }
    return;
  }
  cblas_sgemm(CblasRowMajor, trans_a ? CblasTrans : CblasNoTrans,
              trans_b ? CblasTrans : CblasNoTrans, M, N, Kd, alpha, A, lda, B, ldb, beta, C, ldc);
}

void sgemm_ref(bool trans_a, bool trans_b, int M, int N, int Kd, float alpha, const float* A,
               int lda, const float* B, int ldb, float beta, float* C, int ldc) {
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      double acc = 0;
      for (int k = 0; k < Kd; ++k) {
        double a = trans_a ? A[(size_t)k * lda + i] : A[(size_t)i * lda + k];
        double b = trans_b ? B[(size_t)j * ldb + k] : B[(size_t)k * ldb + j];
        acc += a * b;
      }
      float& c = C[(size_t)i * ldc + j];
      c = (float)(alpha * acc + (beta == 0.f ? 0.0 : (double)beta * c));
    }
}

}  // namespace nn
