// The tile-kernel test cases, shared by test_nn (the build's own instruction set) and the
// tile_gemm_avx2 / tile_gemm_generic binaries (the same kernels compiled for the fallbacks), so
// every code path of src/nn/tile_gemm.cpp is checked on an AVX-512 machine too.
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "nn/tile_gemm.h"
#include "util/aligned.h"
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
        // two row blocks on one W: each as its own forward (the second block: X's rows from 1)
        if (M > 1) {
          std::vector<float> P1 = Y1, P2 = Y1;
          tg_linear_pair(1, X.data(), P1.data(), M - 1, X.data() + lda, P1.data() + ldc, N, K, lda,
                         W.data(), ldb, b.data(), true, ldc);
          tg_linear(M, N, K, X.data(), lda, W.data(), ldb, b.data(), true, P2.data(), ldc);
          CHECK(P1 == P2);
          // fetching a next call's weights ahead changes nothing
          tg_linear(M, N, K, X.data(), lda, W.data(), ldb, b.data(), true, P1.data(), ldc,
                    W.data());
          CHECK(P1 == P2);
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
  // one contiguous output column (a value head): the row-dot forward and the transposed weight
  // grad, against the same references
  for (int M : {1, 7, 8, 9, 17, 130})
    for (int K : {0, 1, 15, 16, 17, 400}) {
      CAPTURE(M);
      CAPTURE(K);
      const int ldx = K + 1, ldt = M + 3, ldy = 2;
      auto X = randn(r, (size_t)M * ldx), w = randn(r, (size_t)std::max(K, 1)), b = randn(r, 1),
           At = randn(r, (size_t)std::max(K, 1) * ldt), B = randn(r, (size_t)std::max(K, 1) * 2);
      for (int relu = 0; relu < 2; ++relu) {
        std::vector<float> Y1((size_t)M * ldy, 7.f), Y2 = Y1, P = Y1;
        tg_linear(M, 1, K, X.data(), ldx, w.data(), 1, relu ? b.data() : nullptr, relu, Y1.data(),
                  ldy);
        tg_linear_ref(M, 1, K, X.data(), ldx, w.data(), 1, relu ? b.data() : nullptr, relu,
                      Y2.data(), ldy);
        CHECK(max_rel(Y1.data(), Y2.data(), Y1.size()) < 1e-5);
        for (int i = 0; i < M; ++i) REQUIRE(Y1[(size_t)i * ldy + 1] == 7.f);
        if (M > 1) {
          tg_linear_pair(1, X.data(), P.data(), M - 1, X.data() + ldx, P.data() + ldy, 1, K, ldx,
                         w.data(), 1, relu ? b.data() : nullptr, relu, ldy);
          CHECK(P == Y1);
        }
      }
      // C (M, 1) = Aᵀ B with B's column strided, C contiguous: overwritten, then accumulated
      std::vector<float> C1(M, 0.5f), C2 = C1;
      for (int acc = 0; acc < 2; ++acc) {
        tg_at_b(M, 1, K, At.data(), ldt, B.data(), 2, acc, C1.data(), 1);
        tg_at_b_ref(M, 1, K, At.data(), ldt, B.data(), 2, acc, C2.data(), 1);
        CHECK(max_rel(C1.data(), C2.data(), C1.size()) < 1e-5);
      }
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
  // the masked transpose: register blocks and ragged edges, zero where the mask is not positive
  // (NaN included)
  for (int rows : {16, 32, 35})
    for (int cols : {16, 48, 17}) {
      CAPTURE(rows);
      CAPTURE(cols);
      auto src = randn(r, (size_t)rows * (cols + 1)), m = randn(r, (size_t)cols * (rows + 3));
      m[0] = NAN;
      std::vector<float> dst((size_t)cols * (rows + 2), 7.f);
      transpose_masked(rows, cols, src.data(), cols + 1, m.data(), rows + 3, dst.data(), rows + 2);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j) {
          const float want =
              m[(size_t)j * (rows + 3) + i] > 0.f ? src[(size_t)i * (cols + 1) + j] : 0.f;
          REQUIRE(dst[(size_t)j * (rows + 2) + i] == want);
        }
      // without a mask: the plain transpose
      transpose_masked(rows, cols, src.data(), cols + 1, nullptr, 0, dst.data(), rows + 2);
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

TEST_CASE(
    "fused weight grad + mixing equals its reference (tails, empty groups, any K, > 16 tasks)") {
  using namespace nn;
  using tile_cases::max_rel;
  using tile_cases::randn;
  util::Rng r = util::Rng::stream(2, "test_tile_gemm_mix");
  CAPTURE(tile_gemm_isa());
  struct Case {
    int M, N, K, T;
  };
  // register-tile multiples and ragged edges; K through every compiled set count and the sliced
  // counts above it (9, 13, 20: MT50's PaCo); T = 20 needs two buffer fills, T = 50 four
  // (N = 1 runs transposed: M = 130 gives several one-row tiles and a tail in each block)
  for (Case c : {Case{16, 48, 5, 3}, Case{17, 49, 5, 4}, Case{9, 1, 1, 3}, Case{130, 1, 5, 4},
                 Case{40, 1, 9, 20}, Case{40, 100, 2, 20}, Case{23, 33, 3, 5}, Case{8, 16, 4, 2},
                 Case{13, 20, 6, 3}, Case{12, 57, 7, 2}, Case{21, 96, 8, 3}, Case{10, 30, 9, 4},
                 Case{17, 49, 13, 6}, Case{24, 100, 20, 50}, Case{20, 1, 20, 50}})
    for (int acc = 0; acc < 2; ++acc) {
      CAPTURE(c.M);
      CAPTURE(c.N);
      CAPTURE(c.K);
      CAPTURE(c.T);
      CAPTURE(acc);
      // uneven groups, task 1 empty (and the last one when T > 3)
      std::vector<int> off(c.T + 1, 0);
      for (int t = 0; t < c.T; ++t) {
        const bool empty = t == 1 || (c.T > 3 && t == c.T - 1);
        off[t + 1] = off[t] + (empty ? 0 : 1 + (7 * t + 3) % 11);
      }
      const int rows = off[c.T];
      const int ldx = c.M + 3, lddy = c.N + 1;
      const size_t E = (size_t)c.M * c.N;
      auto X = randn(r, (size_t)rows * ldx), dY = randn(r, (size_t)rows * lddy);
      auto phi = randn(r, c.K * E), w = randn(r, (size_t)c.T * c.K), d0 = randn(r, c.K * E);
      AtBMix a;
      a.M = c.M;
      a.N = c.N;
      a.K = c.K;
      a.T = c.T;
      a.offset = off.data();
      a.X = X.data();
      a.ldx = ldx;
      a.dY = dY.data();
      a.lddy = lddy;
      a.w = w.data();
      a.phi = phi.data();
      a.accumulate = acc;
      std::vector<float> dphi1 = d0, dphi2 = d0;
      std::vector<float> dwv((size_t)c.T * c.K * tg_lanes(), 0.f), dw1(c.T * c.K, 0.f),
          dw2(c.T * c.K, 0.f);
      a.dphi = dphi1.data();
      a.dwv = dwv.data();
      // an uneven split into blocks: rows in thirds, columns in one-and-a-half tile panels
      const int bi = std::max(1, c.M / 3), bj = tg_tile_cols() * 3 / 2;
      auto run_blocks = [&] {
        for (int i0 = 0; i0 < c.M; i0 += bi)
          for (int j0 = 0; j0 < c.N; j0 += bj)
            tg_at_b_mix(a, i0, std::min(c.M, i0 + bi), j0, std::min(c.N, j0 + bj));
      };
      run_blocks();
      for (size_t q = 0; q < dw1.size(); ++q)
        for (int l = 0; l < tg_lanes(); ++l) dw1[q] += dwv[q * tg_lanes() + l];
      a.dphi = dphi2.data();
      tg_at_b_mix_ref(a, dw2.data());
      CHECK(max_rel(dphi1.data(), dphi2.data(), dphi1.size()) < 1e-5);
      CHECK(max_rel(dw1.data(), dw2.data(), dw1.size()) < 1e-4);
      // the empty task gets no w grad at all; dΦ alone and ⟨Φ, dW⟩ alone give the same values
      for (int k = 0; k < c.K; ++k) CHECK(dw1[(size_t)1 * c.K + k] == 0.f);
      std::vector<float> dphi3 = d0, dwv3(dwv.size(), 0.f);
      a.dphi = dphi3.data();
      a.dwv = nullptr;
      run_blocks();
      CHECK(dphi3 == dphi1);
      a.dphi = nullptr;
      a.dwv = dwv3.data();
      run_blocks();
      CHECK(dwv3 == dwv);
    }
}

TEST_CASE("fused weight grad + mixing: each of K = 20 sets equals a K = 1 run on it, bit for bit") {
  // K > 8 runs in slices of compiled set counts; each dΦ_k and each lane of ⟨Φ_k, dW_τ⟩ must be
  // the very sum a one-set run on Φ_k and w[:, k] makes (the slicing changes no bit)
  using namespace nn;
  using tile_cases::randn;
  util::Rng r = util::Rng::stream(3, "test_tile_gemm_mix_slices");
  CAPTURE(tile_gemm_isa());
  for (int N : {1, 100}) {
    CAPTURE(N);
    const int M = 24, K = 20, T = 50, L = tg_lanes();
    std::vector<int> off(T + 1, 0);
    for (int t = 0; t < T; ++t) off[t + 1] = off[t] + (t == 7 ? 0 : 1 + (5 * t + 2) % 9);
    const size_t E = (size_t)M * N;
    auto X = randn(r, (size_t)off[T] * M), dY = randn(r, (size_t)off[T] * N);
    auto phi = randn(r, K * E), w = randn(r, (size_t)T * K), d0 = randn(r, K * E);
    AtBMix a;
    a.M = M;
    a.N = N;
    a.T = T;
    a.offset = off.data();
    a.X = X.data();
    a.ldx = M;
    a.dY = dY.data();
    a.lddy = N;
    a.accumulate = true;
    // all K sets in one call
    std::vector<float> dphi = d0, dwv((size_t)T * K * L, 0.f);
    a.K = K;
    a.w = w.data();
    a.phi = phi.data();
    a.dphi = dphi.data();
    a.dwv = dwv.data();
    tg_at_b_mix(a, 0, M, 0, N);
    // each set alone
    for (int k = 0; k < K; ++k) {
      CAPTURE(k);
      std::vector<float> wk(T), dphik(d0.begin() + k * E, d0.begin() + (k + 1) * E),
          dwvk((size_t)T * L, 0.f);
      for (int t = 0; t < T; ++t) wk[t] = w[(size_t)t * K + k];
      a.K = 1;
      a.w = wk.data();
      a.phi = phi.data() + k * E;
      a.dphi = dphik.data();
      a.dwv = dwvk.data();
      tg_at_b_mix(a, 0, M, 0, N);
      CHECK(std::equal(dphik.begin(), dphik.end(), dphi.begin() + k * E));
      bool same = true;
      for (int t = 0; t < T; ++t)
        for (int l = 0; l < L; ++l)
          same = same && dwvk[(size_t)t * L + l] == dwv[((size_t)t * K + k) * L + l];
      CHECK(same);
    }
  }
}

TEST_CASE(
    "compose_rows: the register path (aligned, multiples of 16) gives the plain loops' bits") {
  // both sum Σ_k w_τk Φ_k in the order k = 0 .. K-1 (the first set multiplied, the others fused);
  // a destination one float off its 64-byte alignment takes the plain loops
  using namespace nn;
  util::Rng r = util::Rng::stream(4, "test_compose_paths");
  for (int K : {1, 5, 20}) {
    CAPTURE(K);
    const int in = 32, out = 48, T = 5;
    const size_t E = (size_t)in * out;
    util::FloatBuffer phi(K * E), w((size_t)T * K), fast(T * E), plain(T * E + 1);
    for (auto& x : phi) x = (float)r.normal();
    for (auto& x : w) x = (float)r.normal();
    for (int i0 = 0; i0 < in; i0 += 16)
      compose_rows(in, out, K, T, phi.data(), w.data(), fast.data(), nullptr, i0, i0 + 16);
    compose_rows(in, out, K, T, phi.data(), w.data(), plain.data() + 1, nullptr, 0, in);
    CHECK(std::equal(fast.begin(), fast.end(), plain.begin() + 1));
  }
}
