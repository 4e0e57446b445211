#include "paco/agent.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>

#include "nn/tile_gemm.h"
#include "sac/losses.h"
#include "util/error.h"
#include "util/memory.h"

namespace paco {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// the layer kinds of one net (L layers) under a layout; `critic` picks the critic column
std::vector<nn::LayerKind> layer_kinds(const std::string& layout, int L, bool critic) {
  using K = nn::LayerKind;
  std::vector<K> k(L, K::shared);
  if (layout == "ac-shared" || (layout == "actor-only" && !critic)) {
    std::fill(k.begin(), k.end(), K::compositional);
  } else if (layout == "output-only") {
    k.back() = K::compositional;
  } else if (layout == "multi-head") {
    k.back() = K::per_task;
  } else if (layout == "single-task") {
    std::fill(k.begin(), k.end(), K::per_task);
  }
  return k;
}

// every value finite (no NaN, no ±inf): the exponent bits are not all ones
bool all_finite(const float* p, size_t n) {
  uint32_t bad = 0;
#pragma omp simd reduction(| : bad)
  for (size_t i = 0; i < n; ++i) {
    uint32_t u;
    std::memcpy(&u, p + i, sizeof u);
    bad |= (u & 0x7f800000u) == 0x7f800000u;
  }
  return bad == 0;
}

// f(0) and f(1) for the twin critics: concurrently on two halves of the threads when there are
// two or more (each half runs the nets' inner OpenMP loops, so a critic pass has no barrier with
// the other's), one after the other otherwise. f(i) touches critic i's state only (except the
// actor step's shared chunks of Adam/Polyak work, see update()); the arithmetic is the same
// either way, so results do not depend on the thread count.
template <class F>
void for_both_critics(F&& f) {
  const int nt = omp_get_max_threads();
  if (nt < 2 || omp_in_parallel()) {
    f(0);
    f(1);
    return;
  }
  if (nt > 2 && omp_get_max_active_levels() < 2) omp_set_max_active_levels(2);
  std::exception_ptr err[2];
#pragma omp parallel num_threads(2)
  {
    // the runtime may grant one thread only (a thread limit): that one then runs both
    const int got = omp_get_num_threads(), me = omp_get_thread_num();
    omp_set_num_threads(got < 2 ? nt : me == 0 ? nt / 2 : nt - nt / 2);
    for (int i = me; i < 2; i += got) {
      try {
        f(i);
      } catch (...) {
        err[i] = std::current_exception();
      }
    }
  }
  for (auto& e : err)
    if (e) std::rethrow_exception(e);
}

nn::AdamConfig adam_cfg(const Config& c, double lr) {
  nn::AdamConfig a;
  a.lr = (float)lr;
  a.eps = (float)c.adam_eps;
  a.tf_eps = c.adam_tf_eps;
  return a;
}

// checkpoint sections: a tag, a float count, then the floats
const uint64_t kAgentMagic = 0x31304547414f4350ull;  // "PCOAGE01"
void put(std::ostream& out, const void* p, size_t n) {
  out.write(static_cast<const char*>(p), (std::streamsize)n);
  if (!out) util::fail("agent save: write failed");
}
void get(std::istream& in, void* p, size_t n) {
  in.read(static_cast<char*>(p), (std::streamsize)n);
  if ((size_t)in.gcount() != n)
    util::fail("agent load: stream ended early (truncated checkpoint?)");
}
void put_floats(std::ostream& out, const char* tag, const float* p, size_t n) {
  char t[8] = {0};
  std::memcpy(t, tag, std::min<size_t>(8, std::strlen(tag)));
  uint64_t cnt = n;
  put(out, t, 8);
  put(out, &cnt, 8);
  put(out, p, n * sizeof(float));
}
void get_floats(std::istream& in, const char* tag, float* p, size_t n) {
  char t[8] = {0}, want[8] = {0};
  std::memcpy(want, tag, std::min<size_t>(8, std::strlen(tag)));
  uint64_t cnt = 0;
  get(in, t, 8);
  get(in, &cnt, 8);
  if (std::memcmp(t, want, 8) != 0)
    util::fail("agent load: expected section '%.8s', found '%.8s'", want, t);
  if (cnt != n)
    util::fail(
        "agent load: section '%.8s' has %llu values, this agent needs %llu (config mismatch)", want,
        (unsigned long long)cnt, (unsigned long long)n);
  get(in, p, n * sizeof(float));
}
void put_adam(std::ostream& out, const char* tag, const nn::Adam& a) {
  put_floats(out, tag, a.m.data(), a.m.size());
  put_floats(out, tag, a.v.data(), a.v.size());
  put(out, &a.t, sizeof(a.t));
}
void get_adam(std::istream& in, const char* tag, nn::Adam* a) {
  get_floats(in, tag, a->m.data(), a->m.size());
  get_floats(in, tag, a->v.data(), a->v.size());
  get(in, &a->t, sizeof(a->t));
}

// the three nets' configs (actor obs -> 2A (mean | raw log-std), critics obs+act -> 1, their
// forward-only targets) and the input widths, for the constructor and planned_bytes
struct NetPlan {
  int actor_in = 0, critic_in = 0;
  nn::MlpConfig actor, critic, target;
};
NetPlan plan_nets(const Config& c) {
  NetPlan p;
  const int T = c.num_tasks, A = c.act_dim, L = c.hidden_layers + 1;
  const bool critic_onehot = c.append_task_id || c.layout == "actor-only";
  p.actor_in = c.obs_dim + (c.append_task_id ? T : 0);
  p.critic_in = c.obs_dim + (critic_onehot ? T : 0) + A;
  nn::MlpConfig& ac = p.actor;
  nn::MlpConfig& cc = p.critic;
  ac.dims.push_back(p.actor_in);
  cc.dims.push_back(p.critic_in);
  for (int l = 0; l < c.hidden_layers; ++l) {
    ac.dims.push_back(c.hidden);
    cc.dims.push_back(c.hidden);
  }
  ac.dims.push_back(2 * A);
  cc.dims.push_back(1);
  ac.kinds = layer_kinds(c.layout, L, false);
  cc.kinds = layer_kinds(c.layout, L, true);
  ac.K = cc.K = c.K;
  ac.T = cc.T = T;
  ac.max_rows = cc.max_rows = T * c.batch_per_task;
  // the actor runs s and s' together, the critics (s, a) and (s, a~pi): forward_pair
  ac.second_batch = cc.second_batch = true;
  ac.bf16 = cc.bf16 = c.precision == "bf16";
  p.target = cc;
  p.target.forward_only = true;  // targets never backprop: no gradient workspace
  p.target.second_batch = false;
  return p;
}

}  // namespace

size_t Agent::planned_bytes(const Config& cfg) {
  validate(cfg);
  const NetPlan p = plan_nets(cfg);
  const size_t T = cfg.num_tasks, A = cfg.act_dim, N = T * cfg.batch_per_task;
  // w has K columns when some layer is compositional, else one (as the constructor's init_w)
  bool uses_w = false;
  for (const nn::MlpConfig* m : {&p.actor, &p.critic})
    for (nn::LayerKind k : m->kinds) uses_w = uses_w || k == nn::LayerKind::compositional;
  const size_t Kw = uses_w ? (size_t)cfg.K : 1;
  // the five nets
  size_t bytes = nn::Mlp::planned_bytes(p.actor) + 2 * nn::Mlp::planned_bytes(p.critic) +
                 2 * nn::Mlp::planned_bytes(p.target);
  // Adam moments (m, v) of the actor, both critics, w (one or two) and alpha
  size_t floats = 2 * (nn::Mlp::planned_params(p.actor) + 2 * nn::Mlp::planned_params(p.critic) +
                       (cfg.separate_w ? 2 : 1) * T * Kw + T);
  // the update's workspace (the (N, ...) buffers of agent.h)
  floats += N * (2 * (size_t)p.actor_in + 3 * (size_t)p.critic_in);  // x_obs, x_next, x_*
  floats += 2 * N * ((size_t)p.critic_in + 1 + A);                   // sel_[i].x, dq, dx
  floats += 2 * N;                                                   // q_pi_
  floats += 5 * N * A + 2 * N * A;  // a_next, eps_next, eps_cur, a, da; dhead (N, 2A)
  floats += 9 * N;                  // logp, logp_next, y, q, dq, dlogp, row_mask
  return bytes + floats * sizeof(float);
}

Agent::Agent(const Config& cfg) : cfg_(cfg) {
  validate(cfg_);
  // fail here, in one line, when the learner cannot fit (before any buffer is touched)
  {
    const size_t need = planned_bytes(cfg_), used = util::memory_charged();
    const size_t budget = util::memory_budget();
    if (need > budget || used > budget - need)
      util::fail("not enough memory: this learner needs %.2f GiB, but of the %.2f GiB this "
                 "machine had available %.2f GiB are taken (by the replay, if it came first); "
                 "lower sac.hidden, sac.K, sac.batch_per_task or sac.replay_capacity",
                 need / 1073741824.0, budget / 1073741824.0, used / 1073741824.0);
  }
  T_ = cfg_.num_tasks;
  Bt_ = cfg_.batch_per_task;
  N_ = T_ * Bt_;
  A_ = cfg_.act_dim;
  obs_dim_ = cfg_.obs_dim;
  const int L = cfg_.hidden_layers + 1;

  // the nets
  const NetPlan plan = plan_nets(cfg_);
  actor_in_ = plan.actor_in;
  critic_in_ = plan.critic_in;
  actor_onehot_ = actor_in_ > obs_dim_;
  critic_onehot_ = critic_in_ > obs_dim_ + A_;
  actor_ = nn::Mlp(plan.actor);
  for (int i = 0; i < 2; ++i) {
    critic_[i] = nn::Mlp(plan.critic);
    target_[i] = nn::Mlp(plan.target);
  }
  K_w_ = (actor_.uses_w() || critic_[0].uses_w()) ? cfg_.K : 0;
  // a paired forward pays when some layer has per-task weights (shared ones are read once anyway)
  critic_pairs_ = false;
  critic_all_compositional_ = true;
  for (int l = 0; l < L; ++l) {
    const nn::LayerKind kind = critic_[0].layer_shape(l).kind;
    critic_pairs_ = critic_pairs_ || kind != nn::LayerKind::shared;
    critic_all_compositional_ = critic_all_compositional_ && kind == nn::LayerKind::compositional;
  }

  // initialisers of the reference (paco_reference.md §1.3): actor hidden xavier, heads truncated
  // normal gain 0.3; critic hidden U(+-1/sqrt(in)), output U(+-0.003); biases 0
  std::vector<nn::InitSpec> aw(L), cw(L), zb(L);
  for (int l = 0; l < L; ++l) {
    aw[l] = {nn::InitKind::xavier_uniform, 1.0f};
    cw[l] = {nn::InitKind::uniform_fan_in, 1.0f};
  }
  aw[L - 1] = {nn::InitKind::truncnormal_fan_in, 0.3f};
  cw[L - 1] = {nn::InitKind::uniform, 0.003f};
  util::Rng ra = util::Rng::stream(cfg_.seed, "init-actor");
  actor_.init(ra, aw, zb, cfg_.identical_init);
  for (int i = 0; i < 2; ++i) {
    util::Rng rc = util::Rng::stream(cfg_.seed, "init-critic", i);
    critic_[i].init(rc, cw, zb, cfg_.identical_init);
    std::memcpy(target_[i].params(), critic_[i].params(), sizeof(float) * critic_[i].num_params());
  }

  // w: N(0, 1) (reference) or one-hot (K = T); the critics' own draw if separate_w
  auto init_w = [&](std::vector<float>& w, int index) {
    w.assign((size_t)T_ * std::max(K_w_, 1), 0.f);
    if (K_w_ == 0) return;
    util::Rng rw = util::Rng::stream(cfg_.seed, "init-w", index);
    for (int t = 0; t < T_; ++t)
      for (int k = 0; k < K_w_; ++k)
        w[t * K_w_ + k] = cfg_.w_init == "onehot" ? (t == k ? 1.f : 0.f) : (float)rw.normal();
  };
  init_w(w_actor_, 0);
  dw_actor_.assign(w_actor_.size(), 0.f);
  if (separate()) {
    init_w(w_critic_, 1);
    dw_critic_.assign(w_critic_.size(), 0.f);
  }
  if (cfg_.polyak_w) w_target_ = separate() ? w_critic_ : w_actor_;
  log_alpha_.assign(T_, (float)cfg_.log_alpha_init);
  dlog_alpha_.assign(T_, 0.f);
  alpha_.assign(T_, 0.f);
  task_tmp_.assign(T_, 0.f);

  // optimisers
  actor_opt_ = nn::Adam(actor_.num_params(), adam_cfg(cfg_, cfg_.actor_lr));
  for (int i = 0; i < 2; ++i)
    critic_opt_[i] = nn::Adam(critic_[i].num_params(), adam_cfg(cfg_, cfg_.critic_lr));
  w_actor_opt_ = nn::Adam(w_actor_.size(), adam_cfg(cfg_, cfg_.w_lr));
  if (separate()) w_critic_opt_ = nn::Adam(w_critic_.size(), adam_cfg(cfg_, cfg_.w_lr));
  alpha_opt_ = nn::Adam(T_, adam_cfg(cfg_, cfg_.alpha_lr));

  head_cfg_.A = A_;
  head_cfg_.log_std_min = (float)cfg_.log_std_min;
  head_cfg_.log_std_max = (float)cfg_.log_std_max;
  head_cfg_.tanh_log_std = false;

  // workspace
  offset_.resize(T_ + 1);
  for (int t = 0; t <= T_; ++t) offset_[t] = t * Bt_;
  x_obs_.assign((size_t)N_ * actor_in_, 0.f);
  x_next_.assign((size_t)N_ * actor_in_, 0.f);
  x_critic_.assign((size_t)N_ * critic_in_, 0.f);
  x_target_.assign((size_t)N_ * critic_in_, 0.f);
  x_pi_.assign((size_t)N_ * critic_in_, 0.f);
  a_next_.assign((size_t)N_ * A_, 0.f);
  for (int i = 0; i < 2; ++i) {
    sel_[i].x.assign((size_t)N_ * critic_in_, 0.f);
    sel_[i].dq.assign(N_, 0.f);
    sel_[i].dx.assign((size_t)N_ * A_, 0.f);
    sel_[i].rows.assign(N_, 0);
    sel_[i].off.assign(T_ + 1, 0);
    dw_part_[i].assign(K_w_ > 0 ? (size_t)T_ * K_w_ : 0, 0.f);
    q_pi_[i].assign(N_, 0.f);
  }
  eps_next_.assign((size_t)N_ * A_, 0.f);
  eps_cur_.assign((size_t)N_ * A_, 0.f);
  a_.assign((size_t)N_ * A_, 0.f);
  da_.assign((size_t)N_ * A_, 0.f);
  dhead_.assign((size_t)N_ * 2 * A_, 0.f);
  for (auto* v : {&logp_, &logp_next_, &y_, &q_[0], &q_[1], &dq_[0], &dq_[1], &dlogp_, &row_mask_})
    v->assign(N_, 0.f);
  J_.assign(T_, 0.f);
  extreme_.assign(T_, 0);
  beta_.assign(T_, 0.0);
  stats_.task.resize(T_);

  rng_ = util::Rng::stream(cfg_.seed, "update-noise");
  reset_rng_ = util::Rng::stream(cfg_.seed, "w-reset");
}

float Agent::alpha_of(int t) const {
  float la = log_alpha_[t];
  if (cfg_.log_alpha_floor) la = std::max(la, -10.f);
  return std::exp(la);
}

void Agent::build_actor_input(const float* obs, const int* offset, float* out) const {
#pragma omp parallel for schedule(static) if (offset[T_] >= 256)
  for (int t = 0; t < T_; ++t)
    for (int r = offset[t]; r < offset[t + 1]; ++r) {
      float* o = out + (size_t)r * actor_in_;
      std::memcpy(o, obs + (size_t)r * obs_dim_, sizeof(float) * obs_dim_);
      if (actor_onehot_)
        for (int j = 0; j < T_; ++j) o[obs_dim_ + j] = j == t ? 1.f : 0.f;
    }
}

void Agent::build_critic_input(const float* obs, const float* a, const int* offset,
                               float* out) const {
  const int oh = critic_onehot_ ? T_ : 0;
#pragma omp parallel for schedule(static) if (offset[T_] >= 256)
  for (int t = 0; t < T_; ++t)
    for (int r = offset[t]; r < offset[t + 1]; ++r) {
      float* o = out + (size_t)r * critic_in_;
      std::memcpy(o, obs + (size_t)r * obs_dim_, sizeof(float) * obs_dim_);
      for (int j = 0; j < oh; ++j) o[obs_dim_ + j] = j == t ? 1.f : 0.f;
      std::memcpy(o + obs_dim_ + oh, a + (size_t)r * A_, sizeof(float) * A_);
    }
}

void Agent::act(const float* obs, const int* offset, bool deterministic, util::Rng* rng,
                float* actions) {
  const int B = offset[T_];
  if (B < 0 || B > N_) util::fail("act: %d rows exceed the agent's capacity %d", B, N_);
  // the actor's input, composed weights and forward (no gradient kept beyond the net's buffers)
  build_actor_input(obs, offset, x_obs_.data());
  if (!actor_composed_) {
    actor_.compose(w_actor_.data());
    actor_composed_ = true;
  }
  actor_.forward(offset, x_obs_.data());
  if (deterministic) {
    nn::tanh_gaussian_mode(head_cfg_, B, actor_.output(), actions);
    return;
  }
  for (int i = 0; i < B * A_; ++i) eps_cur_[i] = (float)rng->normal();
  nn::tanh_gaussian_sample(head_cfg_, B, actor_.output(), eps_cur_.data(), actions, nullptr);
}

bool Agent::state_finite(std::string* where) const {
  // (name, buffer, length) of each piece of the learner state, scanned in this order
  struct Piece {
    const char* name;
    const float* p;
    size_t n;
  };
  const Piece pieces[] = {
      {"actor params", actor_.params(), actor_.num_params()},
      {"critic 0 params", critic_[0].params(), critic_[0].num_params()},
      {"critic 1 params", critic_[1].params(), critic_[1].num_params()},
      {"target critic 0 params", target_[0].params(), target_[0].num_params()},
      {"target critic 1 params", target_[1].params(), target_[1].num_params()},
      {"actor Adam m", actor_opt_.m.data(), actor_opt_.m.size()},
      {"actor Adam v", actor_opt_.v.data(), actor_opt_.v.size()},
      {"critic 0 Adam m", critic_opt_[0].m.data(), critic_opt_[0].m.size()},
      {"critic 0 Adam v", critic_opt_[0].v.data(), critic_opt_[0].v.size()},
      {"critic 1 Adam m", critic_opt_[1].m.data(), critic_opt_[1].m.size()},
      {"critic 1 Adam v", critic_opt_[1].v.data(), critic_opt_[1].v.size()},
      {"w", w_actor_.data(), w_actor_.size()},
      {"critic w", w_critic_.data(), w_critic_.size()},
      {"target w", w_target_.data(), w_target_.size()},
      {"log alpha", log_alpha_.data(), log_alpha_.size()},
  };
  for (const Piece& c : pieces)
    if (!all_finite(c.p, c.n)) {
      if (where) *where = c.name;
      return false;
    }
  return true;
}

const UpdateStats& Agent::update(const sac::Batch& b, const float* eps_next, const float* eps_cur) {
  if (b.num_tasks != T_ || b.rows_per_task != Bt_ || b.obs_dim != obs_dim_ || b.act_dim != A_)
    util::fail(
        "update: batch is %d tasks x %d rows (obs %d, act %d), the agent needs %d x %d "
        "(obs %d, act %d)",
        b.num_tasks, b.rows_per_task, b.obs_dim, b.act_dim, T_, Bt_, obs_dim_, A_);
  // a non-finite value in the batch would poison every shared parameter: refuse it (a branch-free
  // scan first; the row is looked for only when it fails)
  const bool batch_finite =
      all_finite(b.obs.data(), b.obs.size()) && all_finite(b.next_obs.data(), b.next_obs.size()) &&
      all_finite(b.act.data(), b.act.size()) && all_finite(b.reward.data(), b.reward.size()) &&
      all_finite(b.terminal.data(), b.terminal.size());
  for (int r = 0; r < N_ && !batch_finite; ++r) {
    bool ok = std::isfinite(b.reward[r]) && std::isfinite(b.terminal[r]);
    for (int j = 0; j < obs_dim_; ++j)
      ok = ok && std::isfinite(b.obs[(size_t)r * obs_dim_ + j]) &&
           std::isfinite(b.next_obs[(size_t)r * obs_dim_ + j]);
    for (int j = 0; j < A_; ++j) ok = ok && std::isfinite(b.act[(size_t)r * A_ + j]);
    if (!ok) util::fail("update: batch row %d (task %d) has a non-finite value", r, r / Bt_);
  }
  const auto t_start = Clock::now();
  const int* off = offset_.data();
  const float gamma = (float)cfg_.gamma;
  float* wa = w_actor_.data();
  float* wc = w_critic();
  float* wt = w_target();

  // policy noise for both passes (unless given): two streams keyed by two draws of the update
  // stream, filled side by side (the same numbers on any thread count)
  const uint64_t noise_key[2] = {rng_.next(), rng_.next()};
  float* noise[2] = {eps_next_.data(), eps_cur_.data()};
  const float* given[2] = {eps_next, eps_cur};
#pragma omp parallel for schedule(static)
  for (int h = 0; h < 2; ++h) {
    if (given[h]) {
      std::memcpy(noise[h], given[h], sizeof(float) * N_ * A_);
    } else {
      util::Rng r = util::Rng::stream(noise_key[h], "policy noise");
      r.normal_fill(noise[h], (size_t)N_ * A_);
    }
  }

  // inputs and composed weights of every net (the twin critics and their targets side by side)
  auto t0 = Clock::now();
  build_actor_input(b.obs.data(), off, x_obs_.data());
  build_actor_input(b.next_obs.data(), off, x_next_.data());
  // the actor is composed already when act() ran since the last update changed it (the trainer
  // acts once per vector step, then updates): composing is memory-bound, so do it once
  if (!actor_composed_) actor_.compose(wa);
  actor_composed_ = true;
  for_both_critics([&](int i) {
    critic_[i].compose(wc);
    target_[i].compose(wt);
  });
  times_.compose = ms_since(t0);

  // ---- critic step
  t0 = Clock::now();
  // the actor on s (the actor step's a; its activations stay for the actor's backward) and on s'
  // (the TD target's a') in one pass. Neither depends on the critic step.
  actor_.forward_pair(off, x_obs_.data(), off, x_next_.data());
  nn::tanh_gaussian_sample(head_cfg_, N_, actor_.output2(), eps_next_.data(), a_next_.data(),
                           logp_next_.data());
  nn::tanh_gaussian_sample(head_cfg_, N_, actor_.output(), eps_cur_.data(), a_.data(),
                           logp_.data());
  build_critic_input(b.next_obs.data(), a_next_.data(), off, x_target_.data());
  build_critic_input(b.obs.data(), b.act.data(), off, x_critic_.data());
  build_critic_input(b.obs.data(), a_.data(), off, x_pi_.data());
  // target critics on (s', a') and critics on the batch (s, a) and, unless the actor step is to
  // see the updated critics (or every critic layer is shared), on (s, a~pi) in the same pass
  const bool pi_now = !cfg_.actor_sees_updated_critics && critic_pairs_;
  for_both_critics([&](int i) {
    target_[i].forward(off, x_target_.data());
    if (pi_now) {
      critic_[i].forward_pair(off, x_critic_.data(), off, x_pi_.data());
      std::memcpy(q_pi_[i].data(), critic_[i].output2(), sizeof(float) * N_);
    } else {
      critic_[i].forward(off, x_critic_.data());
    }
    std::memcpy(q_[i].data(), critic_[i].output(), sizeof(float) * N_);
  });
  // TD target y = r + gamma (1 - term) (min target q(s', a') - alpha log pi(a'|s'))
  for (int t = 0; t < T_; ++t) alpha_[t] = alpha_of(t);
  sac::td_target(T_, off, b.reward.data(), b.terminal.data(), target_[0].output(),
                 target_[1].output(), logp_next_.data(), alpha_.data(), gamma, y_.data());
  // the entropy part of the maskout statistic: mean alpha_t log pi(a'|s')
  for (int t = 0; t < T_; ++t) {
    double ent = 0;
    for (int r = off[t]; r < off[t + 1]; ++r) ent += (double)alpha_[t] * logp_next_[r];
    J_[t] = (float)(ent / Bt_);
  }
  // the maskout statistic J_t = 1/2 critic term + entropy term, then the masks
  for (int t = 0; t < T_; ++t) {
    double c = 0, qm = 0;
    for (int r = off[t]; r < off[t + 1]; ++r) {
      const double d0 = (double)q_[0][r] - y_[r], d1 = (double)q_[1][r] - y_[r];
      c += d0 * d0 + d1 * d1;
      qm += q_[0][r];
    }
    stats_.task[t].q_mean = (float)(qm / Bt_);
    J_[t] += (float)(0.5 * c / Bt_);
  }
  const int n_extreme = mark_extreme(J_.data(), T_, cfg_.loss_threshold, extreme_.data());
  int n_masked = 0;
  for (int t = 0; t < T_; ++t) {
    const bool masked = cfg_.maskout && extreme_[t];
    n_masked += masked;
    for (int r = off[t]; r < off[t + 1]; ++r) row_mask_[r] = masked ? 0.f : 1.f;
  }
  // critic loss and its gradient wrt q0, q1
  sac::critic_loss(T_, off, q_[0].data(), q_[1].data(), y_.data(), row_mask_.data(), dq_[0].data(),
                   dq_[1].data(), task_tmp_.data());
  for (int t = 0; t < T_; ++t) stats_.task[t].critic_loss = task_tmp_[t];
  // each critic's backward (its dw into its own buffer); with actor_sees_updated_critics, then its
  // Adam step and a recompose; then the critic on (s, a~pi) for the actor step unless paired
  const bool learn_wc = cfg_.learn_w && K_w_ > 0;
  for_both_critics([&](int i) {
    std::fill(dw_part_[i].begin(), dw_part_[i].end(), 0.f);
    nn::MlpGrads g;
    g.params = true;
    g.accumulate = false;
    g.dw = critic_[i].uses_w() && learn_wc ? dw_part_[i].data() : nullptr;
    critic_[i].backward(off, x_critic_.data(), dq_[i].data(), wc, g);
    if (cfg_.actor_sees_updated_critics) {
      critic_opt_[i].step(critic_[i].params(), critic_[i].grads());
      critic_[i].compose(wc);
    }
    if (!pi_now) {
      critic_[i].forward(off, x_pi_.data());
      std::memcpy(q_pi_[i].data(), critic_[i].output(), sizeof(float) * N_);
    }
  });
  // the critics' w grads: critic 0's then critic 1's, a fixed order
  std::fill(dw_actor_.begin(), dw_actor_.end(), 0.f);
  std::fill(dw_critic_.begin(), dw_critic_.end(), 0.f);
  if (learn_wc) {
    float* dwc = separate() ? dw_critic_.data() : dw_actor_.data();
    for (size_t j = 0; j < dw_part_[0].size(); ++j) dwc[j] = dw_part_[0][j] + dw_part_[1][j];
  }
  times_.critic = ms_since(t0);

  // ---- actor step: gradient through the critics into the action only
  t0 = Clock::now();
  // actor loss (min Q: only the smaller critic gets the gradient) and the alpha loss
  sac::actor_loss(T_, off, q_pi_[0].data(), q_pi_[1].data(), logp_.data(), alpha_.data(),
                  row_mask_.data(), dq_[0].data(), dq_[1].data(), dlogp_.data(), task_tmp_.data());
  sac::alpha_loss(T_, off, logp_.data(), log_alpha_.data(), (float)cfg_.target_entropy,
                  dlog_alpha_.data());
  for (int t = 0; t < T_; ++t) {
    double lp = 0;
    for (int r = off[t]; r < off[t + 1]; ++r) lp += logp_[r];
    stats_.task[t].actor_loss = task_tmp_[t];
    stats_.task[t].entropy = (float)(-lp / Bt_);
    stats_.task[t].alpha = alpha_[t];
  }
  // dL/da = sum over the critics of dq_i * dq_i/da (critic parameters get no gradient). A row's
  // gradient flows through the smaller critic only (the other's dq is exactly 0), so each critic
  // back-propagates just the rows it won, gathered per task group: half the GEMM work, the same
  // result (a zero dq row would contribute exact zeros). Only the action columns of the input
  // grad. The two critics write disjoint rows of da. Then (single-snapshot ordering) the critics
  // take their Adam step, now that the actor step has read them.
  std::fill(da_.begin(), da_.end(), 0.f);
  const int a_col = critic_in_ - A_;
  // each gathered group is padded to whole vectors with zero-dq rows (exact zeros; the input grad
  // runs its GEMM with the rows as the vector dimension), when every padded group still fits
  const int pad = Bt_ % nn::tg_lanes() == 0 ? nn::tg_lanes() : 1;
  // Both critics' Adam steps and Polyak averages, as chunks shared by the two threads (each takes
  // the next chunk once its selection is done, so the one with fewer rows does more), when the
  // backward of the selection reads no critic parameter (every layer compositional: it reads the
  // composed weights) and each critic has one thread. Elementwise: the same bits in any split.
  const float tau = (float)cfg_.tau, keep = 1.f - tau;
  const bool pool_steps = critic_all_compositional_ && omp_get_max_threads() == 2 &&
                          !omp_in_parallel() && !cfg_.actor_sees_updated_critics;
  constexpr long kStepChunk = 32768;
  const long np = (long)critic_[0].num_params();
  const long chunks_per = (np + kStepChunk - 1) / kStepChunk;
  std::atomic<long> next_chunk{0};
  if (pool_steps)
    for (int i = 0; i < 2; ++i) critic_opt_[i].begin_step();
  auto step_chunk = [&](int i, long b, long e) {
    critic_opt_[i].step_range(critic_[i].params(), critic_[i].grads(), (size_t)b, (size_t)(e - b));
    float* pt = target_[i].params();
    const float* p = critic_[i].params();
    for (long j = b; j < e; ++j) pt[j] = keep * pt[j] + tau * p[j];
  };
  for_both_critics([&](int i) {
    Selection& sel = sel_[i];
    int n = 0;
    sel.off[0] = 0;
    for (int t = 0; t < T_; ++t) {
      for (int r = off[t]; r < off[t + 1]; ++r) {
        if (dq_[i][r] == 0.f) continue;
        sel.rows[n] = r;
        sel.dq[n] = dq_[i][r];
        std::memcpy(&sel.x[(size_t)n * critic_in_], &x_pi_[(size_t)r * critic_in_],
                    sizeof(float) * critic_in_);
        ++n;
      }
      while ((n - sel.off[t]) % pad != 0) {
        sel.rows[n] = -1;
        sel.dq[n] = 0.f;
        std::fill_n(&sel.x[(size_t)n * critic_in_], critic_in_, 0.f);
        ++n;
      }
      sel.off[t + 1] = n;
    }
    if (n > 0) {
      critic_[i].keep_rows(sel.rows.data(), n, pi_now);  // (s, a~pi): the pair's second batch
      nn::MlpGrads g;
      g.params = false;
      g.dw = nullptr;
      g.dx = sel.dx.data();
      g.dx_col0 = a_col;
      critic_[i].backward(sel.off.data(), sel.x.data(), sel.dq.data(), wc, g);
      for (int j = 0; j < n; ++j)
        if (sel.rows[j] >= 0)
          for (int c = 0; c < A_; ++c)
            da_[(size_t)sel.rows[j] * A_ + c] = sel.dx[(size_t)j * A_ + c];
    }
    // then, on the same threads, the Adam steps (the actor step has read the critics: single
    // snapshot) and the targets' Polyak averages: memory-bound work that fills the time the
    // other critic's (larger) selection takes
    if (pool_steps) {
      for (long c; (c = next_chunk.fetch_add(1)) < 2 * chunks_per;) {
        const int j = (int)(c / chunks_per);
        const long b = c % chunks_per * kStepChunk;
        step_chunk(j, b, std::min(np, b + kStepChunk));
      }
      return;
    }
    if (!cfg_.actor_sees_updated_critics)
      critic_opt_[i].step(critic_[i].params(), critic_[i].grads());
    float* pt = target_[i].params();
    const float* p = critic_[i].params();
#pragma omp parallel for schedule(static)
    for (long j = 0; j < np; ++j) pt[j] = keep * pt[j] + tau * p[j];
  });
  // through the tanh-Gaussian head and the actor (its activations are those of the s pass)
  nn::tanh_gaussian_backward(head_cfg_, N_, actor_.output(), eps_cur_.data(), da_.data(),
                             dlogp_.data(), dhead_.data());
  {
    nn::MlpGrads g;
    g.params = true;
    g.accumulate = false;
    g.dw = cfg_.learn_w && actor_.uses_w() ? dw_actor_.data() : nullptr;
    actor_.backward(off, x_obs_.data(), dhead_.data(), wa, g);
  }
  actor_opt_.step(actor_.params(), actor_.grads());
  // w: one Adam step on the rows of the tasks that took part
  if (cfg_.learn_w && K_w_ > 0) {
    auto step_w = [&](nn::Adam& opt, float* w, const float* dw) {
      opt.begin_step();
      for (int t = 0; t < T_; ++t)
        if (!(cfg_.maskout && extreme_[t])) opt.step_range(w, dw, (size_t)t * K_w_, K_w_);
    };
    step_w(w_actor_opt_, wa, dw_actor_.data());
    if (separate()) step_w(w_critic_opt_, w_critic_.data(), dw_critic_.data());
  }
  times_.actor = ms_since(t0);

  // ---- alpha step (per task; masked tasks take no step)
  t0 = Clock::now();
  alpha_opt_.begin_step();
  for (int t = 0; t < T_; ++t) {
    if (cfg_.maskout && extreme_[t]) continue;
    alpha_opt_.step_range(log_alpha_.data(), dlog_alpha_.data(), t, 1);
    if (cfg_.log_alpha_cap) log_alpha_[t] = std::min(log_alpha_[t], 0.f);
  }
  times_.alpha = ms_since(t0);

  // ---- the target w copy if configured (the target critics' Polyak step ran in the actor step)
  t0 = Clock::now();
  if (cfg_.polyak_w)
    for (size_t j = 0; j < w_target_.size(); ++j) w_target_[j] = keep * w_target_[j] + tau * wc[j];
  times_.target = ms_since(t0);

  // ---- w-reset of the masked tasks (after the optimiser steps)
  t0 = Clock::now();
  ResetOutcome ro;
  if (cfg_.reset && n_extreme > 0 && K_w_ > 0) {
    const ResetBeta kind = parse_reset_beta(cfg_.reset_beta.c_str());
    util::Rng same = reset_rng_;  // separate_w: the critics' w uses the same beta draws
    ro = reset_extreme_w(wa, T_, K_w_, extreme_.data(), kind, &reset_rng_, beta_.data());
    if (separate())
      reset_extreme_w(w_critic_.data(), T_, K_w_, extreme_.data(), kind, &same, beta_.data());
    if (ro.num_reset > 0) {
      for (int t = 0; t < T_; ++t) {
        if (!extreme_[t]) continue;
        if (cfg_.polyak_w) std::memcpy(&w_target_[t * K_w_], &wc[t * K_w_], sizeof(float) * K_w_);
        if (cfg_.reset_adam) {
          w_actor_opt_.reset_range((size_t)t * K_w_, K_w_);
          if (separate()) w_critic_opt_.reset_range((size_t)t * K_w_, K_w_);
        }
      }
    }
  }
  times_.reset = ms_since(t0);
  actor_composed_ = false;

  // ---- statistics
  ++updates_;
  stats_.num_extreme = n_extreme;
  stats_.num_masked = n_masked;
  stats_.num_reset = ro.num_reset;
  stats_.all_exploded = n_extreme == T_;
  stats_.stop_relaunch = cfg_.stop_relaunch && n_extreme > 0;
  stats_.update_index = updates_;
  for (int t = 0; t < T_; ++t) {
    TaskStats& s = stats_.task[t];
    s.J = J_[t];
    s.extreme = extreme_[t] != 0;
    s.masked = cfg_.maskout && extreme_[t];
    s.reset = cfg_.reset && extreme_[t] && ro.num_reset > 0;
  }
  times_.total = ms_since(t_start);
  return stats_;
}

double Agent::gemm_flops_per_update() const {
  const double fa = actor_.forward_flops(N_), fc = critic_[0].forward_flops(N_);
  // critic step: actor fwd, 2 target fwd, 2 critic fwd, 2 critic bwd (params)
  double f = fa + 2 * fc + 2 * fc + 2 * critic_[0].backward_flops(N_, true, false);
  // actor step: actor fwd, 2 critic fwd, the input grad (action columns) of each row through its
  // smaller critic (N rows over both; fewer when tasks are masked), actor bwd (params)
  f += fa + 2 * fc + critic_[0].backward_flops(N_, false, true, critic_in_ - A_) +
       actor_.backward_flops(N_, true, false);
  return f;
}

void Agent::save(std::ostream& out) const {
  put(out, &kAgentMagic, sizeof(kAgentMagic));
  int32_t shape[4] = {T_, Bt_, K_w_, (int32_t)actor_.num_params()};
  put(out, shape, sizeof(shape));
  put(out, &updates_, sizeof(updates_));
  put_floats(out, "actor", actor_.params(), actor_.num_params());
  put_adam(out, "actoradm", actor_opt_);
  for (int i = 0; i < 2; ++i) {
    put_floats(out, "critic", critic_[i].params(), critic_[i].num_params());
    put_adam(out, "critadm", critic_opt_[i]);
    put_floats(out, "target", target_[i].params(), target_[i].num_params());
  }
  put_floats(out, "w", w_actor_.data(), w_actor_.size());
  put_adam(out, "wadam", w_actor_opt_);
  if (separate()) {
    put_floats(out, "wcritic", w_critic_.data(), w_critic_.size());
    put_adam(out, "wcadam", w_critic_opt_);
  }
  if (cfg_.polyak_w) put_floats(out, "wtarget", w_target_.data(), w_target_.size());
  put_floats(out, "logalpha", log_alpha_.data(), log_alpha_.size());
  put_adam(out, "alphaadm", alpha_opt_);
  put(out, rng_.s, sizeof(rng_.s));
  put(out, reset_rng_.s, sizeof(reset_rng_.s));
}

void Agent::load(std::istream& in) {
  uint64_t magic = 0;
  get(in, &magic, sizeof(magic));
  if (magic != kAgentMagic) util::fail("agent load: not an agent section (bad magic)");
  int32_t shape[4];
  get(in, shape, sizeof(shape));
  if (shape[0] != T_ || shape[1] != Bt_ || shape[2] != K_w_ ||
      shape[3] != (int32_t)actor_.num_params())
    util::fail(
        "agent load: saved agent has tasks=%d batch_per_task=%d K=%d actor params=%d, this "
        "config has %d/%d/%d/%d",
        shape[0], shape[1], shape[2], shape[3], T_, Bt_, K_w_, (int)actor_.num_params());
  get(in, &updates_, sizeof(updates_));
  get_floats(in, "actor", actor_.params(), actor_.num_params());
  get_adam(in, "actoradm", &actor_opt_);
  for (int i = 0; i < 2; ++i) {
    get_floats(in, "critic", critic_[i].params(), critic_[i].num_params());
    get_adam(in, "critadm", &critic_opt_[i]);
    get_floats(in, "target", target_[i].params(), target_[i].num_params());
  }
  get_floats(in, "w", w_actor_.data(), w_actor_.size());
  get_adam(in, "wadam", &w_actor_opt_);
  if (separate()) {
    get_floats(in, "wcritic", w_critic_.data(), w_critic_.size());
    get_adam(in, "wcadam", &w_critic_opt_);
  }
  if (cfg_.polyak_w) get_floats(in, "wtarget", w_target_.data(), w_target_.size());
  get_floats(in, "logalpha", log_alpha_.data(), log_alpha_.size());
  get_adam(in, "alphaadm", &alpha_opt_);
  get(in, rng_.s, sizeof(rng_.s));
  get(in, reset_rng_.s, sizeof(reset_rng_.s));
  actor_composed_ = false;
}

}  // namespace paco
