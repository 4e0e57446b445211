// Tests of the learner options of the subspace study and of transfer: w normalised onto the unit
// circle (sac.w_normalize: the kernel against finite differences, through a compositional net,
// and an agent whose effective w stays on the circle), and frozen parameter sets
// (sac.frozen_sets: the frozen sets and the frozen layers stay bit-identical, the rest learns).
#include <doctest/doctest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "paco_test_util.h"
#include "alloc_counter.h"
#include "nn/mlp.h"
#include "paco/agent.h"
#include "paco/config.h"
#include "paco/w_normalize.h"
#include "sac/replay.h"
#include "util/error.h"
#include "util/rng.h"

namespace {

// the shared small agent (test/paco_test_util.h) with this suite's seed and batch stream
paco::Config small_config(const char* preset) { return test_util::small_paco_config(preset, 5); }
sac::Batch random_batch(const paco::Config& c, uint64_t seed) {
  return test_util::random_paco_batch(c, seed, "subspace-test-batch");
}
using test_util::flat;

// L(w) = sum_tk c_tk u_tk(w) with u = the normalised rows, in double (the FD side)
double weighted_unit_sum(int T, int K, const std::vector<double>& w, const std::vector<double>& c) {
  double L = 0;
  for (int t = 0; t < T; ++t) {
    double n = 0;
    for (int k = 0; k < K; ++k) n += w[t * K + k] * w[t * K + k];
    n = std::sqrt(n);
    for (int k = 0; k < K; ++k) L += c[t * K + k] * w[t * K + k] / n;
  }
  return L;
}

}  // namespace

TEST_CASE("normalize_w_rows: unit rows, the norms, and the backward against finite differences") {
  const int T = 4, K = 3;
  util::Rng r = util::Rng::stream(3, "w");
  std::vector<float> w(T * K), u(T * K), norm(T), g(T * K);
  std::vector<double> c(T * K);
  for (auto& x : w) x = (float)r.normal();
  w[0] = 3.f, w[1] = 4.f, w[2] = 0.f;  // row 0: norm 5 exactly
  for (auto& x : c) x = r.normal();
  paco::normalize_w_rows(T, K, w.data(), u.data(), norm.data());
  CHECK(norm[0] == 5.f);
  CHECK(u[0] == doctest::Approx(0.6));
  CHECK(u[1] == doctest::Approx(0.8));
  for (int t = 0; t < T; ++t) {
    double n = 0;
    for (int k = 0; k < K; ++k) n += (double)u[t * K + k] * u[t * K + k];
    CHECK(std::sqrt(n) == doctest::Approx(1.0).epsilon(1e-6));
  }
  // dL/du = c, through the backward: dL/dw
  for (int i = 0; i < T * K; ++i) g[i] = (float)c[i];
  paco::normalize_w_rows_backward(T, K, u.data(), norm.data(), g.data());
  std::vector<double> wd(w.begin(), w.end());
  for (int i = 0; i < T * K; ++i) {
    const double h = 1e-6;
    std::vector<double> p = wd, m = wd;
    p[i] += h;
    m[i] -= h;
    const double fd = (weighted_unit_sum(T, K, p, c) - weighted_unit_sum(T, K, m, c)) / (2 * h);
    CHECK(g[i] == doctest::Approx(fd).epsilon(1e-4).scale(1.0));
  }
  // the gradient has no radial part: scaling w does not change u
  for (int t = 0; t < T; ++t) {
    double along = 0;
    for (int k = 0; k < K; ++k) along += (double)g[t * K + k] * w[t * K + k];
    CHECK(std::abs(along) < 1e-5);
  }
  // a zero row divides by the floor, not by zero
  std::vector<float> z(K, 0.f), uz(K), nz(1);
  paco::normalize_w_rows(1, K, z.data(), uz.data(), nz.data());
  CHECK(nz[0] == paco::kMinWNorm);
  for (float x : uz) CHECK(x == 0.f);
}

TEST_CASE("normalised w through a compositional net: dL/dw by backward equals finite differences") {
  // a 2-task, K = 2 net 3 -> 5 -> 2; L = sum r . y(x; Phi, w / ||w||)
  const int T = 2, K = 2, N = 6;
  nn::MlpConfig mc;
  mc.dims = {3, 5, 2};
  mc.kinds = {nn::LayerKind::compositional, nn::LayerKind::compositional};
  mc.K = K;
  mc.T = T;
  mc.max_rows = N;
  nn::Mlp net(mc);
  util::Rng r = util::Rng::stream(9, "net");
  for (size_t i = 0; i < net.num_params(); ++i) net.params()[i] = (float)r.normal() * 0.5f;
  std::vector<float> x(N * 3), dy(N * 2), w = {0.7f, -1.3f, 2.0f, 0.4f};
  for (auto& v : x) v = (float)r.normal();
  for (auto& v : dy) v = (float)r.normal();
  const int offset[3] = {0, 3, 6};
  auto loss = [&](const std::vector<float>& wt) {
    std::vector<float> u(T * K), n(T);
    paco::normalize_w_rows(T, K, wt.data(), u.data(), n.data());
    net.compose(u.data());
    net.forward(offset, x.data());
    double L = 0;
    for (int i = 0; i < N * 2; ++i) L += (double)dy[i] * net.output()[i];
    return L;
  };
  // the analytic gradient: the net's dL/du, then through the normalisation
  std::vector<float> u(T * K), n(T), g(T * K, 0.f);
  paco::normalize_w_rows(T, K, w.data(), u.data(), n.data());
  net.compose(u.data());
  net.forward(offset, x.data());
  nn::MlpGrads mg;
  mg.params = false;
  mg.dw = g.data();
  net.backward(offset, x.data(), dy.data(), u.data(), mg);
  paco::normalize_w_rows_backward(T, K, u.data(), n.data(), g.data());
  for (int i = 0; i < T * K; ++i) {
    const float h = 4e-3f;
    std::vector<float> p = w, m = w;
    p[i] += h;
    m[i] -= h;
    const double fd = (loss(p) - loss(m)) / (2.0 * h);
    INFO("w index " << i);
    CHECK(g[i] == doctest::Approx(fd).epsilon(2e-3).scale(1.0));
  }
  // and the loss depends on w only through its direction
  std::vector<float> w3 = w;
  for (auto& v : w3) v *= 3.f;
  CHECK(loss(w3) == doctest::Approx(loss(w)).epsilon(1e-5));
}

TEST_CASE("paco-subspace: K = 2, the effective w stays on the unit circle while w learns") {
  paco::Config c = small_config("paco-subspace");
  CHECK(c.K == 2);
  CHECK(c.w_normalize);
  CHECK(c.layout == "ac-shared");  // all else as paco
  paco::Agent a(c);
  const int T = c.num_tasks, K = a.w_cols();
  REQUIRE(K == 2);
  const std::vector<float> w0 = a.w_in_use();
  const std::vector<float> raw0 = flat(a.w_actor(), (size_t)T * K);
  for (int i = 0; i < 20; ++i) a.update(random_batch(c, 100 + i));
  const std::vector<float> w1 = a.w_in_use();
  const std::vector<float> raw1 = flat(a.w_actor(), (size_t)T * K);
  for (int t = 0; t < T; ++t) {
    const double n = std::hypot((double)w1[t * K], (double)w1[t * K + 1]);
    CHECK(n == doctest::Approx(1.0).epsilon(1e-6));
    // the raw w is not on the circle (its N(0, 1) init): the normalisation is what keeps u there
    CHECK(std::abs(std::hypot((double)raw1[t * K], (double)raw1[t * K + 1]) - 1.0) > 1e-3);
  }
  CHECK(w1 != w0);      // the tasks' directions moved
  CHECK(raw1 != raw0);  // through w's own Adam steps
  // the nets read the normalised w: an agent without the option, given the same parameters and
  // the unit rows as its w, acts bit-identically
  paco::Config plain = c;
  plain.w_normalize = false;
  paco::Agent b(plain);
  std::memcpy(b.actor().params(), a.actor().params(), sizeof(float) * a.actor().num_params());
  std::copy(w1.begin(), w1.end(), b.w_actor());
  b.invalidate();
  std::vector<float> obs(T * c.obs_dim), act_a(T * c.act_dim), act_b(T * c.act_dim);
  util::Rng r = util::Rng::stream(1, "obs");
  for (auto& v : obs) v = (float)r.normal();
  const int off[4] = {0, 1, 2, 3};
  a.act(obs.data(), off, true, nullptr, act_a.data());
  b.act(obs.data(), off, true, nullptr, act_b.data());
  CHECK(act_a == act_b);
  // ... while with its raw w it acts otherwise (so the comparison above can fail)
  std::copy(raw1.begin(), raw1.end(), b.w_actor());
  b.invalidate();
  b.act(obs.data(), off, true, nullptr, act_b.data());
  CHECK(act_a != act_b);
}

TEST_CASE("w_normalize and frozen_sets: validation in one line") {
  paco::Config c = small_config("paco-subspace");
  c.separate_w = true;
  CHECK_THROWS_WITH_AS(paco::validate(c), doctest::Contains("separate_w=false"), util::Error);
  c = small_config("mt-sac");
  c.w_normalize = true;
  CHECK_THROWS_WITH_AS(paco::validate(c), doctest::Contains("compositional layout"), util::Error);
  c = small_config("paco");
  c.frozen_sets = 6;
  CHECK_THROWS_WITH_AS(paco::validate(c), doctest::Contains("frozen_sets must be <= K"),
                       util::Error);
}

TEST_CASE("frozen_sets: the frozen sets (nets and targets) stay bit-identical, the others learn") {
  for (const char* layout : {"ac-shared", "output-only"}) {
    INFO(layout);
    for (int threads : {1, 2}) {
      INFO("threads " << threads);
      const int saved = omp_get_max_threads();
      omp_set_num_threads(threads);
      paco::Config c = small_config("paco-k3");
      c.layout = layout;
      c.frozen_sets = 2;
      paco::Agent a(c);
      // a set's values of layer l of a net: (in, out) weights then (out) bias
      auto set_of = [](const nn::Mlp& net, int l, int k) {
        const nn::CompLinearShape& s = net.layer_shape(l);
        if (s.kind != nn::LayerKind::compositional) k = 0;
        const size_t E = (size_t)s.in * s.out;
        std::vector<float> v(net.layer_phi(l) + k * E, net.layer_phi(l) + (k + 1) * E);
        v.insert(v.end(), net.layer_phib(l) + k * s.out, net.layer_phib(l) + (k + 1) * s.out);
        return v;
      };
      auto sets = [&](paco::Agent& ag, int k) {
        std::vector<std::vector<float>> all;
        for (nn::Mlp* net :
             {&ag.actor(), &ag.critic(0), &ag.critic(1), &ag.target(0), &ag.target(1)})
          for (int l = 0; l < net->num_layers(); ++l) all.push_back(set_of(*net, l, k));
        return all;
      };
      // the targets start apart from the critics (as after a source run)
      for (int i = 0; i < 2; ++i)
        for (size_t j = 0; j < a.target(i).num_params(); ++j) a.target(i).params()[j] += 0.01f;
      const auto s0 = sets(a, 0), s1 = sets(a, 1), s2 = sets(a, 2);
      const std::vector<float> w0 = flat(a.w_actor(), 3 * 3), la0 = flat(a.log_alpha(), 3);
      for (int i = 0; i < 5; ++i) a.update(random_batch(c, 40 + i));
      CHECK(sets(a, 0) == s0);
      CHECK(sets(a, 1) == s1);
      // the third set learns where a layer is compositional (its targets too); shared layers
      // are frozen whole (their "set 2" is their one set, compared above as set 0)
      const auto s2_after = sets(a, 2);
      const int L = a.actor().num_layers();
      for (int net = 0; net < 5; ++net)
        for (int l = 0; l < L; ++l) {
          const bool comp = a.actor().layer_shape(l).kind == nn::LayerKind::compositional;
          CHECK((s2_after[net * L + l] != s2[net * L + l]) == comp);
        }
      CHECK(flat(a.w_actor(), 9) != w0);
      CHECK(flat(a.log_alpha(), 3) != la0);
      omp_set_num_threads(saved);
    }
  }
  // every set frozen: the nets do not move at all, w and alpha still learn
  paco::Config c = small_config("paco");
  c.frozen_sets = c.K;
  paco::Agent a(c);
  const std::vector<float> actor0 = flat(a.actor().params(), a.actor().num_params());
  const std::vector<float> critic0 = flat(a.critic(1).params(), a.critic(1).num_params());
  const std::vector<float> w0 = flat(a.w_actor(), (size_t)3 * a.w_cols());
  for (int i = 0; i < 3; ++i) a.update(random_batch(c, 60 + i));
  CHECK(flat(a.actor().params(), a.actor().num_params()) == actor0);
  CHECK(flat(a.critic(1).params(), a.critic(1).num_params()) == critic0);
  CHECK(flat(a.w_actor(), (size_t)3 * a.w_cols()) != w0);
}

TEST_CASE("w_normalize and frozen_sets: update() and act() allocate nothing") {
  for (int variant = 0; variant < 2; ++variant) {
    paco::Config c = small_config(variant == 0 ? "paco-subspace" : "paco-k3");
    if (variant == 1) c.frozen_sets = 2;
    paco::Agent a(c);
    sac::Batch b = random_batch(c, 70);
    std::vector<float> obs(c.num_tasks * c.obs_dim, 0.1f), act(c.num_tasks * c.act_dim);
    const int off[4] = {0, 1, 2, 3};
    util::Rng r = util::Rng::stream(1, "a");
    a.update(b);  // first calls may set up OpenMP internals
    a.act(obs.data(), off, false, &r, act.data());
    g_allocs = 0;
    g_count_allocs = true;
    for (int i = 0; i < 3; ++i) {
      a.update(b);
      a.act(obs.data(), off, i % 2 == 0, &r, act.data());
    }
    g_count_allocs = false;
#ifndef __SANITIZE_ADDRESS__
    CHECK(g_allocs == 0);
#endif
  }
}
