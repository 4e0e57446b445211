// The tile-kernel test cases, shared by test_nn (the build's own instruction set) and the
// tile_gemm_avx2 / tile_gemm_generic binaries (the same kernels compiled for the fallbacks), so
// every code path of src/nn/tile_gemm.cpp is checked on an AVX-512 machine too.
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "nn/tile_gemm.h"
#include "util/rng.h"

namespace tile_cases {

inline std::vector<float> randn(util::Rng& r, size_t n) {
  std::vector<float> v(n);
  for (auto& x : v) x = (float)r.normal();
  return v;
}

// max |a - b| / (1 + |b|) over the elements
inline double max_rel(const float* a, const float* b, size_t n) {
  double m = 0;
  for (size_t i = 0; i < n; ++i)
    m = std::max(m, std::fabs((double)a[i] - b[i]) / (1.0 + std::fabs(b[i])));
  return m;
}

}  // namespace tile_cases

TEST_CASE("tile GEMM kernels equal their references on every tile and tail shape") {
  using namespace nn;
  using tile_cases::max_rel;
  using tile_cases::randn;
  util::Rng r = util::Rng::stream(1, "test_tile_gemm");
  CAPTURE(tile_gemm_isa());
  // sizes around the register tile (rows 1..17, columns across one and several vector panels)
  for (int M : {1, 3, 7, 8, 9, 16, 17})
    for (int N : {1, 4, 8, 15, 16, 17, 33, 47, 48, 49, 100, 400})
      for (int K : {0, 1, 5, 39}) {
        CAPTURE(M);
        CAPTURE(N);
        CAPTURE(K);
        // leading dimensions wider than the matrices: strided sub-blocks
        const int lda = K + 3, ldb = N + 5, ldc = N + 2, ldt = M + 1;
        auto X = randn(r, (size_t)M * lda), W = randn(r, (size_t)std::max(K, 1) * ldb),
             b = randn(r, (size_t)N), At = randn(r, (size_t)std::max(K, 1) * ldt);
        auto Xm = randn(r, (size_t)M * ldc);
        std::vector<float> Y1((size_t)M * ldc, 7.f), Y2 = Y1;
        // forward with bias and ReLU, and without bias
        for (int relu = 0; relu < 2; ++relu) {
          tg_linear(M, N, K, X.data(), lda, W.data(), ldb, relu ? b.data() : nullptr, relu,
                    Y1.data(), ldc);
          tg_linear_ref(M, N, K, X.data(), lda, W.data(), ldb, relu ? b.data() : nullptr, relu,
                        Y2.data(), ldc);
          CHECK(max_rel(Y1.data(), Y2.data(), Y1.size()) < 1e-5);
        }
        // input grad with and without the ReLU mask
        for (int mask = 0; mask < 2; ++mask) {
          tg_input_grad(M, N, K, X.data(), lda, W.data(), ldb, mask ? Xm.data() : nullptr, ldc,
                        Y1.data(), ldc);
          tg_input_grad_ref(M, N, K, X.data(), lda, W.data(), ldb, mask ? Xm.data() : nullptr, ldc,
                            Y2.data(), ldc);
          CHECK(max_rel(Y1.data(), Y2.data(), Y1.size()) < 1e-5);
        }
        // weight grad, overwritten then accumulated
        for (int acc = 0; acc < 2; ++acc) {
          tg_at_b(M, N, K, At.data(), ldt, W.data(), ldb, acc, Y1.data(), ldc);
          tg_at_b_ref(M, N, K, At.data(), ldt, W.data(), ldb, acc, Y2.data(), ldc);
          CHECK(max_rel(Y1.data(), Y2.data(), Y1.size()) < 1e-5);
        }
        // the padding columns between rows were never written
        for (int i = 0; i < M; ++i)
          for (int j = N; j < ldc; ++j) REQUIRE(Y1[(size_t)i * ldc + j] == 7.f);
      }
  // ReLU keeps a NaN (a diverged layer must stay visible), the mask zeroes it
  std::vector<float> x = {NAN, 1.f}, w = {1.f}, y(2);
  tg_linear(2, 1, 1, x.data(), 1, w.data(), 1, nullptr, true, y.data(), 1);
  CHECK(std::isnan(y[0]));
  CHECK(y[1] == 1.f);
  std::vector<float> m = {NAN, -1.f};
  tg_input_grad(2, 1, 1, x.data() + 1, 0, w.data(), 1, m.data(), 1, y.data(), 1);
  CHECK(y[0] == 0.f);
  CHECK(y[1] == 0.f);
  // compose (both orientations) on register-block and ragged shapes, any row split
  for (int in : {32, 48, 39})
    for (int out : {16, 400 / 5, 8}) {
      CAPTURE(in);
      CAPTURE(out);
      const int K = 3, T = 4;
      const size_t E = (size_t)in * out;
      auto phi = randn(r, K * E), w = randn(r, (size_t)T * K);
      std::vector<float> W1(T * E), Wt1(T * E), W2(T * E), Wt2(T * E);
      for (int i0 = 0; i0 < in; i0 += 16)
        compose_rows(in, out, K, T, phi.data(), w.data(), W1.data(), Wt1.data(), i0,
                     std::min(in, i0 + 16));
      compose_rows_ref(in, out, K, T, phi.data(), w.data(), W2.data(), Wt2.data(), 0, in);
      CHECK(max_rel(W1.data(), W2.data(), W1.size()) < 1e-5);
      CHECK(max_rel(Wt1.data(), Wt2.data(), Wt1.size()) < 1e-5);
      // without the transpose: W alone, the same values
      std::vector<float> W3(T * E);
      compose_rows(in, out, K, T, phi.data(), w.data(), W3.data(), nullptr, 0, in);
      CHECK(W3 == W1);
    }
  // transposes of register blocks with ragged edges
  for (int rows : {16, 35})
    for (int cols : {32, 17}) {
      std::vector<float> src((size_t)rows * (cols + 1)), dst((size_t)cols * (rows + 2));
      for (size_t i = 0; i < src.size(); ++i) src[i] = (float)i;
      transpose(rows, cols, src.data(), cols + 1, dst.data(), rows + 2);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j)
          REQUIRE(dst[(size_t)j * (rows + 2) + i] == src[(size_t)i * (cols + 1) + j]);
    }
  // transpose of a ragged block
  std::vector<float> src(19 * 21), dst(21 * 20);
  for (size_t i = 0; i < src.size(); ++i) src[i] = (float)i;
  transpose(19, 17, src.data(), 21, dst.data(), 20);
  for (int i = 0; i < 19; ++i)
    for (int j = 0; j < 17; ++j) REQUIRE(dst[(size_t)j * 20 + i] == src[(size_t)i * 21 + j]);
}
