// OpenBLAS sgemm wrapper (single-threaded BLAS) and its plain reference.
#include "nn/gemm.h"

#include <cblas.h>

// Eigen's AVX-512 GEMM kernel trips GCC 12's -Wmaybe-uninitialized inside <avx512fintrin.h>
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Eigen's GEMM packs its blocks into a heap buffer per call above 128 KiB; 1 MiB keeps every block
// of these shapes on the (8 MiB) thread stack, so the hot loop does not allocate
#define EIGEN_STACK_ALLOCATION_LIMIT (1 << 20)
#include <Eigen/Core>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <mutex>

namespace nn {

namespace {

std::atomic<int> g_backend{(int)GemmBackend::automatic};
char g_name[96] = "unset";

// OpenBLAS core names whose sgemm kernels use AVX-512
bool blas_core_has_avx512(const char* core) {
  for (const char* c : {"SkylakeX", "Cooperlake", "SapphireRapids"})
    if (std::strcmp(core, c) == 0) return true;
  return false;
}

GemmBackend resolve(GemmBackend b) {
  if (b != GemmBackend::automatic) return b;
  const bool cpu_avx512 = __builtin_cpu_supports("avx512f");
  return cpu_avx512 && !blas_core_has_avx512(openblas_get_corename()) ? GemmBackend::eigen
                                                                      : GemmBackend::openblas;
}

using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using CMap = Eigen::Map<const RowMat, 0, Eigen::OuterStride<>>;
using MMap = Eigen::Map<RowMat, 0, Eigen::OuterStride<>>;

// C = alpha op(A) op(B) + beta C through Eigen's own GEMM kernel
void sgemm_eigen(bool ta, bool tb, int M, int N, int Kd, float alpha, const float* A, int lda,
                 const float* B, int ldb, float beta, float* C, int ldc) {
  CMap a(A, ta ? Kd : M, ta ? M : Kd, Eigen::OuterStride<>(lda));
  CMap b(B, tb ? N : Kd, tb ? Kd : N, Eigen::OuterStride<>(ldb));
  MMap c(C, M, N, Eigen::OuterStride<>(ldc));
  if (beta == 0.f)
    c.setZero();
  else if (beta != 1.f)
    c *= beta;
  if (!ta && !tb) c.noalias() += alpha * a * b;
  if (!ta && tb) c.noalias() += alpha * a * b.transpose();
  if (ta && !tb) c.noalias() += alpha * a.transpose() * b;
  if (ta && tb) c.noalias() += alpha * a.transpose() * b.transpose();
}

}  // namespace

void gemm_setup() {
  static std::once_flag once;
  std::call_once(once, [] {
    openblas_set_num_threads(1);
    Eigen::setNbThreads(1);
    gemm_set_backend((GemmBackend)g_backend.load());
  });
}

void gemm_set_backend(GemmBackend b) {
  const GemmBackend r = resolve(b);
  g_backend.store((int)r);
  if (r == GemmBackend::eigen)
    std::snprintf(g_name, sizeof g_name, "eigen (openblas core %s)", openblas_get_corename());
  else
    std::snprintf(g_name, sizeof g_name, "openblas (%s)", openblas_get_corename());
}

GemmBackend gemm_backend() { return resolve((GemmBackend)g_backend.load()); }

const char* gemm_backend_name() {
  gemm_setup();
  return g_name;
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
  if (g_backend.load(std::memory_order_relaxed) == (int)GemmBackend::eigen) {
    sgemm_eigen(trans_a, trans_b, M, N, Kd, alpha, A, lda, B, ldb, beta, C, ldc);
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
