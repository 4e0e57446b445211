// Tests of src/nn: GEMM wrapper, compositional layer, MLP, tanh-Gaussian head, Adam, initialisers.
// Finite-difference checks run the optimised float code and difference a double loss.
// The kernel benchmark is a skipped case: test_nn -tc="bench*" --no-skip
#include <doctest/doctest.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "bf16_gemm_cases.h"
#include "nn/adam.h"
#include "bench/nn_kernels.h"
#include "nn/bf16_gemm.h"
#include "nn/comp_linear.h"
#include "nn/gemm.h"
#include "nn/init.h"
#include "nn/mlp.h"
#include "nn/tanh_gaussian.h"
#include "tile_gemm_cases.h"
#include "util/error.h"
#include "util/memory.h"
#include "util/rng.h"

using namespace nn;

namespace {

std::vector<float> randn(util::Rng& r, size_t n, double scale = 1.0) {
  std::vector<float> v(n);
  for (auto& x : v) x = (float)(scale * r.normal());
  return v;
}

double dot(const float* a, const std::vector<float>& b) {
  double s = 0;
  for (size_t i = 0; i < b.size(); ++i) s += (double)a[i] * b[i];
  return s;
}

// max |a - b| / (1 + |b|) over the elements
double max_rel(const float* a, const float* b, size_t n) {
  double m = 0;
  for (size_t i = 0; i < n; ++i)
    m = std::max(m, std::fabs((double)a[i] - b[i]) / (1.0 + std::fabs(b[i])));
  return m;
}

// uneven task groups, task 1 and the last one empty
const std::vector<int> kOffsets = {0, 3, 3, 10, 11, 11};  // T = 5, N = 11

MlpConfig small_config(std::vector<LayerKind> kinds, int K, std::vector<int> dims = {5, 6, 7, 3}) {
  MlpConfig c;
  c.dims = dims;
  c.kinds = kinds;
  c.K = K;
  c.T = (int)kOffsets.size() - 1;
  c.max_rows = kOffsets.back() + 4;
  return c;
}

void init_random(Mlp& net, util::Rng& r, float scale = 0.5f) {
  for (size_t i = 0; i < net.num_params(); ++i) net.params()[i] = (float)(scale * r.normal());
}

}  // namespace

TEST_CASE("sgemm matches the reference for every transpose combination and backend") {
  gemm_setup();
  util::Rng r = util::Rng::stream(1, "test_gemm");
  const int M = 13, N = 9, Kd = 17;
  const GemmBackend keep = gemm_backend();
  for (GemmBackend be : {GemmBackend::openblas, GemmBackend::eigen}) {
    gemm_set_backend(be);
    CAPTURE(gemm_backend_name());
    for (int ta = 0; ta < 2; ++ta)
      for (int tb = 0; tb < 2; ++tb) {
        auto A = randn(r, (size_t)M * Kd), B = randn(r, (size_t)Kd * N),
             C0 = randn(r, (size_t)M * N);
        auto C1 = C0, C2 = C0;
        const int lda = ta ? M : Kd, ldb = tb ? Kd : N;
        sgemm(ta, tb, M, N, Kd, 0.7f, A.data(), lda, B.data(), ldb, 0.5f, C1.data(), N);
        sgemm_ref(ta, tb, M, N, Kd, 0.7f, A.data(), lda, B.data(), ldb, 0.5f, C2.data(), N);
        CHECK(max_rel(C1.data(), C2.data(), C1.size()) < 1e-5);
      }
    // beta = 0 ignores NaN in C, Kd = 0 gives beta·C
    std::vector<float> A(6, 1.f), B(6, 1.f), C(4, NAN);
    sgemm(false, false, 2, 2, 3, 1.f, A.data(), 3, B.data(), 2, 0.f, C.data(), 2);
    CHECK(C[0] == 3.f);
    sgemm(false, false, 2, 2, 0, 1.f, A.data(), 3, B.data(), 2, 2.f, C.data(), 2);
    CHECK(C[3] == 6.f);
    // a strided (lda > cols) sub-block
    std::vector<float> big(8 * 10, 1.f), Bs(10 * 3, 2.f), Cs(8 * 3);
    sgemm(false, false, 4, 3, 5, 1.f, big.data() + 2, 10, Bs.data(), 3, 0.f, Cs.data(), 3);
    CHECK(Cs[0] == 10.f);
  }
  gemm_set_backend(keep);
}

TEST_CASE("comp layer: optimised forward/backward equal the reference (all kinds, empty groups)") {
  gemm_setup();
  util::Rng r = util::Rng::stream(2, "test_layer_ref");
  const int T = (int)kOffsets.size() - 1, N = kOffsets.back();
  // a narrow layer (dX from W_τᵀ), a wide one (dX through the transposes) and a one-column head
  // (row-dot forward, transposed weight grad)
  const int shapes[3][2] = {{9, 6}, {9, 20}, {37, 1}};
  for (const auto& io : shapes)
    for (LayerKind kind : {LayerKind::compositional, LayerKind::shared, LayerKind::per_task})
      for (int acc = 0; acc < 2; ++acc) {
        CAPTURE(io[0]);
        CAPTURE(io[1]);
        CAPTURE((int)kind);
        CAPTURE(acc);
        CompLinearShape s{io[0], io[1],
                          kind == LayerKind::shared     ? 1
                          : kind == LayerKind::per_task ? T
                                                        : 3,
                          T, kind};
        CompLinear layer(s, true, N);
        auto phi = randn(r, s.weight_size()), phib = randn(r, s.bias_size()),
             w = randn(r, (size_t)T * 3);
        auto X = randn(r, (size_t)N * s.in), dY = randn(r, (size_t)N * s.out);
        for (size_t i = 0; i < X.size(); i += 3)
          X[i] = -std::fabs(X[i]);  // some ReLU-masked inputs
        for (int relu = 0; relu < 2; ++relu) {
          std::vector<float> Y1((size_t)N * s.out), Y2(Y1.size());
          layer.compose(phi.data(), phib.data(), w.data());
          layer.forward(kOffsets.data(), X.data(), phi.data(), phib.data(), Y1.data(), relu);
          comp_forward_ref(s, kOffsets.data(), X.data(), phi.data(), phib.data(), w.data(),
                           Y2.data(), relu);
          CHECK(max_rel(Y1.data(), Y2.data(), Y1.size()) < 1e-5);
        }
        // backward: start grads from a nonzero value to check overwrite vs accumulate
        std::vector<float> dX1(X.size()), dX2(X.size());
        auto dphi1 = randn(r, s.weight_size()), dphib1 = randn(r, s.bias_size()),
             dw1 = randn(r, w.size());
        auto dphi2 = dphi1, dphib2 = dphib1, dw2 = dw1;
        LayerGrads g1{dX1.data(), true, dphi1.data(), dphib1.data(), acc == 1, dw1.data()};
        LayerGrads g2{dX2.data(), true, dphi2.data(), dphib2.data(), acc == 1, dw2.data()};
        layer.backward(kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(), w.data(), g1);
        comp_backward_ref(s, kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(),
                          w.data(), g2);
        CHECK(max_rel(dX1.data(), dX2.data(), dX1.size()) < 1e-5);
        CHECK(max_rel(dphi1.data(), dphi2.data(), dphi1.size()) < 1e-5);
        CHECK(max_rel(dphib1.data(), dphib2.data(), dphib1.size()) < 1e-5);
        CHECK(max_rel(dw1.data(), dw2.data(), dw1.size()) < 1e-5);
        // dw alone (no dX, no dΦ), and dΦ alone
        auto dw3 = dw1, dw4 = dw1;
        layer.backward(kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(), w.data(),
                       LayerGrads{nullptr, false, nullptr, nullptr, false, dw3.data()});
        comp_backward_ref(s, kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(),
                          w.data(),
                          LayerGrads{nullptr, false, nullptr, nullptr, false, dw4.data()});
        CHECK(max_rel(dw3.data(), dw4.data(), dw3.size()) < 1e-5);
        auto dphi3 = dphi1, dphib3 = dphib1;
        layer.backward(kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(), w.data(),
                       LayerGrads{nullptr, false, dphi3.data(), dphib3.data(), true, nullptr});
        comp_backward_ref(s, kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(),
                          w.data(),
                          LayerGrads{nullptr, false, dphi1.data(), dphib1.data(), true, nullptr});
        CHECK(max_rel(dphi3.data(), dphi1.data(), dphi1.size()) < 1e-5);
        CHECK(max_rel(dphib3.data(), dphib1.data(), dphib1.size()) < 1e-5);
        // only the last 2 input columns of dX: the same numbers as the full dX (relu=false)
        std::vector<float> dXc((size_t)N * 2), dXf(X.size());
        LayerGrads gc;
        gc.dX = dXc.data();
        gc.dx_col0 = s.in - 2;
        layer.backward(kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(), w.data(), gc);
        LayerGrads gf;
        gf.dX = dXf.data();
        layer.backward(kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(), w.data(), gf);
        for (int rr = 0; rr < N; ++rr)
          for (int j = 0; j < 2; ++j)
            CHECK(dXc[(size_t)rr * 2 + j] ==
                  doctest::Approx(dXf[(size_t)rr * s.in + s.in - 2 + j]));
        std::vector<float> dXr((size_t)N * 2);
        gc.dX = dXr.data();
        comp_backward_ref(s, kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(),
                          w.data(), gc);
        CHECK(max_rel(dXc.data(), dXr.data(), dXc.size()) < 1e-5);
      }
}

// ---- the bf16 layer (the kernels: bf16_gemm_cases.h)

TEST_CASE("bf16 layer: every GEMM within the bf16 rounding bound of the fp32 reference") {
  gemm_setup();
  util::Rng r = util::Rng::stream(5, "test_bf16_layer");
  const int T = (int)kOffsets.size() - 1;
  // only hidden-to-hidden layers qualify (in, out even and >= 64)
  CHECK_FALSE(CompLinear(CompLinearShape{9, 20, 3, T, LayerKind::compositional}, true, 16, true)
                  .uses_bf16());
  CHECK_FALSE(
      CompLinear(CompLinearShape{39, 400, 1, T, LayerKind::shared}, true, 16, true).uses_bf16());
  CHECK_FALSE(
      CompLinear(CompLinearShape{400, 8, 1, T, LayerKind::shared}, true, 16, true).uses_bf16());
  CHECK_FALSE(
      CompLinear(CompLinearShape{64, 64, 1, T, LayerKind::shared}, true, 16, false).uses_bf16());
  // odd row groups keep the weight grads in fp32 (the fp32 layer's bits); even ones (the
  // trainer's batches) sum them from bf16 pairs where the build has AVX-512 BF16
  const std::vector<int> even_offsets = {0, 4, 4, 10, 12, 12};
  const int shapes[3][2] = {{64, 64}, {96, 80}, {66, 70}};
  for (const std::vector<int>* offs : {&kOffsets, &even_offsets})
    for (const auto& io : shapes)
      for (LayerKind kind : {LayerKind::compositional, LayerKind::shared, LayerKind::per_task}) {
        const bool even = offs == &even_offsets;
        const int N = offs->back();
        const int* off = offs->data();
        CAPTURE(even);
        CAPTURE(io[0]);
        CAPTURE(io[1]);
        CAPTURE((int)kind);
        const int K = kind == LayerKind::shared ? 1 : kind == LayerKind::per_task ? T : 3;
        CompLinearShape s{io[0], io[1], K, T, kind};
        CompLinear lb(s, true, N, true), lf(s, true, N, false);
        REQUIRE(lb.uses_bf16());
        auto phi = randn(r, s.weight_size(), 0.2), phib = randn(r, s.bias_size()),
             w = randn(r, (size_t)T * K);
        auto X = randn(r, (size_t)N * s.in), dY = randn(r, (size_t)N * s.out);
        for (size_t i = 0; i < X.size(); i += 3) X[i] = -std::fabs(X[i]);
        lb.compose(phi.data(), phib.data(), w.data());
        lf.compose(phi.data(), phib.data(), w.data());
        // the error scales from the reference on absolute values: Σ|x||W_τ|, Σ|dy||W_τ|
        // (|W_τ| ≤ Σ_k |w_τk| |Φ_k|), Σ_τ |w_τk| Σ|x||dy| and Σ ⟨|Φ_k|, |X_τ|ᵀ|dY_τ|⟩
        auto absv = [](std::vector<float> v) {
          for (auto& x : v) x = std::fabs(x);
          return v;
        };
        const auto aphi = absv(phi), aw = absv(w), aX = absv(X), adY = absv(dY);
        const std::vector<float> zb(s.bias_size(), 0.f);
        std::vector<float> Sx((size_t)N * s.out), Sdy(X.size()), Sphi(s.weight_size()),
            Sphib(s.bias_size()), Sw(w.size(), 0.f);
        comp_forward_ref(s, off, aX.data(), aphi.data(), zb.data(), aw.data(), Sx.data(), false);
        {
          LayerGrads ga{Sdy.data(), false, Sphi.data(), Sphib.data(), false, Sw.data()};
          comp_backward_ref(s, off, aX.data(), adY.data(), aphi.data(), zb.data(), aw.data(), ga);
        }
        // bf16 rounds each operand by at most 2^-9 relative: a product by 2^-8 (+ its square)
        const double rel = 2 * std::ldexp(1.0, -8);
        auto within = [&](const std::vector<float>& got, const std::vector<float>& ref,
                          const std::vector<float>& scale) {
          int bad = 0;
          for (size_t e = 0; e < got.size(); ++e)
            bad += std::fabs((double)got[e] - ref[e]) >
                   rel * scale[e] + 1e-5 * (1 + std::fabs(ref[e]));
          return bad;
        };
        std::vector<float> Yb((size_t)N * s.out), Yf(Yb.size()), Yr(Yb.size());
        lb.forward(off, X.data(), phi.data(), phib.data(), Yb.data(), false);
        lf.forward(off, X.data(), phi.data(), phib.data(), Yf.data(), false);
        comp_forward_ref(s, off, X.data(), phi.data(), phib.data(), w.data(), Yr.data(), false);
        CHECK(within(Yb, Yr, Sx) == 0);
        CHECK(Yb != Yf);  // the bf16 path really ran
        // forward_pair: the same bits as two forwards
        std::vector<float> P1(Yb.size()), P2(Yb.size()), Yrelu(Yb.size());
        lb.forward_pair(off, X.data(), P1.data(), off, X.data(), P2.data(), phi.data(), phib.data(),
                        true);
        lb.forward(off, X.data(), phi.data(), phib.data(), Yrelu.data(), true);
        CHECK(P1 == Yrelu);
        CHECK(P2 == Yrelu);
        // backward: dX masked where X ≤ 0; every gradient within its bound of the reference
        std::vector<float> dXb(X.size()), dXf(X.size()), dXr(X.size());
        std::vector<float> dphib_(s.weight_size()), dbb(s.bias_size()), dwb(w.size(), 0.f);
        auto dphif = dphib_, dbf = dbb, dwf = dwb, dphir = dphib_, dbr = dbb, dwr = dwb;
        LayerGrads gb{dXb.data(), true, dphib_.data(), dbb.data(), false, dwb.data()};
        LayerGrads gf{dXf.data(), true, dphif.data(), dbf.data(), false, dwf.data()};
        LayerGrads gr{dXr.data(), true, dphir.data(), dbr.data(), false, dwr.data()};
        lb.backward(off, X.data(), dY.data(), phi.data(), phib.data(), w.data(), gb);
        lf.backward(off, X.data(), dY.data(), phi.data(), phib.data(), w.data(), gf);
        comp_backward_ref(s, off, X.data(), dY.data(), phi.data(), phib.data(), w.data(), gr);
        CHECK(within(dXb, dXr, Sdy) == 0);
        CHECK(dXb != dXf);
        CHECK(dbb == dbf);  // bias grads are column sums of the fp32 dY
        CHECK(within(dphib_, dphir, Sphi) == 0);
        if (kind == LayerKind::compositional) CHECK(within(dwb, dwr, Sw) == 0);
        if (even && bf16_native()) {
          CHECK(dphib_ != dphif);  // summed from bf16 pairs
        } else {
          CHECK(dphib_ == dphif);
          CHECK(dwb == dwf);
        }
        // the input grad of a column range (a critic's action columns) equals the full one's
        std::vector<float> dXc((size_t)N * 6);
        LayerGrads gc;
        gc.dX = dXc.data();
        gc.dx_col0 = s.in - 6;
        std::vector<float> dXu(X.size());
        LayerGrads gu;
        gu.dX = dXu.data();
        lb.backward(off, X.data(), dY.data(), phi.data(), phib.data(), w.data(), gc);
        lb.backward(off, X.data(), dY.data(), phi.data(), phib.data(), w.data(), gu);
        int diff = 0;
        for (int rr = 0; rr < N; ++rr)
          for (int j = 0; j < 6; ++j)
            diff += dXc[(size_t)rr * 6 + j] != dXu[(size_t)rr * s.in + s.in - 6 + j];
        CHECK(diff == 0);
      }
}

TEST_CASE("comp layer: finite differences of dX, dPhi, db, dw") {
  gemm_setup();
  util::Rng r = util::Rng::stream(3, "test_layer_fd");
  const int T = (int)kOffsets.size() - 1, N = kOffsets.back(), K = 3;
  CompLinearShape s{7, 5, K, T, LayerKind::compositional};
  CompLinear layer(s, true, N);
  auto phi = randn(r, s.weight_size()), phib = randn(r, s.bias_size()), w = randn(r, (size_t)T * K);
  auto X = randn(r, (size_t)N * s.in), G = randn(r, (size_t)N * s.out);
  std::vector<float> Y((size_t)N * s.out);
  // L = Σ G ⊙ Y (linear: central differences are exact up to rounding)
  auto loss = [&]() {
    layer.compose(phi.data(), phib.data(), w.data());
    layer.forward(kOffsets.data(), X.data(), phi.data(), phib.data(), Y.data(), false);
    return dot(Y.data(), G);
  };
  loss();
  std::vector<float> dX(X.size()), dphi(phi.size()), dphib(phib.size()), dw(w.size(), 0.f);
  layer.backward(kOffsets.data(), X.data(), G.data(), phi.data(), phib.data(), w.data(),
                 LayerGrads{dX.data(), false, dphi.data(), dphib.data(), false, dw.data()});
  auto check = [&](std::vector<float>& p, const std::vector<float>& grad, const char* what) {
    for (size_t i = 0; i < p.size(); ++i) {
      const float keep = p[i], h = 1e-2f;
      p[i] = keep + h;
      const double lp = loss();
      p[i] = keep - h;
      const double lm = loss();
      p[i] = keep;
      const double fd = (lp - lm) / (2.0 * h);
      CAPTURE(what);
      CAPTURE(i);
      CHECK(grad[i] == doctest::Approx(fd).epsilon(2e-3).scale(1.0));
    }
  };
  check(X, dX, "dX");
  check(phi, dphi, "dphi");
  check(phib, dphib, "db");
  check(w, dw, "dw");
  // rows of empty tasks contribute nothing: their dw is exactly 0
  for (int k = 0; k < K; ++k) CHECK(dw[1 * K + k] == 0.f);
}

TEST_CASE("mlp: finite differences for compositional, shared and mixed stacks") {
  gemm_setup();
  util::Rng r = util::Rng::stream(4, "test_mlp_fd");
  using LK = LayerKind;
  const std::vector<std::vector<LK>> variants = {
      {LK::compositional, LK::compositional, LK::compositional},
      {LK::shared, LK::shared, LK::shared},
      {LK::shared, LK::shared, LK::per_task},  // MH-SAC
      {LK::shared, LK::compositional, LK::compositional}};
  const int N = kOffsets.back();
  for (size_t vi = 0; vi < variants.size(); ++vi) {
    CAPTURE(vi);
    Mlp net(small_config(variants[vi], 2));
    init_random(net, r);
    const int T = net.config().T, K = net.config().K;
    auto w = randn(r, (size_t)T * K, 0.8);
    for (auto& x : w) x += 0.5f;
    auto x = randn(r, (size_t)N * 5), G = randn(r, (size_t)N * 3);
    auto loss = [&]() {
      net.compose(w.data());
      net.forward(kOffsets.data(), x.data());
      return dot(net.output(), G);
    };
    loss();
    std::vector<float> dx(x.size()), dw(w.size(), 0.f);
    MlpGrads g;
    g.dx = dx.data();
    g.dw = net.uses_w() ? dw.data() : nullptr;
    net.backward(kOffsets.data(), x.data(), G.data(), w.data(), g);
    std::vector<float> grads(net.grads(), net.grads() + net.num_params());
    const float h = 1e-3f;
    auto fd_at = [&](float* p) {
      const float keep = *p;
      *p = keep + h;
      const double lp = loss();
      *p = keep - h;
      const double lm = loss();
      *p = keep;
      return (lp - lm) / (2.0 * h);
    };
    for (size_t i = 0; i < x.size(); i += 2)
      CHECK(dx[i] == doctest::Approx(fd_at(&x[i])).epsilon(1e-2).scale(1.0));
    for (size_t i = 0; i < net.num_params(); i += 7)
      CHECK(grads[i] == doctest::Approx(fd_at(net.params() + i)).epsilon(1e-2).scale(1.0));
    if (net.uses_w())
      for (size_t i = 0; i < w.size(); ++i)
        CHECK(dw[i] == doctest::Approx(fd_at(&w[i])).epsilon(1e-2).scale(1.0));
    // accumulate adds to the previous gradient
    g.accumulate = true;
    g.dw = nullptr;
    net.backward(kOffsets.data(), x.data(), G.data(), w.data(), g);
    for (size_t i = 0; i < net.num_params(); i += 5)
      CHECK(net.grads()[i] == doctest::Approx(2.0 * grads[i]).epsilon(1e-5));
  }
}

TEST_CASE("mlp: forward equals the reference stack") {
  util::Rng r = util::Rng::stream(5, "test_mlp_ref");
  Mlp net(small_config({LayerKind::compositional, LayerKind::shared, LayerKind::per_task}, 3));
  init_random(net, r);
  auto w = randn(r, (size_t)net.config().T * 3);
  auto x = randn(r, (size_t)kOffsets.back() * 5);
  net.compose(w.data());
  net.forward(kOffsets.data(), x.data());
  std::vector<std::vector<float>> ys;
  mlp_forward_ref(net, kOffsets.data(), x.data(), w.data(), ys);
  for (int l = 0; l < net.num_layers(); ++l)
    CHECK(max_rel(net.activation(l), ys[l].data(), ys[l].size()) < 1e-5);
}

TEST_CASE("mlp: forward_pair equals two forwards, and keep_rows gathers from its second batch") {
  util::Rng r = util::Rng::stream(9, "test_mlp_pair");
  for (LayerKind kind : {LayerKind::compositional, LayerKind::shared, LayerKind::per_task}) {
    CAPTURE((int)kind);
    MlpConfig c = small_config({kind, kind, LayerKind::compositional}, 3);
    c.second_batch = true;
    Mlp net(c);
    init_random(net, r);
    const int T = c.T, N = kOffsets.back();
    const std::vector<int> off2 = {0, 1, 4, 4, 9, 12};  // another grouping, task 2 empty
    const int N2 = off2.back();
    auto w = randn(r, (size_t)T * 3);
    auto x1 = randn(r, (size_t)N * 5), x2 = randn(r, (size_t)N2 * 5);
    net.compose(w.data());
    net.forward(kOffsets.data(), x1.data());
    std::vector<float> y1(net.output(), net.output() + (size_t)N * 3);
    net.forward(off2.data(), x2.data());
    std::vector<float> y2(net.output(), net.output() + (size_t)N2 * 3);
    std::vector<float> a2(net.activation(1), net.activation(1) + (size_t)N2 * 7);
    net.forward_pair(kOffsets.data(), x1.data(), off2.data(), x2.data());
    CHECK(std::equal(y1.begin(), y1.end(), net.output()));
    CHECK(std::equal(y2.begin(), y2.end(), net.output2()));
    // rows 0 and 5 of the second batch, gathered into the first batch's places 0 and 2
    const std::vector<int> rows = {0, -1, 5};
    net.keep_rows(rows.data(), 3, true);
    for (int j = 0; j < 7; ++j) {
      CHECK(net.activation(1)[j] == a2[j]);
      CHECK(net.activation(1)[2 * 7 + j] == a2[5 * 7 + j]);
    }
  }
}

TEST_CASE("mlp: keep_rows gathers rows (with padding places) for a backward of the subset") {
  util::Rng r = util::Rng::stream(8, "test_mlp_keep_rows");
  Mlp net(small_config({LayerKind::compositional, LayerKind::shared, LayerKind::compositional}, 3));
  init_random(net, r);
  const int T = net.config().T, N = kOffsets.back();
  auto w = randn(r, (size_t)T * 3);
  auto x = randn(r, (size_t)N * 5), dy = randn(r, (size_t)N * 3);
  net.compose(w.data());
  // the full batch's input grad
  net.forward(kOffsets.data(), x.data());
  std::vector<float> dx_full((size_t)N * 5);
  MlpGrads g;
  g.params = false;
  g.dx = dx_full.data();
  net.backward(kOffsets.data(), x.data(), dy.data(), w.data(), g);
  // rows 1 and 2 of task 0, then a padding place, rows 4 and 9 of task 2, another padding place,
  // row 10 of task 3
  const std::vector<int> rows = {1, 2, -1, 4, 9, -1, 10};
  const std::vector<int> off = {0, 3, 3, 6, 7, 7};
  const int n = (int)rows.size();
  net.forward(kOffsets.data(), x.data());
  net.keep_rows(rows.data(), n);
  std::vector<float> xs((size_t)n * 5, 0.f), dys((size_t)n * 3, 0.f), dxs((size_t)n * 5);
  for (int j = 0; j < n; ++j)
    if (rows[j] >= 0) {
      std::copy_n(&x[(size_t)rows[j] * 5], 5, &xs[(size_t)j * 5]);
      std::copy_n(&dy[(size_t)rows[j] * 3], 3, &dys[(size_t)j * 3]);
    }
  g.dx = dxs.data();
  net.backward(off.data(), xs.data(), dys.data(), w.data(), g);
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 5; ++c)
      if (rows[j] >= 0)
        CHECK(dxs[(size_t)j * 5 + c] == dx_full[(size_t)rows[j] * 5 + c]);
      else
        CHECK(dxs[(size_t)j * 5 + c] == 0.f);  // a zero output grad gives exact zeros
}

TEST_CASE("mlp: a forward-only net computes the same forward without gradient buffers") {
  util::Rng r = util::Rng::stream(6, "test_mlp_fwd_only");
  MlpConfig c = small_config({LayerKind::compositional, LayerKind::shared, LayerKind::per_task}, 3);
  Mlp net(c);
  init_random(net, r);
  c.forward_only = true;
  Mlp fwd(c);
  std::memcpy(fwd.params(), net.params(), sizeof(float) * net.num_params());
  auto w = randn(r, (size_t)c.T * 3);
  auto x = randn(r, (size_t)kOffsets.back() * 5);
  net.compose(w.data());
  fwd.compose(w.data());
  net.forward(kOffsets.data(), x.data());
  fwd.forward(kOffsets.data(), x.data());
  const size_t n = (size_t)kOffsets.back() * c.dims.back();
  CHECK(std::memcmp(net.output(), fwd.output(), n * sizeof(float)) == 0);
  // no gradient buffers (a backward would be an internal check failure)
  CHECK(fwd.grads() == nullptr);
  CHECK(net.grads() != nullptr);
}

TEST_CASE("identical init: W_tau = (sum_k w_tau,k) Phi_0 for every task") {
  util::Rng r = util::Rng::stream(6, "test_identical");
  Mlp net(small_config(
      {LayerKind::compositional, LayerKind::compositional, LayerKind::compositional}, 4));
  std::vector<InitSpec> ws = {{InitKind::xavier_uniform, 1.f},
                              {InitKind::uniform_fan_in, 0},
                              {InitKind::truncnormal_fan_in, 0.3f}};
  std::vector<InitSpec> bs = {
      {InitKind::uniform, 0.1f}, {InitKind::uniform, 0.1f}, {InitKind::zeros, 0}};
  net.init(r, ws, bs, true);
  const int T = net.config().T, K = 4;
  auto w = randn(r, (size_t)T * K);
  net.compose(w.data());
  // the composed layer weights are visible through a forward on unit inputs: compare directly
  for (int l = 0; l < net.num_layers(); ++l) {
    const auto& s = net.layer_shape(l);
    const size_t E = (size_t)s.in * s.out;
    for (int k = 1; k < K; ++k) {
      CHECK(std::memcmp(net.layer_phi(l), net.layer_phi(l) + k * E, E * sizeof(float)) == 0);
      CHECK(std::memcmp(net.layer_phib(l), net.layer_phib(l) + k * s.out, s.out * sizeof(float)) ==
            0);
    }
    CompLinear layer(s);
    layer.compose(net.layer_phi(l), net.layer_phib(l), w.data());
    for (int t = 0; t < T; ++t) {
      double st = 0;
      for (int k = 0; k < K; ++k) st += w[(size_t)t * K + k];
      const float* Wt = layer.task_weight(net.layer_phi(l), t);
      for (size_t e = 0; e < E; ++e)
        REQUIRE(Wt[e] == doctest::Approx(st * net.layer_phi(l)[e]).epsilon(1e-5).scale(1e-6));
    }
  }
  // without identical init the sets differ
  net.init(r, ws, bs, false);
  CHECK(std::memcmp(net.layer_phi(1), net.layer_phi(1) + 42, 42 * sizeof(float)) != 0);
}

TEST_CASE("K = 1 equals a plain dense MLP with the same weights") {
  gemm_setup();
  util::Rng r = util::Rng::stream(7, "test_k1");
  const std::vector<int> dims = {5, 6, 7, 3};
  Mlp shared(small_config({LayerKind::shared, LayerKind::shared, LayerKind::shared}, 1));
  Mlp comp(small_config(
      {LayerKind::compositional, LayerKind::compositional, LayerKind::compositional}, 1));
  init_random(shared, r);
  std::memcpy(comp.params(), shared.params(), shared.num_params() * sizeof(float));
  const int T = shared.config().T, N = kOffsets.back();
  std::vector<float> w(T, 1.f);
  auto x = randn(r, (size_t)N * 5);
  shared.forward(kOffsets.data(), x.data());
  comp.compose(w.data());
  comp.forward(kOffsets.data(), x.data());
  // the plain MLP: h = relu(x W + b) with the reference GEMM
  std::vector<float> h = x, y;
  for (int l = 0; l < 3; ++l) {
    y.assign((size_t)N * dims[l + 1], 0.f);
    for (int i = 0; i < N; ++i)
      std::memcpy(&y[(size_t)i * dims[l + 1]], shared.layer_phib(l), dims[l + 1] * sizeof(float));
    sgemm_ref(false, false, N, dims[l + 1], dims[l], 1.f, h.data(), dims[l], shared.layer_phi(l),
              dims[l + 1], 1.f, y.data(), dims[l + 1]);
    if (l < 2)
      for (auto& v : y) v = std::max(v, 0.f);
    h = y;
  }
  CHECK(max_rel(shared.output(), h.data(), h.size()) < 1e-5);
  CHECK(max_rel(comp.output(), h.data(), h.size()) < 1e-5);
}

TEST_CASE("one-hot w with K = T equals T independent nets (and the per_task kind)") {
  gemm_setup();
  util::Rng r = util::Rng::stream(8, "test_onehot");
  using LK = LayerKind;
  const int T = (int)kOffsets.size() - 1, N = kOffsets.back();
  Mlp comp(small_config({LK::compositional, LK::compositional, LK::compositional}, T));
  Mlp pert(small_config({LK::per_task, LK::per_task, LK::per_task}, T));
  init_random(comp, r);
  std::memcpy(pert.params(), comp.params(), comp.num_params() * sizeof(float));
  std::vector<float> w((size_t)T * T, 0.f);
  for (int t = 0; t < T; ++t) w[(size_t)t * T + t] = 1.f;
  auto x = randn(r, (size_t)N * 5), G = randn(r, (size_t)N * 3);
  comp.compose(w.data());
  comp.forward(kOffsets.data(), x.data());
  pert.forward(kOffsets.data(), x.data());
  std::vector<float> dxc(x.size()), dxp(x.size()), dw(w.size(), 0.f);
  MlpGrads gc;
  gc.dx = dxc.data();
  gc.dw = dw.data();
  comp.backward(kOffsets.data(), x.data(), G.data(), w.data(), gc);
  MlpGrads gp;
  gp.dx = dxp.data();
  pert.backward(kOffsets.data(), x.data(), G.data(), nullptr, gp);
  CHECK(max_rel(comp.output(), pert.output(), (size_t)N * 3) < 1e-6);
  CHECK(max_rel(dxc.data(), dxp.data(), dxc.size()) < 1e-6);
  CHECK(max_rel(comp.grads(), pert.grads(), comp.num_params()) < 1e-6);
  // each task's rows through an independent single-task net with that task's sets
  for (int t = 0; t < T; ++t) {
    const int rows = kOffsets[t + 1] - kOffsets[t];
    if (rows == 0) continue;
    MlpConfig c = small_config({LK::shared, LK::shared, LK::shared}, 1);
    c.T = 1;
    Mlp single(c);
    for (int l = 0; l < 3; ++l) {
      const auto& s = comp.layer_shape(l);
      std::memcpy(single.layer_phi(l), comp.layer_phi(l) + (size_t)t * s.in * s.out,
                  (size_t)s.in * s.out * sizeof(float));
      std::memcpy(single.layer_phib(l), comp.layer_phib(l) + (size_t)t * s.out,
                  s.out * sizeof(float));
    }
    const int off1[2] = {0, rows};
    single.forward(off1, x.data() + (size_t)kOffsets[t] * 5);
    CHECK(max_rel(single.output(), pert.output() + (size_t)kOffsets[t] * 3, (size_t)rows * 3) <
          1e-6);
    std::vector<float> dxs((size_t)rows * 5);
    MlpGrads gs;
    gs.dx = dxs.data();
    single.backward(off1, x.data() + (size_t)kOffsets[t] * 5, G.data() + (size_t)kOffsets[t] * 3,
                    nullptr, gs);
    CHECK(max_rel(dxs.data(), dxp.data() + (size_t)kOffsets[t] * 5, dxs.size()) < 1e-6);
    const auto& s0 = comp.layer_shape(0);
    CHECK(max_rel(single.grads(), pert.grads() + (size_t)t * s0.in * s0.out,
                  (size_t)s0.in * s0.out) < 1e-6);
  }
}

TEST_CASE("1 vs 2 OpenMP threads give bit-identical results") {
  gemm_setup();
  using LK = LayerKind;
  // big enough for several mixing chunks and row tiles: T = 10, hidden widths with full and
  // partial column panels and register-block composes
  std::vector<int> offs = {0};
  for (int t = 0; t < 10; ++t) offs.push_back(offs.back() + 60 + 17 * (t % 4) - (t == 3 ? 60 : 0));
  const int N = offs.back();
  for (LK kind : {LK::compositional, LK::shared})
    for (bool bf16 : {false, true}) {
      CAPTURE(bf16);
      MlpConfig c;
      c.dims = {39, 96, 80, 96, 8};
      c.bf16 = bf16;
      c.kinds.assign(4, kind);
      c.K = 5;
      c.T = 10;
      c.max_rows = N;
      std::vector<std::vector<float>> results[2];
      for (int th = 1; th <= 2; ++th) {
        omp_set_num_threads(th);
        util::Rng r = util::Rng::stream(9, "test_threads");
        Mlp net(c);
        std::vector<InitSpec> ws(4, {InitKind::uniform_fan_in, 0}),
            bs(4, {InitKind::uniform, 0.1f});
        net.init(r, ws, bs, false);
        auto w = randn(r, 50), x = randn(r, (size_t)N * 39), G = randn(r, (size_t)N * 8);
        std::vector<float> dx(x.size()), dw(w.size(), 0.f);
        net.compose(w.data());
        net.forward(offs.data(), x.data());
        MlpGrads g;
        g.dx = dx.data();
        g.dw = net.uses_w() ? dw.data() : nullptr;
        net.backward(offs.data(), x.data(), G.data(), w.data(), g);
        Adam adam(net.num_params(), AdamConfig{});
        adam.step(net.params(), net.grads());
        auto& res = results[th - 1];
        res.emplace_back(net.output(), net.output() + (size_t)N * 8);
        res.push_back(dx);
        res.push_back(dw);
        res.emplace_back(net.grads(), net.grads() + net.num_params());
        res.emplace_back(net.params(), net.params() + net.num_params());
      }
      omp_set_num_threads(2);
      for (size_t i = 0; i < results[0].size(); ++i) {
        CAPTURE(i);
        REQUIRE(results[0][i].size() == results[1][i].size());
        CHECK(std::memcmp(results[0][i].data(), results[1][i].data(), results[0][i].size() * 4) ==
              0);
      }
    }
}

TEST_CASE("compose, forward, backward and Adam do not allocate") {
  gemm_setup();
  using LK = LayerKind;
  // a critic on the update batch (128 rows per task) and an actor on the acting batch (1 per task)
  for (int net_i = 0; net_i < 2; ++net_i)
    for (LK kind : {LK::compositional, LK::shared, LK::per_task}) {
      std::vector<int> offs = {0};
      for (int t = 0; t < 10; ++t) offs.push_back(offs.back() + (net_i == 0 ? 128 : 1));
      const int in = net_i == 0 ? 43 : 39, out = net_i == 0 ? 1 : 8;
      MlpConfig c;
      c.dims = {in, 400, 400, 400, out};
      c.kinds.assign(4, kind);
      c.K = 5;
      c.T = 10;
      c.max_rows = offs.back();
      Mlp net(c);
      util::Rng r = util::Rng::stream(13, "test_alloc");
      // a cheap deterministic pattern (millions of parameters)
      for (size_t i = 0; i < net.num_params(); ++i)
        net.params()[i] = 0.01f * (float)(i % 17) - 0.08f;
      auto w = randn(r, 50), x = randn(r, (size_t)offs.back() * in);
      auto dy = randn(r, (size_t)offs.back() * out);
      std::vector<float> dx(x.size()), dw(w.size());
      Adam adam(net.num_params(), AdamConfig{});
      MlpGrads g;
      g.dx = dx.data();
      g.dw = net.uses_w() ? dw.data() : nullptr;
      auto run = [&] {
        net.compose(w.data());
        net.forward(offs.data(), x.data());
        net.backward(offs.data(), x.data(), dy.data(), w.data(), g);
        adam.step(net.params(), net.grads());
      };
      run();  // warm-up: thread pools and BLAS buffers start here
      g_allocs = 0;
      g_count_allocs = true;
      run();
      g_count_allocs = false;
      CAPTURE((int)kind);
      CHECK(g_allocs.load() == 0);
    }
}

TEST_CASE("tanh-Gaussian: log-prob formula, mode, and finite differences of the backward") {
  util::Rng r = util::Rng::stream(10, "test_tanh_gauss");
  const int N = 6, A = 4;
  for (int tl = 0; tl < 2; ++tl) {
    TanhGaussianConfig c;
    c.A = A;
    c.tanh_log_std = tl == 1;
    auto head = randn(r, (size_t)N * 2 * A), eps = randn(r, (size_t)N * A);
    // raw log-stds on both sides of the clip range, and the rest inside it
    head[A + 0] = -12.f;
    head[A + 1] = 3.f;
    std::vector<float> a((size_t)N * A), logp(N);
    tanh_gaussian_sample(c, N, head.data(), eps.data(), a.data(), logp.data());
    // log-prob against the textbook form for row 2
    {
      double lp = 0;
      for (int i = 0; i < A; ++i) {
        const double raw = head[2 * 2 * A + A + i];
        const double ls = tl ? -10 + 6 * (std::tanh(raw) + 1) : std::min(2.0, std::max(-10.0, raw));
        const double mu = head[2 * 2 * A + i], e = eps[2 * A + i], sd = std::exp(ls);
        const double u = mu + sd * e, au = std::tanh(u);
        lp += -0.5 * ((u - mu) / sd) * ((u - mu) / sd) - ls - 0.5 * std::log(2 * M_PI) -
              std::log(1 - au * au);
        CHECK(a[2 * A + i] == doctest::Approx(au).epsilon(1e-6));
      }
      CHECK(logp[2] == doctest::Approx(lp).epsilon(1e-5));
    }
    // large |u|: the stable form stays finite where log(1 - a²) in float would be -inf
    {
      std::vector<float> h2 = {20.f, -20.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f}, e2(4, 0.f), a2(4), l2(1);
      tanh_gaussian_sample(c, 1, h2.data(), e2.data(), a2.data(), l2.data());
      CHECK(std::isfinite(l2[0]));
      CHECK(l2[0] > 70.f);  // -log(1 - tanh²20) ≈ 38.6 each
    }
    std::vector<float> mode((size_t)N * A);
    tanh_gaussian_mode(c, N, head.data(), mode.data());
    CHECK(mode[5] == doctest::Approx(std::tanh(head[2 * A + 1])));
    // L = Σ ga ⊙ a + Σ gl ⊙ logp
    auto ga = randn(r, (size_t)N * A), gl = randn(r, N);
    auto loss = [&]() {
      tanh_gaussian_sample(c, N, head.data(), eps.data(), a.data(), logp.data());
      double s = 0;
      for (size_t i = 0; i < a.size(); ++i) s += (double)ga[i] * a[i];
      for (int i = 0; i < N; ++i) s += (double)gl[i] * logp[i];
      return s;
    };
    std::vector<float> dhead(head.size());
    tanh_gaussian_backward(c, N, head.data(), eps.data(), ga.data(), gl.data(), dhead.data());
    for (size_t i = 0; i < head.size(); ++i) {
      const float keep = head[i], h = 1e-3f;
      head[i] = keep + h;
      const double lp = loss();
      head[i] = keep - h;
      const double lm = loss();
      head[i] = keep;
      CAPTURE(tl);
      CAPTURE(i);
      CHECK(dhead[i] == doctest::Approx((lp - lm) / (2 * h)).epsilon(1e-2).scale(1.0));
    }
    if (!c.tanh_log_std) {
      CHECK(dhead[A + 0] == 0.f);  // clipped below
      CHECK(dhead[A + 1] == 0.f);  // clipped above
    }
    // null grads mean zero
    tanh_gaussian_backward(c, N, head.data(), eps.data(), nullptr, nullptr, dhead.data());
    for (float d : dhead) CHECK(d == 0.f);
  }
}

TEST_CASE("adam: hand-computed steps and agreement with the reference, both epsilon forms") {
  // step 1 with g: m = 0.1 g, v = 0.001 g², m̂ = g, v̂ = g² → θ -= lr g / (|g| + ε)
  AdamConfig c;
  c.lr = 0.1f;
  Adam adam(2, c);
  std::vector<float> p = {1.f, -2.f}, g = {0.5f, -4.f};
  adam.step(p.data(), g.data());
  CHECK(p[0] == doctest::Approx(1.0 - 0.1 * 0.5 / (0.5 + 1e-8)));
  CHECK(p[1] == doctest::Approx(-2.0 + 0.1 * 4 / (4 + 1e-8)));
  CHECK(adam.m[0] == doctest::Approx(0.05));
  CHECK(adam.v[1] == doctest::Approx(0.016));
  CHECK(adam.t == 1);
  // step 2 with g' = 1: m = 0.045 + 0.1, v = 0.00025·0.999 + 0.001; m̂ = m/0.19, v̂ = v/0.001999
  g = {1.f, 1.f};
  const double m2 = 0.9 * 0.05 + 0.1, v2 = 0.999 * 0.00025 + 0.001;
  const double expect = p[0] - 0.1 * (m2 / 0.19) / (std::sqrt(v2 / (1 - 0.999 * 0.999)) + 1e-8);
  adam.step(p.data(), g.data());
  CHECK(p[0] == doctest::Approx(expect).epsilon(1e-6));
  // TF form: step 1 with a tiny gradient differs by the epsilon placement
  for (int tf = 0; tf < 2; ++tf) {
    AdamConfig ct;
    ct.tf_eps = tf == 1;
    ct.eps = tf ? 1e-7f : 1e-8f;
    util::Rng r = util::Rng::stream(11, "test_adam");
    const size_t n = 40000;
    auto p1 = randn(r, n), p2 = p1;
    std::vector<float> m(n, 0.f), v(n, 0.f);
    Adam a(n, ct);
    for (int s = 1; s <= 5; ++s) {
      auto gg = randn(r, n, 1e-3);
      a.step(p1.data(), gg.data());
      adam_step_ref(ct, n, s, p2.data(), gg.data(), m.data(), v.data());
    }
    CHECK(max_rel(p1.data(), p2.data(), n) < 1e-6);
    CHECK(max_rel(a.v.data(), v.data(), n) < 1e-5);
  }
  {
    AdamConfig ct;
    ct.tf_eps = true;
    ct.eps = 1e-7f;
    ct.lr = 1.f;
    Adam a(1, ct);
    float q = 0.f, gq = 1e-7f;
    a.step(&q, &gq);
    // lr_t = √0.001/0.1, m = 1e-8, √v = √0.001·1e-7
    const double lr_t = std::sqrt(0.001) / 0.1,
                 expect_tf = -lr_t * 1e-8 / (std::sqrt(0.001) * 1e-7 + 1e-7);
    CHECK(q == doctest::Approx(expect_tf).epsilon(1e-5));
  }
  CHECK_THROWS_AS(Adam(3, AdamConfig{-1.f}), util::Error);
}

TEST_CASE("initialisers: ranges, spread, determinism") {
  util::Rng r = util::Rng::stream(12, "test_init");
  const int in = 400, out = 300;
  std::vector<float> W((size_t)in * out);
  init_xavier_uniform(r, W.data(), in, out);
  const float xb = std::sqrt(6.f / (in + out));
  double s2 = 0;
  for (float x : W) {
    REQUIRE(std::fabs(x) <= xb);
    s2 += x * x;
  }
  CHECK(std::sqrt(s2 / W.size()) == doctest::Approx(xb / std::sqrt(3.0)).epsilon(0.02));
  init_matrix(r, {InitKind::truncnormal_fan_in, 0.3f}, W.data(), in, out);
  s2 = 0;
  const double sd = 0.3 / std::sqrt(400.0);
  for (float x : W) {
    REQUIRE(std::fabs(x) <= 2.0 * sd / 0.8796 + 1e-6);
    s2 += x * x;
  }
  CHECK(std::sqrt(s2 / W.size()) == doctest::Approx(sd).epsilon(0.02));
  init_matrix(r, {InitKind::uniform, 0.003f}, W.data(), in, out);
  for (float x : W) REQUIRE(std::fabs(x) <= 0.003f);
  // same stream, same numbers
  util::Rng a = util::Rng::stream(5, "x"), b = util::Rng::stream(5, "x");
  std::vector<float> u1(100), u2(100);
  init_uniform(a, u1.data(), 100, 1.f);
  init_uniform(b, u2.data(), 100, 1.f);
  CHECK(u1 == u2);
}

TEST_CASE("bad shapes are rejected with util::Error") {
  MlpConfig c = small_config({LayerKind::shared, LayerKind::shared}, 1);
  CHECK_THROWS_AS(Mlp{c}, util::Error);  // 3 layers, 2 kinds
  CHECK_THROWS_AS(CompLinear(CompLinearShape{4, 4, 2, 3, LayerKind::shared}), util::Error);
  CHECK_THROWS_AS(CompLinear(CompLinearShape{4, 4, 2, 3, LayerKind::per_task}), util::Error);
  CHECK_THROWS_AS(CompLinear(CompLinearShape{4, 4, 2, 300, LayerKind::compositional}), util::Error);
  // a compositional layer's dX needs the rows it was built for
  {
    const int T = (int)kOffsets.size() - 1, N = kOffsets.back();
    // (wide enough to take the transposed route; a narrow layer needs no row workspace)
    CompLinearShape s{4, 17, 2, T, LayerKind::compositional};
    CompLinear layer(s, true, N - 1);
    std::vector<float> phi(s.weight_size(), 0.1f), phib(s.bias_size(), 0.f), w((size_t)T * 2, 1.f);
    std::vector<float> X((size_t)N * 4, 1.f), dY((size_t)N * 17, 1.f), dX((size_t)N * 4);
    layer.compose(phi.data(), phib.data(), w.data());
    LayerGrads g;
    g.dX = dX.data();
    CHECK_THROWS_AS(
        layer.backward(kOffsets.data(), X.data(), dY.data(), phi.data(), phib.data(), w.data(), g),
        util::Error);
  }
  c = small_config({LayerKind::shared, LayerKind::shared, LayerKind::shared}, 1);
  c.max_rows = 0;
  CHECK_THROWS_AS(Mlp{c}, util::Error);
}

TEST_CASE("bench kernels (run explicitly)" * doctest::skip()) {
  // the layers (own tile kernels), then bare sgemm on each library backend
  std::printf("== layers, tile kernels %s, %d OpenMP threads\n", tile_gemm_isa(),
              omp_get_max_threads());
  print_kernel_results(bench_kernels());
  for (GemmBackend be : {GemmBackend::openblas, GemmBackend::eigen}) {
    gemm_set_backend(be);
    std::printf("== sgemm on %s\n", gemm_backend_name());
    print_kernel_results(bench_gemm_shapes());
    std::printf("sgemm probe: %.1f GFLOP/s\n", sgemm_probe_gflops());
  }
}

TEST_CASE("mlp planned_bytes: exactly what a net of every layer kind allocates") {
  // shared, compositional (narrow and wide heads), per_task; with and without a backward, the
  // second batch, and bf16 (hidden 64: its hidden layers qualify)
  const nn::LayerKind S = nn::LayerKind::shared, C = nn::LayerKind::compositional,
                      P = nn::LayerKind::per_task;
  for (int variant = 0; variant < 8; ++variant) {
    nn::MlpConfig m;
    m.dims = {13, 64, 64, variant % 2 ? 20 : 1};
    m.kinds = variant < 2   ? std::vector<nn::LayerKind>{C, C, C}
              : variant < 4 ? std::vector<nn::LayerKind>{S, S, P}
              : variant < 6 ? std::vector<nn::LayerKind>{S, C, S}
                            : std::vector<nn::LayerKind>{C, P, C};
    m.K = 3;
    m.T = 4;
    m.max_rows = 4 * 6;
    m.forward_only = variant == 2 || variant == 7;
    m.second_batch = variant % 3 == 0;
    for (bool bf16 : {false, true}) {
      m.bf16 = bf16;
      CAPTURE(variant);
      CAPTURE(bf16);
      const size_t before = util::memory_charged();
      {
        nn::Mlp net(m);
        CHECK(util::memory_charged() - before == nn::Mlp::planned_bytes(m));
        CHECK(net.num_params() == nn::Mlp::planned_params(m));
      }
      CHECK(util::memory_charged() == before);
    }
  }
}
