// Tests of src/paco: the full update against PyTorch fixtures, the compositional structure
// (identical init, K = 1, one-hot K = T), loss maskout, w-reset, determinism, checkpoints, a real
// learning check, and the config/presets.
#include <doctest/doctest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "paco_test_util.h"
#include "nn/bf16_gemm.h"
#include "nn/tile_gemm.h"
#include "paco/agent.h"
#include "paco/config.h"
#include "paco/stability.h"
#include "sac/replay.h"
#include "util/config_table.h"
#include "util/error.h"
#include "util/memory.h"
#include "util/rng.h"

// count operator new calls, to check that update() and act() allocate nothing (the replacement
// pairs malloc/free on purpose)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static long g_news = 0;
void* operator new(std::size_t n) {
  ++g_news;
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using Fixture = std::map<std::string, std::vector<float>>;

// read a fixture written by run/make_update_fixture.py
Fixture read_fixture(const std::string& name) {
  const std::string path = std::string(PACO_SOURCE_DIR) + "/test/fixtures/" + name + ".bin";
  std::ifstream f(path, std::ios::binary);
  REQUIRE_MESSAGE(f.good(), "missing fixture " << path);
  Fixture fx;
  while (true) {
    uint32_t len = 0;
    if (!f.read(reinterpret_cast<char*>(&len), 4)) break;
    std::string key(len, '\0');
    f.read(&key[0], len);
    uint64_t n = 0;
    f.read(reinterpret_cast<char*>(&n), 8);
    std::vector<float> v(n);
    f.read(reinterpret_cast<char*>(v.data()), (std::streamsize)(n * 4));
    REQUIRE(f.good());
    fx[key] = std::move(v);
  }
  return fx;
}

const std::vector<float>& at(const Fixture& fx, const std::string& k) {
  auto it = fx.find(k);
  REQUIRE_MESSAGE(it != fx.end(), "fixture lacks " << k);
  return it->second;
}

// the agent config the fixture was made for
paco::Config fixture_config(const Fixture& fx) {
  const auto& s = at(fx, "shape");
  const auto& h = at(fx, "hyper");
  paco::Config c;
  c.num_tasks = (int)s[0];
  c.batch_per_task = (int)s[1];
  c.obs_dim = (int)s[2];
  c.act_dim = (int)s[3];
  c.hidden = (int)s[4];
  c.hidden_layers = (int)s[5];
  c.K = (int)s[6];
  c.append_task_id = s[7] != 0;
  c.maskout = s[8] != 0;
  c.actor_sees_updated_critics = s[9] != 0;
  c.reset = false;
  const int layout = (int)at(fx, "layout")[0];
  c.layout = layout == 0 ? "ac-shared" : layout == 1 ? "shared" : "multi-head";
  if (layout == 2) {
    c.w_init = "onehot";
    c.learn_w = false;
    c.identical_init = false;
  }
  if (layout == 1) c.learn_w = false;
  c.actor_lr = h[0];
  c.critic_lr = h[1];
  c.w_lr = h[2];
  c.alpha_lr = h[3];
  c.gamma = h[4];
  c.tau = h[5];
  c.target_entropy = h[6];
  c.loss_threshold = h[7];
  return c;
}

sac::Batch fixture_batch(const Fixture& fx, const paco::Config& c) {
  sac::Batch b;
  b.resize(c.num_tasks, c.batch_per_task, c.obs_dim, c.act_dim);
  auto put = [&](util::FloatBuffer& dst, const char* name) {
    const std::vector<float>& v = at(fx, name);
    dst.assign(v.begin(), v.end());
  };
  put(b.obs, "obs");
  put(b.act, "act");
  put(b.reward, "reward");
  put(b.next_obs, "next_obs");
  put(b.terminal, "terminal");
  return b;
}

void set_params(nn::Mlp& net, const std::vector<float>& v) {
  REQUIRE(v.size() == net.num_params());
  std::memcpy(net.params(), v.data(), sizeof(float) * v.size());
}

// |got - want| <= atol + rtol * max|want| elementwise
void check_close(const char* what, const float* got, const std::vector<float>& want, double rtol,
                 double atol) {
  double mx = 0;
  for (float x : want) mx = std::max(mx, (double)std::fabs(x));
  int bad = 0;
  double worst = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    const double d = std::fabs((double)got[i] - want[i]);
    worst = std::max(worst, d);
    if (!(d <= atol + rtol * mx)) ++bad;
  }
  INFO(std::string(what) << ": worst abs diff " << worst << " (max |want| " << mx << ")");
  CHECK(bad == 0);
}

// params after one Adam step: exact to float rounding where the gradient is clearly non-zero;
// where it is tiny relative to the tensor's largest, the sign of the step may differ (<= 2 lr)
void check_stepped(const char* what, const float* got, const std::vector<float>& want,
                   const std::vector<float>& grad, double lr) {
  double gmax = 0;
  for (float g : grad) gmax = std::max(gmax, (double)std::fabs(g));
  int bad = 0;
  double worst = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    const double d = std::fabs((double)got[i] - want[i]);
    const double tol = std::fabs(grad[i]) > 1e-4 * gmax ? 2e-6 : 2 * lr + 2e-6;
    if (std::fabs(grad[i]) > 1e-4 * gmax) worst = std::max(worst, d);
    if (!(d <= tol)) ++bad;
  }
  INFO(std::string(what) << ": worst abs diff " << worst);
  CHECK(bad == 0);
}

// run the fixture's update on a fresh agent and compare everything it recorded
void check_fixture(const std::string& name) {
  INFO("fixture " << name);
  const Fixture fx = read_fixture(name);
  const paco::Config c = fixture_config(fx);
  paco::Agent ag(c);
  set_params(ag.actor(), at(fx, "actor0"));
  for (int i = 0; i < 2; ++i) {
    set_params(ag.critic(i), at(fx, "critic" + std::to_string(i) + "_0"));
    set_params(ag.target(i), at(fx, "target" + std::to_string(i) + "_0"));
  }
  if (ag.has_w()) {
    const auto& w0 = at(fx, "w0");
    std::copy(w0.begin(), w0.end(), ag.w_actor());
  }
  const auto& la0 = at(fx, "log_alpha0");
  std::copy(la0.begin(), la0.end(), ag.log_alpha());
  ag.invalidate();
  const sac::Batch b = fixture_batch(fx, c);
  const paco::UpdateStats& st = ag.update(b, at(fx, "eps_next").data(), at(fx, "eps_cur").data());

  // per-task statistics
  for (int t = 0; t < c.num_tasks; ++t) {
    INFO("task " << t);
    CHECK(st.task[t].masked == (at(fx, "masked")[t] != 0));
    CHECK(st.task[t].J == doctest::Approx(at(fx, "J")[t]).epsilon(1e-4).scale(1e-3));
    CHECK(st.task[t].critic_loss ==
          doctest::Approx(at(fx, "critic_loss_task")[t]).epsilon(1e-4).scale(1e-3));
    CHECK(st.task[t].actor_loss ==
          doctest::Approx(at(fx, "actor_loss_task")[t]).epsilon(1e-4).scale(1e-4));
    CHECK(st.task[t].entropy == doctest::Approx(at(fx, "entropy_task")[t]).epsilon(1e-4));
    CHECK(st.task[t].q_mean == doctest::Approx(at(fx, "q_mean_task")[t]).epsilon(1e-4).scale(1e-4));
  }
  // gradients (the agent keeps the last ones) and the updated parameters
  check_close("actor grad", ag.actor().grads(), at(fx, "actor_grad"), 2e-4, 1e-7);
  check_stepped("actor", ag.actor().params(), at(fx, "actor1"), at(fx, "actor_grad"), c.actor_lr);
  for (int i = 0; i < 2; ++i) {
    const std::string s = std::to_string(i);
    check_close(("critic grad " + s).c_str(), ag.critic(i).grads(), at(fx, "critic" + s + "_grad"),
                2e-4, 1e-7);
    check_stepped(("critic " + s).c_str(), ag.critic(i).params(), at(fx, "critic" + s + "_1"),
                  at(fx, "critic" + s + "_grad"), c.critic_lr);
    check_close(("target " + s).c_str(), ag.target(i).params(), at(fx, "target" + s + "_1"), 0,
                2e-6);
  }
  if (ag.has_w()) {
    check_close("w grad", ag.dw_actor(), at(fx, "w_grad"), 2e-4, 1e-7);
    check_stepped("w", ag.w_actor(), at(fx, "w1"), at(fx, "w_grad"), c.w_lr);
  }
  check_close("log alpha", ag.log_alpha(), at(fx, "log_alpha1"), 0, 2e-6);
}

// the shared small agent (test/paco_test_util.h) with this suite's seed and batch stream
paco::Config small_config(const char* preset = "paco") {
  return test_util::small_paco_config(preset, 11);
}
sac::Batch random_batch(const paco::Config& c, uint64_t seed) {
  return test_util::random_paco_batch(c, seed, "test-batch");
}
using test_util::flat;

// every parameter of the agent, in a fixed order
struct Snapshot {
  std::vector<float> actor, critic0, critic1, target0, target1, w, log_alpha;
};
Snapshot snap(paco::Agent& a) {
  Snapshot s;
  s.actor = flat(a.actor().params(), a.actor().num_params());
  s.critic0 = flat(a.critic(0).params(), a.critic(0).num_params());
  s.critic1 = flat(a.critic(1).params(), a.critic(1).num_params());
  s.target0 = flat(a.target(0).params(), a.target(0).num_params());
  s.target1 = flat(a.target(1).params(), a.target(1).num_params());
  if (a.has_w()) s.w = flat(a.w_actor(), (size_t)a.num_tasks() * a.w_cols());
  s.log_alpha = flat(a.log_alpha(), a.num_tasks());
  return s;
}
bool same_phi(const Snapshot& a, const Snapshot& b) {
  return a.actor == b.actor && a.critic0 == b.critic0 && a.critic1 == b.critic1 &&
         a.target0 == b.target0 && a.target1 == b.target1;
}

}  // namespace

TEST_CASE("update matches the PyTorch reference: PaCo with a masked-out task") {
  check_fixture("update_paco");
}
TEST_CASE("update matches the PyTorch reference: PaCo-Vanilla (no maskout)") {
  check_fixture("update_paco_nomask");
}
TEST_CASE("update matches the PyTorch reference: PaCo, actor reads the updated critics") {
  check_fixture("update_paco_updated_critics");
}
TEST_CASE("update matches the PyTorch reference: MT-SAC (K = 1, one-hot input)") {
  check_fixture("update_mtsac");
}
TEST_CASE("update matches the PyTorch reference: MH-SAC (per-task output layer)") {
  check_fixture("update_mhsac");
}

// ---- compositional structure

namespace {
// plain forward of one task's net from explicit per-layer weights (in, out) and biases (out)
std::vector<float> plain_mlp(const std::vector<const float*>& W, const std::vector<const float*>& b,
                             const std::vector<int>& dims, const float* x) {
  std::vector<double> h(x, x + dims[0]);
  for (size_t l = 0; l + 1 < dims.size(); ++l) {
    std::vector<double> o(dims[l + 1]);
    for (int j = 0; j < dims[l + 1]; ++j) {
      double s = b[l][j];
      for (int i = 0; i < dims[l]; ++i) s += h[i] * W[l][(size_t)i * dims[l + 1] + j];
      o[j] = (l + 2 < dims.size()) ? std::max(0.0, s) : s;
    }
    h = o;
  }
  return std::vector<float>(h.begin(), h.end());
}

// the actor's layer dims
std::vector<int> actor_dims(paco::Agent& a) {
  std::vector<int> d;
  for (int l = 0; l < a.actor().num_layers(); ++l) {
    if (l == 0) d.push_back(a.actor().layer_shape(l).in);
    d.push_back(a.actor().layer_shape(l).out);
  }
  return d;
}

// deterministic actions for obs given to every task (one row per task)
std::vector<float> mode_actions(paco::Agent& a, const std::vector<float>& obs_per_task) {
  const int T = a.num_tasks(), A = a.config().act_dim;
  std::vector<int> off(T + 1);
  for (int t = 0; t <= T; ++t) off[t] = t;
  std::vector<float> act((size_t)T * A);
  a.act(obs_per_task.data(), off.data(), true, nullptr, act.data());
  return act;
}
}  // namespace

TEST_CASE("identical init: every task's net is the same up to the scalar sum_k w_tk") {
  paco::Config c = small_config("paco");
  paco::Agent ag(c);
  // the K sets of every layer are copies
  for (int l = 0; l < ag.actor().num_layers(); ++l) {
    const auto& s = ag.actor().layer_shape(l);
    const float* phi = ag.actor().layer_phi(l);
    for (int k = 1; k < s.K; ++k)
      CHECK(std::memcmp(phi, phi + (size_t)k * s.in * s.out, sizeof(float) * s.in * s.out) == 0);
  }
  // with every w row rescaled to sum 1, all tasks compute the same action for the same obs
  const int T = c.num_tasks, K = ag.w_cols();
  std::vector<float> obs(T * c.obs_dim);
  util::Rng r = util::Rng::stream(3, "obs");
  for (int i = 0; i < c.obs_dim; ++i) obs[i] = (float)r.normal();
  for (int t = 1; t < T; ++t)
    std::copy(obs.begin(), obs.begin() + c.obs_dim, obs.begin() + t * c.obs_dim);
  float* w = ag.w_actor();
  for (int t = 0; t < T; ++t) {
    double s = 0;
    for (int k = 0; k < K; ++k) s += w[t * K + k];
    for (int k = 0; k < K; ++k) w[t * K + k] = (float)(w[t * K + k] / s);
  }
  ag.invalidate();
  auto act = mode_actions(ag, obs);
  for (int t = 1; t < T; ++t)
    for (int j = 0; j < c.act_dim; ++j)
      CHECK(act[t * c.act_dim + j] == doctest::Approx(act[j]).epsilon(1e-5));
  // a different scalar for task 1 gives a different net
  for (int k = 0; k < K; ++k) w[1 * K + k] *= 2.0f;
  ag.invalidate();
  auto act2 = mode_actions(ag, obs);
  CHECK(std::fabs(act2[c.act_dim] - act[0]) > 1e-4);
}

TEST_CASE("K = 1 (MT-SAC layout) equals a plain MLP with the same weights and one-hot input") {
  paco::Config c = small_config("mt-sac");
  paco::Agent ag(c);
  CHECK(ag.actor().layer_shape(0).in == c.obs_dim + c.num_tasks);
  const int T = c.num_tasks, L = ag.actor().num_layers();
  std::vector<float> obs(T * c.obs_dim);
  util::Rng r = util::Rng::stream(4, "obs");
  for (auto& x : obs) x = (float)r.normal();
  auto act = mode_actions(ag, obs);
  std::vector<const float*> W(L), b(L);
  for (int l = 0; l < L; ++l) {
    W[l] = ag.actor().layer_phi(l);
    b[l] = ag.actor().layer_phib(l);
  }
  for (int t = 0; t < T; ++t) {
    std::vector<float> x(obs.begin() + t * c.obs_dim, obs.begin() + (t + 1) * c.obs_dim);
    for (int j = 0; j < T; ++j) x.push_back(j == t ? 1.f : 0.f);
    auto head = plain_mlp(W, b, actor_dims(ag), x.data());
    for (int j = 0; j < c.act_dim; ++j)
      CHECK(act[t * c.act_dim + j] == doctest::Approx(std::tanh(head[j])).epsilon(1e-5));
  }
}

TEST_CASE("one-hot w with K = T equals T independent nets (single-task SAC)") {
  paco::Config c = small_config("single-task-sac");
  paco::Agent ag(c);
  const int T = c.num_tasks, L = ag.actor().num_layers();
  std::vector<float> obs(T * c.obs_dim);
  util::Rng r = util::Rng::stream(5, "obs");
  for (auto& x : obs) x = (float)r.normal();
  // forward: task t uses set t alone
  auto act = mode_actions(ag, obs);
  for (int t = 0; t < T; ++t) {
    std::vector<const float*> W(L), b(L);
    for (int l = 0; l < L; ++l) {
      const auto& s = ag.actor().layer_shape(l);
      W[l] = ag.actor().layer_phi(l) + (size_t)t * s.in * s.out;
      b[l] = ag.actor().layer_phib(l) + (size_t)t * s.out;
    }
    auto head = plain_mlp(W, b, actor_dims(ag), &obs[t * c.obs_dim]);
    for (int j = 0; j < c.act_dim; ++j)
      CHECK(act[t * c.act_dim + j] == doctest::Approx(std::tanh(head[j])).epsilon(1e-5));
  }
  // learning: changing only task 1's rows changes only set 1 of every net (and alpha_1)
  paco::Agent a1(c), a2(c);
  sac::Batch b1 = random_batch(c, 1), b2 = b1;
  for (int r2 = c.batch_per_task; r2 < 2 * c.batch_per_task; ++r2) b2.reward[r2] += 3.f;
  for (int i = 0; i < 3; ++i) {
    a1.update(b1);
    a2.update(b2);
  }
  int differing_other = 0, differing_own = 0;
  auto compare = [&](nn::Mlp& n1, nn::Mlp& n2) {
    for (int l = 0; l < n1.num_layers(); ++l) {
      const auto& s = n1.layer_shape(l);
      for (int t = 0; t < T; ++t) {
        const size_t ws = (size_t)s.in * s.out;
        const bool same =
            std::memcmp(n1.layer_phi(l) + t * ws, n2.layer_phi(l) + t * ws, ws * 4) == 0 &&
            std::memcmp(n1.layer_phib(l) + t * s.out, n2.layer_phib(l) + t * s.out, s.out * 4) == 0;
        if (t == 1)
          differing_own += !same;
        else
          differing_other += !same;
      }
    }
  };
  compare(a1.actor(), a2.actor());
  compare(a1.critic(0), a2.critic(0));
  compare(a1.target(1), a2.target(1));
  CHECK(differing_other == 0);
  CHECK(differing_own > 0);
  CHECK(a1.log_alpha()[0] == a2.log_alpha()[0]);
  CHECK(a1.log_alpha()[2] == a2.log_alpha()[2]);
}

// ---- loss maskout and w-reset

TEST_CASE(
    "maskout: an exploding task changes neither Phi nor other tasks' w/alpha; without it, it "
    "does") {
  for (bool maskout : {true, false}) {
    INFO("maskout " << maskout);
    paco::Config c = small_config(maskout ? "paco-maskout" : "paco-vanilla");
    sac::Batch b1 = random_batch(c, 7), b2 = b1;
    // task 2's rows: huge rewards (two different huge values)
    for (int r = 2 * c.batch_per_task; r < 3 * c.batch_per_task; ++r) {
      b1.reward[r] = 1e4f;
      b2.reward[r] = 5e4f;
    }
    paco::Agent a1(c), a2(c);
    // a first ordinary update so Adam has moments
    sac::Batch warm = random_batch(c, 8);
    a1.update(warm);
    a2.update(warm);
    Snapshot before = snap(a1);
    const paco::UpdateStats s1 = a1.update(b1);
    a2.update(b2);
    Snapshot x = snap(a1), y = snap(a2);
    CHECK(s1.task[2].extreme);
    CHECK(s1.task[2].masked == maskout);
    CHECK_FALSE(s1.task[0].extreme);
    CHECK(s1.num_reset == 0);
    const int K = a1.w_cols();
    if (maskout) {
      CHECK(same_phi(x, y));  // the huge rows left no trace in Phi
      for (int t = 0; t < 2; ++t) {
        CHECK(std::equal(x.w.begin() + t * K, x.w.begin() + (t + 1) * K, y.w.begin() + t * K));
        CHECK(x.log_alpha[t] == y.log_alpha[t]);
      }
      // the masked task's own w and alpha took no step
      CHECK(std::equal(x.w.begin() + 2 * K, x.w.end(), before.w.begin() + 2 * K));
      CHECK(x.log_alpha[2] == before.log_alpha[2]);
      // while the healthy tasks did learn
      CHECK_FALSE(std::equal(x.w.begin(), x.w.begin() + K, before.w.begin()));
      CHECK(x.actor != before.actor);
    } else {
      CHECK_FALSE(same_phi(x, y));
      CHECK(x.critic0 != y.critic0);
      // the actor read the critics' common snapshot in this update; the next update's actor
      // step reads critics that the huge rows have changed
      a1.update(warm);
      a2.update(warm);
      CHECK(snap(a1).actor != snap(a2).actor);
    }
  }
}

TEST_CASE("reset: pure function puts w_eta in the convex hull of the healthy tasks") {
  const int T = 5, K = 3;
  for (auto kind : {paco::ResetBeta::dirichlet, paco::ResetBeta::uniform_normalised}) {
    std::vector<float> w(T * K);
    util::Rng r = util::Rng::stream(2, "w");
    for (auto& x : w) x = (float)r.normal();
    std::vector<float> w0 = w;
    uint8_t ex[T] = {0, 1, 0, 0, 1};
    double beta[T];
    util::Rng rr = util::Rng::stream(3, "reset"), replay = rr;
    auto out = paco::reset_extreme_w(w.data(), T, K, ex, kind, &rr, beta);
    CHECK(out.num_reset == 2);
    CHECK_FALSE(out.all_exploded);
    for (int t : {0, 2, 3})
      CHECK(std::equal(w.begin() + t * K, w.begin() + (t + 1) * K, w0.begin() + t * K));
    // reproduce the draws: beta >= 0 over healthy tasks, summing to 1, and w_eta = sum beta_j w_j
    for (int eta : {1, 4}) {
      double u[T], s = 0;
      for (int j = 0; j < T; ++j) {
        u[j] = 0;
        if (ex[j]) continue;
        double v = replay.uniform();
        if (kind == paco::ResetBeta::dirichlet) v = -std::log(1.0 - v);
        u[j] = v;
        s += v;
      }
      for (int k = 0; k < K; ++k) {
        double e = 0;
        for (int j = 0; j < T; ++j) e += u[j] / s * w0[j * K + k];
        CHECK(w[eta * K + k] == doctest::Approx(e).epsilon(1e-6));
        double lo = 1e9, hi = -1e9;
        for (int j : {0, 2, 3}) {
          lo = std::min(lo, (double)w0[j * K + k]);
          hi = std::max(hi, (double)w0[j * K + k]);
        }
        CHECK(w[eta * K + k] >= lo - 1e-6);
        CHECK(w[eta * K + k] <= hi + 1e-6);
      }
    }
  }
  // every task extreme: nothing changes, the event is reported
  std::vector<float> w(6, 0.5f), w0 = w;
  uint8_t all[2] = {1, 1};
  double beta[2];
  util::Rng rr = util::Rng::stream(1, "r");
  auto out = paco::reset_extreme_w(w.data(), 2, 3, all, paco::ResetBeta::dirichlet, &rr, beta);
  CHECK(out.all_exploded);
  CHECK(out.num_reset == 0);
  CHECK(w == w0);
  // NaN losses count as extreme
  float losses[3] = {1.f, NAN, 5e3f};
  uint8_t e[3];
  CHECK(paco::mark_extreme(losses, 3, 3e3, e) == 2);
  CHECK(e[0] == 0);
  CHECK(e[1] == 1);
}

TEST_CASE(
    "reset in the agent: only w_eta changes compared to maskout alone; all-exploded resets "
    "nothing") {
  paco::Config cm = small_config("paco-maskout"), cr = small_config("paco");
  sac::Batch b = random_batch(cm, 9);
  for (int r = 1 * cm.batch_per_task; r < 2 * cm.batch_per_task; ++r) b.reward[r] = 1e4f;
  paco::Agent am(cm), ar(cr);
  const paco::UpdateStats sm = am.update(b);
  const paco::UpdateStats sr = ar.update(b);
  CHECK(sm.num_reset == 0);
  CHECK(sr.num_reset == 1);
  CHECK(sr.task[1].reset);
  Snapshot x = snap(am), y = snap(ar);
  CHECK(same_phi(x, y));
  CHECK(x.log_alpha == y.log_alpha);
  const int K = am.w_cols();
  for (int t : {0, 2})
    CHECK(std::equal(x.w.begin() + t * K, x.w.begin() + (t + 1) * K, y.w.begin() + t * K));
  CHECK_FALSE(std::equal(x.w.begin() + K, x.w.begin() + 2 * K, y.w.begin() + K));
  for (int k = 0; k < K; ++k) {  // in the hull of tasks 0 and 2 (a segment)
    const double lo = std::min(y.w[k], y.w[2 * K + k]), hi = std::max(y.w[k], y.w[2 * K + k]);
    CHECK(y.w[K + k] >= lo - 1e-6);
    CHECK(y.w[K + k] <= hi + 1e-6);
  }
  // all tasks explode: no reset, reported; the first Adam step sees zero grads -> nothing moves
  paco::Agent az(cr);
  Snapshot before = snap(az);
  sac::Batch bz = random_batch(cr, 10);
  for (auto& rw : bz.reward) rw = 1e4f;
  const paco::UpdateStats sz = az.update(bz);
  CHECK(sz.all_exploded);
  CHECK(sz.num_reset == 0);
  CHECK(sz.num_masked == cr.num_tasks);
  Snapshot after = snap(az);
  CHECK(after.w == before.w);
  CHECK(after.actor == before.actor);
  CHECK(after.critic0 == before.critic0);
}

TEST_CASE("stop-relaunch detector reports a baseline's exploding task without masking it") {
  paco::Config c = small_config("mt-sac");
  paco::Agent ag(c);
  sac::Batch b = random_batch(c, 12);
  CHECK_FALSE(ag.update(b).stop_relaunch);
  for (int r = 0; r < c.batch_per_task; ++r) b.reward[r] = 1e4f;
  const paco::UpdateStats s = ag.update(b);
  CHECK(s.stop_relaunch);
  CHECK(s.task[0].extreme);
  CHECK_FALSE(s.task[0].masked);
}

// ---- determinism and checkpoints

namespace {
// N updates from replay samples, with the given OpenMP thread count; returns the final snapshot
Snapshot run_updates(const paco::Config& c, int n, int threads) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  paco::Agent ag(c);
  sac::Replay rp(c.num_tasks, c.obs_dim, c.act_dim, c.replay_capacity, c.seed);
  sac::Batch src = random_batch(c, 21);
  for (int rep = 0; rep < 4; ++rep)
    for (int r = 0; r < src.rows(); ++r)
      rp.add(r / c.batch_per_task, &src.obs[r * c.obs_dim], &src.act[r * c.act_dim],
             src.reward[r] + rep, &src.next_obs[r * c.obs_dim], src.terminal[r] != 0);
  sac::Batch b;
  b.resize(c.num_tasks, c.batch_per_task, c.obs_dim, c.act_dim);
  for (int i = 0; i < n; ++i) {
    rp.sample(&b);
    ag.update(b);
  }
  omp_set_num_threads(saved);
  return snap(ag);
}
bool identical(const Snapshot& a, const Snapshot& b) {
  return same_phi(a, b) && a.w == b.w && a.log_alpha == b.log_alpha;
}
}  // namespace

TEST_CASE("determinism: same seed gives bit-identical parameters, also with 1 vs 2 threads") {
  for (const char* preset : {"paco", "mt-sac", "paco bf16", "mt-sac bf16"}) {
    INFO(std::string(preset));
    const std::string name = preset;
    const bool bf16 = name.size() > 5 && name.substr(name.size() - 5) == " bf16";
    if (bf16 && !nn::bf16_native()) continue;  // the config refuses bf16 without AVX-512 BF16
    paco::Config c = small_config(bf16 ? name.substr(0, name.size() - 5).c_str() : preset);
    c.hidden = 64;  // enough work per layer for the threads to split it (and a bf16 layer)
    if (bf16) c.precision = "bf16";
    const Snapshot a = run_updates(c, 6, 1), b = run_updates(c, 6, 1), d = run_updates(c, 6, 2);
    CHECK(identical(a, b));
    CHECK(identical(a, d));
    // 3 and 4 threads: the twin critics on halves of the team with nested inner loops
    CHECK(identical(a, run_updates(c, 6, 3)));
    CHECK(identical(a, run_updates(c, 6, 4)));
    paco::Config c2 = c;
    c2.seed = 12;
    CHECK_FALSE(identical(a, run_updates(c2, 6, 1)));
  }
}

TEST_CASE("checkpoint: save/load continues bit-identically; mismatch and truncation are errors") {
  // bf16: the loaded agent remakes its bf16 weight copies from the loaded fp32 parameters
  if (nn::bf16_native()) {
    paco::Config c = small_config("paco");
    c.hidden = 64;
    c.precision = "bf16";
    paco::Agent a(c), b(c);
    a.update(random_batch(c, 32));
    // b acts first: its bf16 actor copies then hold its own weights, which load must replace
    std::vector<float> obs(c.num_tasks * c.obs_dim, 0.2f), act(c.num_tasks * c.act_dim);
    std::vector<int> off = {0, 1, 2, 3};
    b.act(obs.data(), off.data(), true, nullptr, act.data());
    util::ByteWriter saved;
    a.save(saved);
    util::ByteReader in(saved.bytes().data(), saved.bytes().size(), "agent");
    b.load(in);
    in.expect_done();
    std::vector<float> act_a(act.size()), act_b(act.size());
    a.act(obs.data(), off.data(), true, nullptr, act_a.data());
    b.act(obs.data(), off.data(), true, nullptr, act_b.data());
    CHECK(act_a == act_b);
    const sac::Batch nb = random_batch(c, 33);
    a.update(nb);
    b.update(nb);
    CHECK(identical(snap(a), snap(b)));
  }
  paco::Config c = small_config("paco");
  c.polyak_w = true;
  c.separate_w = true;
  paco::Agent a(c), b(c);
  sac::Batch b1 = random_batch(c, 30), b2 = random_batch(c, 31);
  a.update(b1);
  util::ByteWriter saved;
  a.save(saved);
  const std::vector<uint8_t>& bytes = saved.bytes();
  util::ByteReader in(bytes.data(), bytes.size(), "agent");
  b.load(in);
  in.expect_done();
  a.update(b2);
  b.update(b2);
  CHECK(identical(snap(a), snap(b)));
  CHECK(std::equal(a.w_critic(), a.w_critic() + c.num_tasks * a.w_cols(), b.w_critic()));
  CHECK(std::equal(a.w_target(), a.w_target() + c.num_tasks * a.w_cols(), b.w_target()));
  CHECK(a.num_updates() == b.num_updates());
  util::ByteReader cut(bytes.data(), bytes.size() - 40, "agent");
  paco::Agent d(c);
  CHECK_THROWS_AS(d.load(cut), util::Error);
  paco::Config other = c;
  other.K = 3;
  paco::Agent e(other);
  util::ByteReader again(bytes.data(), bytes.size(), "agent");
  CHECK_THROWS_AS(e.load(again), util::Error);
}

TEST_CASE("act: deterministic is tanh(mean) and repeatable; stochastic uses the caller's rng") {
  paco::Config c = small_config("paco");
  paco::Agent ag(c);
  const int T = c.num_tasks;
  std::vector<float> obs(T * 2 * c.obs_dim);
  util::Rng r = util::Rng::stream(6, "obs");
  for (auto& x : obs) x = (float)r.normal();
  std::vector<int> off = {0, 2, 4, 6};
  std::vector<float> a1(T * 2 * c.act_dim), a2 = a1, s1 = a1, s2 = a1;
  ag.act(obs.data(), off.data(), true, nullptr, a1.data());
  ag.act(obs.data(), off.data(), true, nullptr, a2.data());
  CHECK(a1 == a2);
  util::Rng n1 = util::Rng::stream(1, "act"), n2 = n1;
  ag.act(obs.data(), off.data(), false, &n1, s1.data());
  ag.act(obs.data(), off.data(), false, &n2, s2.data());
  CHECK(s1 == s2);
  CHECK(s1 != a1);
  for (float x : s1) CHECK(std::fabs(x) <= 1.f);
  // an update changes the policy (the actor is recomposed)
  ag.update(random_batch(c, 40));
  ag.act(obs.data(), off.data(), true, nullptr, a2.data());
  CHECK(a1 != a2);
}

// ---- a real learning check: a one-step contextual bandit per task with different optima

TEST_CASE("learning: PaCo and MT-SAC find each task's optimal action of a contextual bandit") {
  // one thread: tiny layers, and OpenMP barriers on a loaded 2-core machine cost more than the work
  const int saved_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  // and PaCo in bf16 (64 wide, so its middle layer is a bf16 layer)
  for (const char* preset : {"paco", "mt-sac", "paco bf16"}) {
    INFO(std::string(preset));
    const bool bf16 = std::string(preset) == "paco bf16";
    if (bf16 && !nn::bf16_native()) continue;  // the config refuses bf16 without AVX-512 BF16
    paco::Config c;
    c.num_tasks = 3;
    paco::apply_preset(bf16 ? "paco" : preset, &c);
    c.obs_dim = 3;
    c.act_dim = 2;
    c.hidden = bf16 ? 64 : 32;
    if (bf16) c.precision = "bf16";
    c.hidden_layers = 2;
    if (c.K > 1) c.K = 3;
    c.batch_per_task = 32;
    c.target_entropy = -4;  // low target: let the policy concentrate
    c.actor_lr = c.critic_lr = c.w_lr = 3e-3;
    c.alpha_lr = 3e-3;
    c.log_alpha_init = -3;
    c.replay_capacity = 3 * 2000;
    c.seed = 5;
    paco::Agent ag(c);
    sac::Replay rp(c.num_tasks, c.obs_dim, c.act_dim, c.replay_capacity, 5);
    // optimal actions per task (reward = -|a - a*|^2, episode ends after one step)
    const float opt[3][2] = {{0.6f, -0.6f}, {-0.6f, 0.6f}, {0.6f, 0.6f}};
    util::Rng env = util::Rng::stream(5, "bandit");
    std::vector<float> o(c.num_tasks * c.obs_dim), a(c.num_tasks * c.act_dim);
    std::vector<int> off = {0, 1, 2, 3};
    util::Rng noise = util::Rng::stream(5, "explore");
    sac::Batch b;
    b.resize(c.num_tasks, c.batch_per_task, c.obs_dim, c.act_dim);
    for (int it = 0; it < 1000; ++it) {
      // collect one transition per task with the current stochastic policy (uniform at first)
      for (auto& x : o) x = (float)env.uniform(-1, 1);
      if (it < 100)
        for (auto& x : a) x = (float)env.uniform(-1, 1);
      else
        ag.act(o.data(), off.data(), false, &noise, a.data());
      for (int t = 0; t < c.num_tasks; ++t) {
        const float d0 = a[t * 2] - opt[t][0], d1 = a[t * 2 + 1] - opt[t][1];
        rp.add(t, &o[t * c.obs_dim], &a[t * 2], -(d0 * d0 + d1 * d1), &o[t * c.obs_dim], true);
      }
      if (it >= 50) {
        rp.sample(&b);
        ag.update(b);
      }
    }
    // the deterministic policy lands near each task's optimum, on average over fresh contexts
    double dist[3] = {0, 0, 0};
    const int trials = 50;
    for (int trial = 0; trial < trials; ++trial) {
      for (auto& x : o) x = (float)env.uniform(-1, 1);
      ag.act(o.data(), off.data(), true, nullptr, a.data());
      for (int t = 0; t < c.num_tasks; ++t)
        dist[t] += std::hypot(a[t * 2] - opt[t][0], a[t * 2 + 1] - opt[t][1]) / trials;
    }
    for (int t = 0; t < c.num_tasks; ++t) {
      MESSAGE(std::string(preset) << " task " << t << " mean distance to the optimum " << dist[t]);
      CHECK(dist[t] < 0.2);  // a random policy is ~0.9 away, a sign-flipped one ~1.7
    }
  }
  omp_set_num_threads(saved_threads);
}

// ---- config and presets

TEST_CASE("config: presets, key=value round trip and validation errors") {
  for (const auto& preset : paco::presets()) {
    const std::string& name = preset.name;
    paco::Config c;
    paco::apply_preset(name, &c);
    CHECK_NOTHROW(paco::validate(c));
    CHECK_FALSE(preset.meaning.empty());
    paco::Agent probe_cfg_only = paco::Agent([&] {
      paco::Config s = c;  // every preset builds an agent (tiny nets)
      s.hidden = 4;
      s.hidden_layers = 1;
      s.batch_per_task = 2;
      return s;
    }());
    CHECK(probe_cfg_only.batch_rows() == 2 * c.num_tasks);
  }
  CHECK(paco::preset_names().size() == 13);  // ... paco-reference, paco-subspace
  paco::Config c;
  CHECK_THROWS_AS(paco::apply_preset("paco-k4", &c), util::Error);
  paco::apply_preset("mt-sac", &c);
  CHECK(c.K == 1);
  CHECK(c.append_task_id);
  CHECK_FALSE(c.maskout);
  // every key round-trips through text (the key table points into the structs)
  paco::Config d;
  util::ConfigTable tc, td;
  paco::add_fields(tc, &c, "");
  paco::add_fields(td, &d, "");
  for (const auto& f : tc.fields()) td.set_text(f.key, tc.value_text(f.key), "test");
  CHECK(td.to_json() == tc.to_json());
  CHECK(d.layout == "shared");
  CHECK(d.K == 1);
  // the problem shape and the seed are set by the caller, not keys
  for (const char* k : {"num_tasks", "obs_dim", "act_dim", "seed"}) CHECK(tc.find(k) == nullptr);
  // bad keys / values / combinations are one-line errors
  CHECK_THROWS_AS(td.set_text("no_such_key", "1", "test"), util::Error);
  CHECK_THROWS_AS(td.set_text("K", "five", "test"), util::Error);
  CHECK_THROWS_AS(td.set_text("K", "0", "test"), util::Error);
  CHECK_THROWS_AS(td.set_text("hidden", "99999999999", "test"), util::Error);
  CHECK_THROWS_AS(td.set_text("gamma", "nan", "test"), util::Error);
  CHECK_THROWS_AS(td.set_text("tau", "0", "test"), util::Error);  // (0, 1]
  CHECK_NOTHROW(td.set_text("tau", "1", "test"));
  CHECK_THROWS_AS(td.set_text("maskout", "yes", "test"), util::Error);
  CHECK_THROWS_AS(td.set_text("layout", "sharded", "test"), util::Error);
  // a preset that sets K = T follows the number of tasks
  paco::Config three;
  three.num_tasks = 3;
  paco::apply_preset("mh-sac", &three);
  CHECK(three.K == 3);
  CHECK_NOTHROW(paco::validate(three));
  paco::Config e;
  e.w_init = "onehot";  // needs K = T
  CHECK_THROWS_AS(paco::validate(e), util::Error);
  paco::Config f;
  f.layout = "shared";  // needs K = 1
  CHECK_THROWS_AS(paco::Agent{f}, util::Error);
  paco::Config g;
  g.gamma = 1.5;  // a range set directly in the struct: validate checks every key's range
  try {
    paco::validate(g, "sac.");
    FAIL("no error");
  } catch (const util::Error& e) {
    CHECK(std::string(e.what()).find("'sac.gamma' = '1.5': expected a number in [0, 1]") !=
          std::string::npos);
  }
  // precision: fp32 or bf16, and bf16 only where the CPU has AVX-512 BF16
  paco::Config h;
  h.precision = "bf17";
  CHECK_THROWS_AS(paco::validate(h), util::Error);
  h.precision = "bf16";
  if (nn::bf16_native())
    CHECK_NOTHROW(paco::validate(h));
  else
    CHECK_THROWS_AS(paco::validate(h), util::Error);
}

TEST_CASE("layouts: which layers are compositional, input widths, separate w") {
  using K = nn::LayerKind;
  auto kinds = [](nn::Mlp& n) {
    std::vector<K> k;
    for (int l = 0; l < n.num_layers(); ++l) k.push_back(n.layer_shape(l).kind);
    return k;
  };
  {
    paco::Agent a(small_config("paco-actor-only"));
    CHECK(kinds(a.actor()) == std::vector<K>(3, K::compositional));
    CHECK(kinds(a.critic(0)) == std::vector<K>(3, K::shared));
    CHECK(a.actor().layer_shape(0).in == 6);
    CHECK(a.critic(0).layer_shape(0).in == 6 + 3 + 2);  // MT-SAC critics: one-hot appended
  }
  {
    paco::Agent a(small_config("paco-output-only"));
    CHECK(kinds(a.actor()) == std::vector<K>{K::shared, K::shared, K::compositional});
    CHECK(kinds(a.target(1)) == std::vector<K>{K::shared, K::shared, K::compositional});
  }
  {
    paco::Agent a(small_config("mh-sac"));
    CHECK(kinds(a.critic(1)) == std::vector<K>{K::shared, K::shared, K::per_task});
    CHECK_FALSE(a.has_w());
  }
  {
    // separate w: the critics' w only learns from the critic loss, the actor's from the actor loss
    paco::Config c = small_config("paco");
    c.separate_w = true;
    paco::Agent a(c);
    std::vector<float> wa0 = flat(a.w_actor(), 3 * 5), wc0 = flat(a.w_critic(), 3 * 5);
    CHECK(wa0 != wc0);
    a.update(random_batch(c, 50));
    CHECK(flat(a.w_actor(), 15) != wa0);
    CHECK(flat(a.w_critic(), 15) != wc0);
    CHECK(a.w_target() == a.w_critic());  // live w for the targets by default
  }
}

TEST_CASE("update refuses a batch with a non-finite value or the wrong shape") {
  paco::Config c = small_config("paco");
  paco::Agent a(c);
  sac::Batch b = random_batch(c, 60);
  b.next_obs[17] = NAN;
  CHECK_THROWS_AS(a.update(b), util::Error);
  sac::Batch wrong;
  wrong.resize(c.num_tasks, c.batch_per_task + 1, c.obs_dim, c.act_dim);
  CHECK_THROWS_AS(a.update(wrong), util::Error);
}

TEST_CASE("update() and act() allocate nothing after construction") {
  for (const char* preset : {"paco", "mt-sac", "single-task-sac", "paco bf16", "mt-sac bf16"}) {
    INFO(std::string(preset));
    const std::string name = preset;
    const bool bf16 = name.size() > 5 && name.substr(name.size() - 5) == " bf16";
    if (bf16 && !nn::bf16_native()) continue;  // the config refuses bf16 without AVX-512 BF16
    paco::Config c = small_config(bf16 ? name.substr(0, name.size() - 5).c_str() : preset);
    if (name == "paco") c.polyak_w = c.separate_w = true;
    if (bf16) {
      c.precision = "bf16";
      c.hidden = 64;  // a bf16 layer
    }
    const long at_start = g_news;
    paco::Agent a(c);
    CHECK(g_news > at_start);  // the counter sees the constructor's allocations
    sac::Batch b = random_batch(c, 70), hot = b;
    for (int r = 0; r < c.batch_per_task; ++r) hot.reward[r] = 1e5f;  // maskout + reset path
    std::vector<float> obs(c.num_tasks * c.obs_dim, 0.1f), act(c.num_tasks * c.act_dim);
    std::vector<int> off = {0, 1, 2, 3};
    util::Rng r = util::Rng::stream(1, "a");
    a.update(b);  // first calls may set up OpenMP / BLAS internals
    a.act(obs.data(), off.data(), false, &r, act.data());
    const long before = g_news;
    for (int i = 0; i < 3; ++i) {
      a.update(i == 1 ? hot : b);
      a.act(obs.data(), off.data(), i % 2 == 0, &r, act.data());
    }
    CHECK(g_news == before);
  }
}

TEST_CASE(
    "agent planned_bytes: what every layout allocates; a learner over the budget is refused") {
  std::vector<std::string> presets = {
      "paco", "mt-sac", "mh-sac", "single-task-sac", "paco-actor-only", "paco-output-only"};
  for (const std::string& p : presets) {
    for (bool bf16 : {false, true}) {
      if (bf16 && !nn::bf16_native()) continue;
      paco::Config c = small_config(p.c_str());
      c.hidden = 64;  // bf16 layers need >= 64
      if (bf16) c.precision = "bf16";
      CAPTURE(p);
      CAPTURE(bf16);
      const size_t before = util::memory_charged();
      {
        paco::Agent ag(c);
        CHECK(util::memory_charged() - before == paco::Agent::planned_bytes(c));
      }
      CHECK(util::memory_charged() == before);
    }
  }
  // the paper's PaCo needs about 0.1 GiB (3x400, K = 5, batch 1280)
  paco::Config paper;
  paco::apply_preset("paco", &paper);
  const double gib = paco::Agent::planned_bytes(paper) / 1073741824.0;
  CHECK(gib > 0.05);
  CHECK(gib < 0.5);

  // a budget below the plan: one error before anything is allocated, nothing left charged
  paco::Config c = small_config();
  const size_t before = util::memory_charged();
  util::set_memory_budget(before + paco::Agent::planned_bytes(c) - 1);
  std::string msg;
  try {
    paco::Agent ag(c);
  } catch (const util::Error& e) {
    msg = e.what();
  }
  CHECK(msg.find("not enough memory: this learner needs") == 0);
  CHECK(util::memory_charged() == before);
  // and a replay that does not fit next to it
  util::set_memory_budget(before + paco::Agent::planned_bytes(c) + 1000);
  {
    paco::Agent ag(c);
    msg.clear();
    try {
      sac::Replay r(c.num_tasks, c.obs_dim, c.act_dim, 100000, 1);
    } catch (const util::Error& e) {
      msg = e.what();
    }
    CHECK(msg.find("not enough memory: the replay (99999 transitions)") == 0);
  }
  util::set_memory_budget(0);
  CHECK(util::memory_charged() == before);
}

// ---- the learner's arithmetic pinned across refactors

namespace {
// FNV-1a of every parameter, target, w, log alpha and the statistics of each of 3 updates of a
// small agent (update 2 on a batch with an exploding task: the maskout and w-reset path)
uint64_t update_hash(const paco::Config& c, int threads, int* num_reset = nullptr) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  paco::Agent ag(c);
  const sac::Batch b = random_batch(c, 80);
  sac::Batch hot = random_batch(c, 81);
  for (int r = 0; r < c.batch_per_task; ++r) hot.reward[r] = 1e5f;
  uint64_t h = util::fnv1a64(nullptr, 0);
  auto mix = [&h](const void* p, size_t n) { h = util::fnv1a64(p, n, h); };
  for (int i = 0; i < 3; ++i) {
    const paco::UpdateStats& s = ag.update(i == 1 ? hot : b);
    for (const paco::TaskStats& t : s.task) {
      const float f[6] = {t.critic_loss, t.actor_loss, t.alpha, t.entropy, t.q_mean, t.J};
      const uint8_t flags[3] = {t.extreme, t.masked, t.reset};
      mix(f, sizeof f);
      mix(flags, sizeof flags);
    }
    const int counts[3] = {s.num_extreme, s.num_masked, s.num_reset};
    mix(counts, sizeof counts);
    if (num_reset) *num_reset += s.num_reset;
  }
  const Snapshot sn = snap(ag);
  for (const std::vector<float>* v :
       {&sn.actor, &sn.critic0, &sn.critic1, &sn.target0, &sn.target1, &sn.w, &sn.log_alpha})
    mix(v->data(), v->size() * sizeof(float));
  if (ag.has_w()) {
    mix(ag.w_critic(), sizeof(float) * c.num_tasks * ag.w_cols());
    mix(ag.w_target(), sizeof(float) * c.num_tasks * ag.w_cols());
  }
  omp_set_num_threads(saved);
  return h;
}
}  // namespace

TEST_CASE("update: parameters after 3 updates are bit-identical to the recorded ones") {
  // The hashes were recorded with the update() of before its split into named steps (commit
  // a709c5b), so a refactor that changes any bit fails here. They depend on the kernels' ISA
  // (FMA contraction, vector widths) and on libm: recorded for the avx512 build of this project's
  // machine (Debian's glibc); other ISAs skip. 1, 2 and 3 threads must all give the same bits.
  struct Case {
    const char* name;
    paco::Config config;
  };
  std::vector<Case> cases;
  auto add = [&cases](const char* name, const char* preset) {
    paco::Config c = small_config(preset);
    c.hidden = 64;  // enough rows and columns for the tiled kernels and the chunked Adam steps
    cases.push_back({name, c});
    return &cases.back().config;
  };
  add("paco", "paco");
  {
    paco::Config* c = add("paco separate_w polyak_w", "paco");
    c->separate_w = c->polyak_w = true;
  }
  add("paco actor_sees_updated_critics", "paco")->actor_sees_updated_critics = true;
  add("mt-sac", "mt-sac");
  add("mh-sac", "mh-sac");
  add("single-task-sac", "single-task-sac");
  add("paco-actor-only", "paco-actor-only");
  add("paco-output-only", "paco-output-only");
  const std::string isa = nn::tile_gemm_isa();
  const std::map<std::string, std::vector<uint64_t>> recorded = {
      {"avx512",
       {0x9f8d8e0461fe9915ull, 0x6c95acb964b65243ull, 0x5dbca0b6e589239cull, 0x03a1f4bb961178fbull,
        0x540f4ef037a96b2dull, 0xf9f445fa09fdc00cull, 0xa9d3c662429a0d07ull,
        0xe896d8ff708ce4fbull}},
  };
  auto it = recorded.find(isa);
  const bool have = it != recorded.end() && it->second.size() == cases.size();
  for (size_t i = 0; i < cases.size(); ++i) {
    INFO(cases[i].name);
    int num_reset = 0;
    const uint64_t h1 = update_hash(cases[i].config, 1, &num_reset);
    if (i < 3) CHECK(num_reset > 0);  // PaCo's hashes cover the maskout and w-reset path
    CHECK(update_hash(cases[i].config, 2) == h1);
    CHECK(update_hash(cases[i].config, 3) == h1);
    const std::string got = util::fmt("0x%016llxull", (unsigned long long)h1);
    if (have) CHECK_MESSAGE(h1 == it->second[i], "hash now " << got);
    if (!have) MESSAGE(cases[i].name << ": " << got);
  }
  if (!have)
    MESSAGE("no recorded update hashes for the " << isa << " kernels: only thread-count checks");
}

// ---- the reference code's settings (preset paco-reference): log alpha cap, two-step losses

TEST_CASE("log_alpha_cap: log alpha never exceeds 0 after an update; without it, it does") {
  for (bool cap : {false, true}) {
    CAPTURE(cap);
    paco::Config c = small_config();
    c.target_entropy = 50;  // far above any entropy here: every alpha step raises log alpha
    c.alpha_lr = 0.05;
    c.log_alpha_cap = cap;
    paco::Agent ag(c);
    const sac::Batch b = random_batch(c, 90);
    float largest = -INFINITY;
    for (int i = 0; i < 10; ++i) {
      ag.update(b);
      for (int t = 0; t < c.num_tasks; ++t) largest = std::max(largest, ag.log_alpha()[t]);
      if (cap)
        for (int t = 0; t < c.num_tasks; ++t) CHECK(ag.log_alpha()[t] <= 0.f);
    }
    // capped: pinned at exactly 0 (it starts there and is pushed up); uncapped: well above
    if (cap) CHECK(largest == 0.f);
    if (!cap) CHECK(largest > 0.2f);
  }
}

namespace {
// one fresh agent's update on batch b with the given policy noise; the agent is kept for a look
struct OneUpdate {
  std::unique_ptr<paco::Agent> agent;
  int num_masked = 0;
  OneUpdate(const paco::Config& c, const sac::Batch& b, const std::vector<float>& eps_next,
            const std::vector<float>& eps_cur)
      : agent(std::make_unique<paco::Agent>(c)) {
    num_masked = agent->update(b, eps_next.data(), eps_cur.data()).num_masked;
  }
  std::vector<float> grads(nn::Mlp& net) { return flat(net.grads(), net.num_params()); }
};
std::vector<float> noise(const paco::Config& c, uint64_t seed) {
  std::vector<float> e((size_t)c.num_tasks * c.batch_per_task * c.act_dim);
  util::Rng r = util::Rng::stream(seed, "test-noise");
  for (auto& x : e) x = (float)r.normal();
  return e;
}
}  // namespace

TEST_CASE("actor_two_step: the actor grad is the mean of the one-step grads at s and at s'") {
  // one-step agents on (s -> s') and on (s' -> anything) with the noise the two-step agent uses
  // at s and at s': the two-step actor gradient is their mean, its critic gradient half of the
  // first one's (the critic loss at half weight); the same initial parameters in all three
  paco::Config one = small_config();
  paco::Config two = one;
  two.actor_two_step = true;
  const sac::Batch b = random_batch(one, 91);
  sac::Batch at_next = random_batch(one, 92);
  at_next.obs = b.next_obs;
  const std::vector<float> e_cur = noise(one, 1), e_next = noise(one, 2);
  OneUpdate a1(one, b, e_next, e_cur), a2(one, at_next, noise(one, 3), e_next),
      t2(two, b, e_next, e_cur);
  for (auto* u : {&a1, &a2, &t2}) REQUIRE(u->num_masked == 0);  // every row takes part
  const std::vector<float> g1 = a1.grads(a1.agent->actor()), g2 = a2.grads(a2.agent->actor());
  std::vector<float> mean(g1.size());
  for (size_t i = 0; i < g1.size(); ++i) mean[i] = 0.5f * (g1[i] + g2[i]);
  check_close("two-step actor grad", t2.agent->actor().grads(), mean, 1e-5, 1e-9);
  // the one-step actor grad is not that mean (the test can tell the two apart)
  double apart = 0;
  for (size_t i = 0; i < g1.size(); ++i)
    apart = std::max(apart, (double)std::fabs(g1[i] - mean[i]));
  CHECK(apart > 1e-4);
  for (int i = 0; i < 2; ++i) {
    std::vector<float> half = a1.grads(a1.agent->critic(i));
    for (float& x : half) x *= 0.5f;
    check_close("two-step critic grad", t2.agent->critic(i).grads(), half, 1e-6, 1e-12);
  }
}

TEST_CASE("actor_two_step: s' = s with the same noise gives the one-step actor step") {
  // both steps of every sequence the same state and action: the mean over 2N states equals the
  // one-step loss, so the actor's gradient and Adam step, and the alpha step, are the one-step ones
  paco::Config one = small_config();
  paco::Config two = one;
  two.actor_two_step = true;
  sac::Batch b = random_batch(one, 93);
  b.next_obs = b.obs;
  const std::vector<float> e = noise(one, 4);
  OneUpdate a(one, b, e, e), t(two, b, e, e);
  check_close("actor grad", t.agent->actor().grads(), a.grads(a.agent->actor()), 1e-5, 1e-9);
  check_stepped("actor params", t.agent->actor().params(),
                flat(a.agent->actor().params(), a.agent->actor().num_params()),
                a.grads(a.agent->actor()), one.actor_lr);
  check_close("log alpha", t.agent->log_alpha(), flat(a.agent->log_alpha(), one.num_tasks), 0,
              1e-7);
}

TEST_CASE("paco-reference: deterministic across threads, no allocation in update, planned bytes") {
  paco::Config ref;
  paco::apply_preset("paco-reference", &ref);
  CHECK(ref.actor_two_step);
  CHECK(ref.log_alpha_cap);
  CHECK(ref.log_alpha_floor);
  CHECK(ref.adam_tf_eps);
  CHECK(ref.adam_eps == 1e-7);
  CHECK(ref.alpha_lr == 1e-4);
  CHECK(ref.reset_beta == "uniform-normalised");
  CHECK(ref.target_entropy == doctest::Approx(4 * std::log(0.2)).epsilon(1e-15));
  paco::Config c = small_config("paco-reference");
  c.hidden = 64;
  const Snapshot s1 = run_updates(c, 4, 1);
  CHECK(identical(s1, run_updates(c, 4, 2)));
  CHECK(identical(s1, run_updates(c, 4, 3)));
  const size_t before = util::memory_charged();
  {
    paco::Agent ag(c);
    CHECK(util::memory_charged() - before == paco::Agent::planned_bytes(c));
    sac::Batch b = random_batch(c, 94), hot = b;
    for (int r = 0; r < c.batch_per_task; ++r) hot.reward[r] = 1e5f;  // maskout + reset path
    ag.update(b);
    const long news = g_news;
    ag.update(hot);
    ag.update(b);
    CHECK(g_news == news);
  }
  // and with the actor reading the updated critics
  c.actor_sees_updated_critics = true;
  CHECK(identical(run_updates(c, 3, 1), run_updates(c, 3, 2)));
}
