// The bf16 kernel test cases (nn/bf16_gemm.h), shared by test_nn (AVX-512 BF16 where the machine
// has it) and the tile_gemm_avx2 / tile_gemm_generic binaries (the plain-loop fallback), so both
// paths are checked on one machine.
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "nn/bf16_gemm.h"
#include "nn/tile_gemm.h"
#include "util/aligned.h"
#include "util/rng.h"

namespace bf16_cases {
#if defined(__AVX512BF16__) && defined(__AVX512BW__)
constexpr bool BF16_EXPECT_NATIVE = true;
#else
constexpr bool BF16_EXPECT_NATIVE = false;
#endif
// the rounding error bound of an fp32 sum of K exact products: (K + 2) u Σ|a b|
inline double sum_tol(int K, double abs_sum) {
  return (K + 2) * std::ldexp(1.0, -24) * abs_sum + 1e-30;
}
inline std::vector<uint16_t> randn_bf16(util::Rng& r, size_t n) {
  std::vector<uint16_t> v(n);
  for (auto& x : v) x = nn::to_bf16((float)r.normal());
  return v;
}
inline std::vector<float> randn(util::Rng& r, size_t n) {
  std::vector<float> v(n);
  for (auto& x : v) x = (float)r.normal();
  return v;
}
}  // namespace bf16_cases

TEST_CASE("bf16: rounding to nearest even, specials, and the vector conversion equals the scalar") {
  using namespace nn;
  using namespace bf16_cases;
  CHECK(bf16_native() == BF16_EXPECT_NATIVE);
  CHECK(to_bf16(1.0f) == 0x3f80);
  CHECK(to_bf16(-2.0f) == 0xc000);
  // 1 + 2^-8 lies halfway between 1 and 1 + 2^-7: the tie goes to the even 1; 1 + 3·2^-8 to the
  // even 1 + 2^-6; anything above the halfway point rounds up
  CHECK(to_bf16(1.0f + std::ldexp(1.0f, -8)) == 0x3f80);
  CHECK(to_bf16(1.0f + 3 * std::ldexp(1.0f, -8)) == 0x3f82);
  CHECK(to_bf16(1.0f + std::ldexp(1.0f, -8) + std::ldexp(1.0f, -20)) == 0x3f81);
  CHECK(from_bf16(to_bf16(3.140625f)) == 3.140625f);  // representable: unchanged
  CHECK(std::isnan(from_bf16(to_bf16(NAN))));
  CHECK(from_bf16(to_bf16(INFINITY)) == INFINITY);
  CHECK(from_bf16(to_bf16(-0.0f)) == 0.0f);
  // rows of every tail width, with specials among normal numbers of many magnitudes
  util::Rng r = util::Rng::stream(3, "test_bf16_round");
  for (int cols : {2, 14, 16, 18, 40}) {
    CAPTURE(cols);
    const int rows = 3, ld = 41;
    std::vector<float> src((size_t)rows * ld);
    for (auto& x : src) x = (float)(r.normal() * std::pow(10.0, r.uniform(-6, 6)));
    src[1] = NAN;
    src[2] = -INFINITY;
    src[3] = 0.f;
    std::vector<uint16_t> dst((size_t)rows * ld, 0xabcd);
    bf16_round_rows(rows, cols, src.data(), ld, dst.data(), ld);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < ld; ++j) {
        const uint16_t got = dst[(size_t)i * ld + j];
        const float x = src[(size_t)i * ld + j];
        if (j >= cols)
          CHECK(got == 0xabcd);  // nothing past the row's columns is written
        else if (std::isnan(x))
          CHECK(std::isnan(from_bf16(got)));
        else
          CHECK(got == to_bf16(x));
      }
  }
}

TEST_CASE("bf16: pair packing layout, and the GEMMs equal the double references") {
  using namespace nn;
  using namespace bf16_cases;
  util::Rng r = util::Rng::stream(4, "test_bf16_gemm");
  // packing: Bp[q][j] = (B[2q][j], B[2q+1][j])
  {
    const int K = 6, N = 37;
    auto B = randn(r, (size_t)K * N);
    std::vector<uint16_t> Bp((size_t)K * N);
    bf16_pack_pairs(K, N, B.data(), N, Bp.data());
    for (int q = 0; q < K / 2; ++q)
      for (int j = 0; j < N; ++j)
        for (int h = 0; h < 2; ++h)
          CHECK(Bp[(size_t)q * 2 * N + 2 * j + h] == to_bf16(B[(size_t)(2 * q + h) * N + j]));
  }
  // row tails (1..8 rows), column tails (full and partial vectors and panels), short and long k
  const int Ms[] = {1, 5, 8, 13, 128}, Ns[] = {16, 37, 48, 64, 100}, Ks[] = {2, 10, 64, 400};
  for (int M : Ms)
    for (int N : Ns)
      for (int K : Ks) {
        CAPTURE(M);
        CAPTURE(N);
        CAPTURE(K);
        const int lda = K + 2;                                 // a row stride past the row
        auto A = randn_bf16(r, (size_t)std::max(M, 3) * lda);  // >= 3 rows: the pair's second block
        auto B = randn(r, (size_t)K * N);
        std::vector<uint16_t> Bp((size_t)K * N);
        bf16_pack_pairs(K, N, B.data(), N, Bp.data());
        auto bias = randn(r, N);
        // Σ|a b| per output: the scale of the fp32 summation error
        std::vector<double> S((size_t)M * N, 0.0);
        for (int i = 0; i < M; ++i)
          for (int k = 0; k < K; ++k)
            for (int j = 0; j < N; ++j)
              S[(size_t)i * N + j] +=
                  std::fabs((double)from_bf16(A[(size_t)i * lda + k]) *
                            from_bf16(Bp[(size_t)(k / 2) * 2 * N + 2 * j + (k & 1)]));
        for (int variant = 0; variant < 3; ++variant) {
          CAPTURE(variant);
          const float* b = variant == 0 ? nullptr : bias.data();
          const bool relu = variant == 2;
          std::vector<float> Y((size_t)M * N), Yr(Y.size());
          bf16_linear(M, N, K, A.data(), lda, Bp.data(), b, relu, Y.data(), N);
          bf16_linear_ref(M, N, K, A.data(), lda, Bp.data(), b, relu, Yr.data(), N);
          int bad = 0;
          for (size_t e = 0; e < Y.size(); ++e)
            bad += std::fabs((double)Y[e] - Yr[e]) >
                   sum_tol(K, S[e] + (b ? std::fabs(b[e % N]) : 0.0));
          CHECK(bad == 0);
          // two row blocks at once: the same bits as two calls
          std::vector<float> Y1((size_t)M * N), Y2((size_t)3 * N), Z2(Y2.size());
          bf16_linear_pair(M, A.data(), Y1.data(), 3, A.data(), Y2.data(), N, K, lda, Bp.data(), b,
                           relu, N);
          bf16_linear(3, N, K, A.data(), lda, Bp.data(), b, relu, Z2.data(), N);
          CHECK(Y1 == Y);
          CHECK(Y2 == Z2);
        }
        // the input grad, with a ReLU mask of every other sign, on columns [c0, N) of B
        const int c0 = N > 5 ? 5 : 0, nc = N - c0;
        auto Xm = randn(r, (size_t)M * nc);
        std::vector<float> dX((size_t)M * nc), dXr(dX.size());
        bf16_input_grad(M, nc, K, A.data(), lda, Bp.data() + 2 * c0, N, Xm.data(), nc, dX.data(),
                        nc);
        bf16_input_grad_ref(M, nc, K, A.data(), lda, Bp.data() + 2 * c0, N, Xm.data(), nc,
                            dXr.data(), nc);
        int bad = 0, masked_nonzero = 0;
        for (size_t e = 0; e < dX.size(); ++e) {
          bad += std::fabs((double)dX[e] - dXr[e]) > sum_tol(K, S[e / nc * N + c0 + e % nc]);
          masked_nonzero += Xm[e] <= 0.f && dX[e] != 0.f;
        }
        CHECK(bad == 0);
        CHECK(masked_nonzero == 0);
        // the weight grad Aᵀ B of pair-packed A (K, M) and B (K, N), overwrite and accumulate,
        // from column offsets of both
        if (K > 64) continue;  // (the reference is slow)
        std::vector<uint16_t> Ap((size_t)K * (M + 3));
        {
          std::vector<float> Af((size_t)K * (M + 3));
          for (auto& x : Af) x = (float)r.normal();
          bf16_pack_pairs(K, M + 3, Af.data(), M + 3, Ap.data());
        }
        for (int acc = 0; acc < 2; ++acc) {
          std::vector<float> C = randn(r, (size_t)M * (N - c0)), Cr = C;
          bf16_at_b(M, N - c0, K, Ap.data() + 2 * 3, M + 3, Bp.data() + 2 * c0, N, acc == 1,
                    C.data(), N - c0);
          bf16_at_b_ref(M, N - c0, K, Ap.data() + 2 * 3, M + 3, Bp.data() + 2 * c0, N, acc == 1,
                        Cr.data(), N - c0);
          bad = 0;
          const int nc2 = N - c0;
          for (int i = 0; i < M; ++i)
            for (int j = 0; j < nc2; ++j) {
              double sab = acc ? std::fabs(Cr[(size_t)i * nc2 + j]) : 0.0;  // Σ|a b| (+ |C|)
              for (int k = 0; k < K; ++k)
                sab += std::fabs(
                    (double)from_bf16(Ap[(size_t)(k / 2) * 2 * (M + 3) + 2 * (3 + i) + (k & 1)]) *
                    from_bf16(Bp[(size_t)(k / 2) * 2 * N + 2 * (c0 + j) + (k & 1)]));
              bad += std::fabs((double)C[(size_t)i * nc2 + j] - Cr[(size_t)i * nc2 + j]) >
                     sum_tol(K, sab) + 1e-6 * std::fabs(Cr[(size_t)i * nc2 + j]);
            }
          CHECK(bad == 0);
        }
      }
}

TEST_CASE("bf16: compose_rows_bf16 writes compose_rows' sums, rounded, in both packed layouts") {
  using namespace nn;
  using namespace bf16_cases;
  util::Rng r = util::Rng::stream(6, "test_bf16_compose");
  const int shapes[3][2] = {{32, 48}, {64, 400}, {18, 22}};  // register path x2, plain loops
  for (const auto& io : shapes)
    for (int K : {1, 3, 5}) {
      const int in = io[0], out = io[1], T = 3;
      CAPTURE(in);
      CAPTURE(out);
      CAPTURE(K);
      const size_t E = (size_t)in * out;
      util::FloatBuffer phi(K * E), W(T * E), Wt(T * E);
      for (auto& x : phi) x = (float)r.normal();
      const auto w = randn(r, (size_t)T * K);
      compose_rows(in, out, K, T, phi.data(), w.data(), W.data(), Wt.data(), 0, in);
      util::Bf16Buffer Wp(T * E), Wdx(T * E), Wp_only(T * E, 0x1234), expect(E);
      // in strips of 16 rows, as the layer splits them across threads
      for (int i0 = 0; i0 < in; i0 += 16) {
        const int i1 = std::min(in, i0 + 16);
        compose_rows_bf16(in, out, K, T, phi.data(), w.data(), Wp.data(), Wdx.data(), i0, i1);
        compose_rows_bf16(in, out, K, T, phi.data(), w.data(), Wp_only.data(), nullptr, i0, i1);
      }
      for (int t = 0; t < T; ++t) {
        bf16_pack_pairs(in, out, W.data() + t * E, out, expect.data());
        CHECK(std::equal(expect.begin(), expect.end(), Wp.begin() + t * E));
        CHECK(std::equal(expect.begin(), expect.end(), Wp_only.begin() + t * E));
        bf16_pack_pairs(out, in, Wt.data() + t * E, in, expect.data());
        CHECK(std::equal(expect.begin(), expect.end(), Wdx.begin() + t * E));
      }
    }
}
