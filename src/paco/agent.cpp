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
#include "paco/w_normalize.h"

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

// The twin critics' thread split: f(0) and f(1) concurrently on two halves of the threads when
// there are two or more (each half runs the nets' inner OpenMP loops, so a critic pass has no
// barrier with the other's), one after the other otherwise. f(i) touches critic i's state only
// (except the shared chunks of Adam/Polyak work of action_grads_and_critic_steps); the
// arithmetic is the same either way, so results do not depend on the thread count.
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

// checkpoint layout: a magic, the shape, the update count, then every buffer as a counted array
const uint64_t kAgentMagic = 0x32304547414f4350ull;  // "PCOAGE02"
void put_adam(util::ByteWriter& out, const nn::Adam& adam) {
  out.put_array(adam.m.data(), adam.m.size());
  out.put_array(adam.v.data(), adam.v.size());
  out.put(adam.t);
}
void get_adam(util::ByteReader& in, nn::Adam* adam) {
  in.get_array(adam->m.data(), adam->m.size());
  in.get_array(adam->v.data(), adam->v.size());
  adam->t = in.get<int64_t>();
}
void put_net(util::ByteWriter& out, const nn::Mlp& net) {
  out.put_array(net.params(), net.num_params());
}
void get_net(util::ByteReader& in, nn::Mlp* net) { in.get_array(net->params(), net->num_params()); }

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
  // actor_in_obs, actor_in_next; critic_in_batch, critic_in_next, critic_in_pi
  floats += N * (2 * (size_t)p.actor_in + 3 * (size_t)p.critic_in);
  floats += 2 * N * ((size_t)p.critic_in + 1 + A);  // smaller_critic_rows_: input, dq, daction
  floats += 2 * N;                                  // q_pi_
  // action_next, noise_next, noise_cur, action_pi, daction; dhead (N, 2A)
  floats += 5 * N * A + 2 * N * A;
  floats += 9 * N;  // logp_pi, logp_next, td_target, q_batch, dq, dlogp, row_mask
  // actor_two_step: q_next_pi, dq_next, dlogp_next; daction_next, dhead_next (N, 2A)
  if (cfg.actor_two_step) floats += 5 * N + 3 * N * A;
  return bytes + floats * sizeof(float);
}

Agent::Agent(const Config& cfg) : config_(cfg) {
  validate(config_);
  // fail here, in one line, when the learner cannot fit (before any buffer is touched)
  {
    const size_t need = planned_bytes(config_), used = util::memory_charged();
    const size_t budget = util::memory_budget();
    if (need > budget || used > budget - need)
      util::fail(
          "not enough memory: this learner needs %.2f GiB, but of the %.2f GiB this "
          "machine had available %.2f GiB are taken (by the replay, if it came first); "
          "lower sac.hidden, sac.K, sac.batch_per_task or sac.replay_capacity",
          need / 1073741824.0, budget / 1073741824.0, used / 1073741824.0);
  }
  num_tasks_ = config_.num_tasks;
  rows_per_task_ = config_.batch_per_task;
  batch_rows_ = num_tasks_ * rows_per_task_;
  act_dim_ = config_.act_dim;
  obs_dim_ = config_.obs_dim;
  const int L = config_.hidden_layers + 1;

  // the nets
  const NetPlan plan = plan_nets(config_);
  actor_in_width_ = plan.actor_in;
  critic_in_width_ = plan.critic_in;
  actor_onehot_ = actor_in_width_ > obs_dim_;
  critic_onehot_ = critic_in_width_ > obs_dim_ + act_dim_;
  actor_ = nn::Mlp(plan.actor);
  for (int i = 0; i < 2; ++i) {
    critic_[i] = nn::Mlp(plan.critic);
    target_[i] = nn::Mlp(plan.target);
  }
  w_cols_ = (actor_.uses_w() || critic_[0].uses_w()) ? config_.K : 0;
  // a paired forward pays when some layer has per-task weights (shared ones are read once anyway)
  pair_critic_passes_ = false;
  critic_all_compositional_ = true;
  for (int l = 0; l < L; ++l) {
    const nn::LayerKind kind = critic_[0].layer_shape(l).kind;
    pair_critic_passes_ = pair_critic_passes_ || kind != nn::LayerKind::shared;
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
  util::Rng ra = util::Rng::stream(config_.seed, "init-actor");
  actor_.init(ra, aw, zb, config_.identical_init);
  for (int i = 0; i < 2; ++i) {
    util::Rng rc = util::Rng::stream(config_.seed, "init-critic", i);
    critic_[i].init(rc, cw, zb, config_.identical_init);
    std::memcpy(target_[i].params(), critic_[i].params(), sizeof(float) * critic_[i].num_params());
  }

  // w: N(0, 1) (reference) or one-hot (K = T); the critics' own draw if separate_w
  auto init_w = [&](std::vector<float>& w, int index) {
    w.assign((size_t)num_tasks_ * std::max(w_cols_, 1), 0.f);
    if (w_cols_ == 0) return;
    util::Rng rw = util::Rng::stream(config_.seed, "init-w", index);
    for (int t = 0; t < num_tasks_; ++t)
      for (int k = 0; k < w_cols_; ++k)
        w[t * w_cols_ + k] = config_.w_init == "onehot" ? (t == k ? 1.f : 0.f) : (float)rw.normal();
  };
  init_w(w_actor_, 0);
  dw_actor_.assign(w_actor_.size(), 0.f);
  if (separate()) {
    init_w(w_critic_, 1);
    dw_critic_.assign(w_critic_.size(), 0.f);
  }
  if (config_.polyak_w) w_target_ = separate() ? w_critic_ : w_actor_;
  if (config_.w_normalize) {
    w_unit_.assign(w_actor_.size(), 0.f);
    w_norm_.assign(num_tasks_, 0.f);
  }
  // frozen sets: the ranges of each net's parameters that still learn (the sets past
  // frozen_sets of every compositional layer; other layers are frozen whole)
  auto trainable_ranges = [&](const nn::Mlp& net) {
    std::vector<ParamRange> r;
    const size_t F = (size_t)config_.frozen_sets;
    for (int l = 0; l < net.num_layers(); ++l) {
      const nn::CompLinearShape& sh = net.layer_shape(l);
      if (sh.kind != nn::LayerKind::compositional || (size_t)sh.K <= F) continue;
      const size_t phi = net.layer_phi(l) - net.params(), phib = net.layer_phib(l) - net.params();
      r.push_back({phi + F * sh.in * sh.out, (sh.K - F) * sh.in * sh.out});
      r.push_back({phib + F * sh.out, (sh.K - F) * sh.out});
    }
    return r;
  };
  if (config_.frozen_sets > 0) {
    actor_trainable_ = trainable_ranges(actor_);
    critic_trainable_ = trainable_ranges(critic_[0]);
  }
  log_alpha_.assign(num_tasks_, (float)config_.log_alpha_init);
  dlog_alpha_.assign(num_tasks_, 0.f);
  alpha_.assign(num_tasks_, 0.f);
  task_loss_.assign(num_tasks_, 0.f);

  // optimisers
  actor_adam_ = nn::Adam(actor_.num_params(), adam_cfg(config_, config_.actor_lr));
  for (int i = 0; i < 2; ++i)
    critic_adam_[i] = nn::Adam(critic_[i].num_params(), adam_cfg(config_, config_.critic_lr));
  w_actor_adam_ = nn::Adam(w_actor_.size(), adam_cfg(config_, config_.w_lr));
  if (separate()) w_critic_adam_ = nn::Adam(w_critic_.size(), adam_cfg(config_, config_.w_lr));
  alpha_adam_ = nn::Adam(num_tasks_, adam_cfg(config_, config_.alpha_lr));

  head_config_.A = act_dim_;
  head_config_.log_std_min = (float)config_.log_std_min;
  head_config_.log_std_max = (float)config_.log_std_max;
  head_config_.tanh_log_std = false;

  // workspace
  batch_offset_.resize(num_tasks_ + 1);
  for (int t = 0; t <= num_tasks_; ++t) batch_offset_[t] = t * rows_per_task_;
  actor_in_obs_.assign((size_t)batch_rows_ * actor_in_width_, 0.f);
  actor_in_next_.assign((size_t)batch_rows_ * actor_in_width_, 0.f);
  critic_in_batch_.assign((size_t)batch_rows_ * critic_in_width_, 0.f);
  critic_in_next_.assign((size_t)batch_rows_ * critic_in_width_, 0.f);
  critic_in_pi_.assign((size_t)batch_rows_ * critic_in_width_, 0.f);
  action_next_.assign((size_t)batch_rows_ * act_dim_, 0.f);
  for (int i = 0; i < 2; ++i) {
    RowSelection& sel = smaller_critic_rows_[i];
    sel.input.assign((size_t)batch_rows_ * critic_in_width_, 0.f);
    sel.dq.assign(batch_rows_, 0.f);
    sel.daction.assign((size_t)batch_rows_ * act_dim_, 0.f);
    sel.rows.assign(batch_rows_, 0);
    sel.offset.assign(num_tasks_ + 1, 0);
    dw_per_critic_[i].assign(w_cols_ > 0 ? (size_t)num_tasks_ * w_cols_ : 0, 0.f);
    q_pi_[i].assign(batch_rows_, 0.f);
  }
  noise_next_.assign((size_t)batch_rows_ * act_dim_, 0.f);
  noise_cur_.assign((size_t)batch_rows_ * act_dim_, 0.f);
  action_pi_.assign((size_t)batch_rows_ * act_dim_, 0.f);
  daction_.assign((size_t)batch_rows_ * act_dim_, 0.f);
  dhead_.assign((size_t)batch_rows_ * 2 * act_dim_, 0.f);
  for (auto* v : {&logp_pi_, &logp_next_, &td_target_, &q_batch_[0], &q_batch_[1], &dq_[0], &dq_[1],
                  &dlogp_, &row_mask_})
    v->assign(batch_rows_, 0.f);
  if (config_.actor_two_step) {
    for (int i = 0; i < 2; ++i) {
      q_next_pi_[i].assign(batch_rows_, 0.f);
      dq_next_[i].assign(batch_rows_, 0.f);
    }
    dlogp_next_.assign(batch_rows_, 0.f);
    daction_next_.assign((size_t)batch_rows_ * act_dim_, 0.f);
    dhead_next_.assign((size_t)batch_rows_ * 2 * act_dim_, 0.f);
    all_rows_.resize(batch_rows_);
    for (int r = 0; r < batch_rows_; ++r) all_rows_[r] = r;
    dlog_alpha_next_.assign(num_tasks_, 0.f);
    task_loss_next_.assign(num_tasks_, 0.f);
  }
  task_J_.assign(num_tasks_, 0.f);
  task_extreme_.assign(num_tasks_, 0);
  reset_beta_.assign(num_tasks_, 0.0);
  stats_.task.resize(num_tasks_);

  noise_rng_ = util::Rng::stream(config_.seed, "update-noise");
  reset_rng_ = util::Rng::stream(config_.seed, "w-reset");
}

float Agent::alpha_of(int t) const {
  float la = log_alpha_[t];
  if (config_.log_alpha_floor) la = std::max(la, -10.f);
  return std::exp(la);
}

void Agent::build_actor_input(const float* obs, const int* offset, float* out) const {
#pragma omp parallel for schedule(static) if (offset[num_tasks_] >= 256)
  for (int t = 0; t < num_tasks_; ++t)
    for (int r = offset[t]; r < offset[t + 1]; ++r) {
      float* o = out + (size_t)r * actor_in_width_;
      std::memcpy(o, obs + (size_t)r * obs_dim_, sizeof(float) * obs_dim_);
      if (actor_onehot_)
        for (int j = 0; j < num_tasks_; ++j) o[obs_dim_ + j] = j == t ? 1.f : 0.f;
    }
}

void Agent::build_critic_input(const float* obs, const float* a, const int* offset,
                               float* out) const {
  const int oh = critic_onehot_ ? num_tasks_ : 0;
#pragma omp parallel for schedule(static) if (offset[num_tasks_] >= 256)
  for (int t = 0; t < num_tasks_; ++t)
    for (int r = offset[t]; r < offset[t + 1]; ++r) {
      float* o = out + (size_t)r * critic_in_width_;
      std::memcpy(o, obs + (size_t)r * obs_dim_, sizeof(float) * obs_dim_);
      for (int j = 0; j < oh; ++j) o[obs_dim_ + j] = j == t ? 1.f : 0.f;
      std::memcpy(o + obs_dim_ + oh, a + (size_t)r * act_dim_, sizeof(float) * act_dim_);
    }
}

void Agent::act(const float* obs, const int* offset, bool deterministic, util::Rng* rng,
                float* actions) {
  const int B = offset[num_tasks_];
  if (B < 0 || B > batch_rows_)
    util::fail("act: %d rows exceed the agent's capacity %d", B, batch_rows_);
  // the actor's input, composed weights and forward (no gradient kept beyond the net's buffers)
  build_actor_input(obs, offset, actor_in_obs_.data());
  if (!actor_composed_) {
    actor_.compose(refresh_nets_w());
    actor_composed_ = true;
  }
  actor_.forward(offset, actor_in_obs_.data());
  if (deterministic) {
    nn::tanh_gaussian_mode(head_config_, B, actor_.output(), actions);
    return;
  }
  for (int i = 0; i < B * act_dim_; ++i) noise_cur_[i] = (float)rng->normal();
  nn::tanh_gaussian_sample(head_config_, B, actor_.output(), noise_cur_.data(), actions, nullptr);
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
      {"actor Adam m", actor_adam_.m.data(), actor_adam_.m.size()},
      {"actor Adam v", actor_adam_.v.data(), actor_adam_.v.size()},
      {"critic 0 Adam m", critic_adam_[0].m.data(), critic_adam_[0].m.size()},
      {"critic 0 Adam v", critic_adam_[0].v.data(), critic_adam_[0].v.size()},
      {"critic 1 Adam m", critic_adam_[1].m.data(), critic_adam_[1].m.size()},
      {"critic 1 Adam v", critic_adam_[1].v.data(), critic_adam_[1].v.size()},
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

// ---- update: the top level, then its steps in the order it runs them

namespace {
// runs f and sets *ms to its wall time
template <class F>
void timed(double* ms, F&& f) {
  const auto t0 = Clock::now();
  f();
  *ms = ms_since(t0);
}
}  // namespace

const UpdateStats& Agent::update(const sac::Batch& batch, const float* eps_next,
                                 const float* eps_cur) {
  require_valid_batch(batch);
  const auto t_start = Clock::now();
  draw_policy_noise(eps_next, eps_cur);
  timed(&phase_times_.compose, [&] { compose_nets(); });
  // the critics run (s, a~pi) in the pass of the batch's (s, a) unless the actor step is to see
  // the updated critics (or every critic layer is shared: nothing to gain)
  const bool pi_paired = !config_.actor_sees_updated_critics && pair_critic_passes_;
  // critic step: a' and a~pi, the TD target, maskout, the critics' gradients
  int num_extreme = 0;
  timed(&phase_times_.critic, [&] {
    sample_policy_actions(batch);
    forward_critics(pi_paired);
    num_extreme = td_target_and_masks(batch);
    backward_critics(pi_paired);
  });
  // actor step (with the critics' Adam steps and their targets' Polyak averages)
  timed(&phase_times_.actor, [&] {
    actor_and_alpha_losses();
    action_grads_and_critic_steps(pi_paired);
    backward_actor_and_step();
  });
  // alpha step, the target w, w-reset of the extreme tasks
  timed(&phase_times_.alpha, [&] { alpha_step(); });
  timed(&phase_times_.target, [&] { polyak_target_w(); });
  int num_reset = 0;
  timed(&phase_times_.reset, [&] { num_reset = reset_extreme_tasks(num_extreme); });
  actor_composed_ = false;
  record_stats(num_extreme, num_reset);
  phase_times_.total = ms_since(t_start);
  return stats_;
}

// the batch's shape is the agent's; a non-finite value would poison every shared parameter:
// refuse it (a branch-free scan first; the row is looked for only when it fails)
void Agent::require_valid_batch(const sac::Batch& b) const {
  if (b.num_tasks != num_tasks_ || b.rows_per_task != rows_per_task_ || b.obs_dim != obs_dim_ ||
      b.act_dim != act_dim_)
    util::fail(
        "update: batch is %d tasks x %d rows (obs %d, act %d), the agent needs %d x %d "
        "(obs %d, act %d)",
        b.num_tasks, b.rows_per_task, b.obs_dim, b.act_dim, num_tasks_, rows_per_task_, obs_dim_,
        act_dim_);
  const bool batch_finite =
      all_finite(b.obs.data(), b.obs.size()) && all_finite(b.next_obs.data(), b.next_obs.size()) &&
      all_finite(b.act.data(), b.act.size()) && all_finite(b.reward.data(), b.reward.size()) &&
      all_finite(b.terminal.data(), b.terminal.size());
  for (int r = 0; r < batch_rows_ && !batch_finite; ++r) {
    bool ok = std::isfinite(b.reward[r]) && std::isfinite(b.terminal[r]);
    for (int j = 0; j < obs_dim_; ++j)
      ok = ok && std::isfinite(b.obs[(size_t)r * obs_dim_ + j]) &&
           std::isfinite(b.next_obs[(size_t)r * obs_dim_ + j]);
    for (int j = 0; j < act_dim_; ++j) ok = ok && std::isfinite(b.act[(size_t)r * act_dim_ + j]);
    if (!ok)
      util::fail("update: batch row %d (task %d) has a non-finite value", r, r / rows_per_task_);
  }
}

// policy noise for both passes (unless given): two streams keyed by two draws of the update
// stream, filled side by side (the same numbers on any thread count)
void Agent::draw_policy_noise(const float* eps_next, const float* eps_cur) {
  const uint64_t noise_key[2] = {noise_rng_.next(), noise_rng_.next()};
  float* noise[2] = {noise_next_.data(), noise_cur_.data()};
  const float* given[2] = {eps_next, eps_cur};
  const size_t n = (size_t)batch_rows_ * act_dim_;
#pragma omp parallel for schedule(static)
  for (int h = 0; h < 2; ++h) {
    if (given[h]) {
      std::memcpy(noise[h], given[h], sizeof(float) * n);
    } else {
      util::Rng r = util::Rng::stream(noise_key[h], "policy noise");
      r.normal_fill(noise[h], n);
    }
  }
}

// the composed weights of every net (the twin critics and their targets side by side). The actor
// is composed already when act() ran since the last update changed it (the trainer acts once per
// vector step, then updates): composing is memory-bound, so do it once
void Agent::compose_nets() {
  const float* wa = refresh_nets_w();
  if (!actor_composed_) actor_.compose(wa);
  actor_composed_ = true;
  const float* wc = critic_nets_w();
  const float* wt = target_nets_w();
  for_both_critics([&](int i) {
    critic_[i].compose(wc);
    target_[i].compose(wt);
  });
}

// ---- critic step

// the actor on s (the actor step's a; its activations stay for the actor's backward) and on s'
// (the TD target's a') in one pass: neither depends on the critic step. Then the three critic
// inputs (s', a'), (s, a) and (s, a~pi)
void Agent::sample_policy_actions(const sac::Batch& b) {
  const int* off = batch_offset_.data();
  build_actor_input(b.obs.data(), off, actor_in_obs_.data());
  build_actor_input(b.next_obs.data(), off, actor_in_next_.data());
  actor_.forward_pair(off, actor_in_obs_.data(), off, actor_in_next_.data());
  nn::tanh_gaussian_sample(head_config_, batch_rows_, actor_.output2(), noise_next_.data(),
                           action_next_.data(), logp_next_.data());
  nn::tanh_gaussian_sample(head_config_, batch_rows_, actor_.output(), noise_cur_.data(),
                           action_pi_.data(), logp_pi_.data());
  build_critic_input(b.next_obs.data(), action_next_.data(), off, critic_in_next_.data());
  build_critic_input(b.obs.data(), b.act.data(), off, critic_in_batch_.data());
  build_critic_input(b.obs.data(), action_pi_.data(), off, critic_in_pi_.data());
}

// target critics on (s', a') and critics on the batch (s, a) and, when pi_paired, on (s, a~pi)
// in the same pass. actor_two_step: first the critics on (s', a') for the actor loss at s' (of
// this snapshot; with actor_sees_updated_critics backward_critics does it after their step)
void Agent::forward_critics(bool pi_paired) {
  const int* off = batch_offset_.data();
  for_both_critics([&](int i) {
    target_[i].forward(off, critic_in_next_.data());
    if (config_.actor_two_step && !config_.actor_sees_updated_critics) {
      critic_[i].forward(off, critic_in_next_.data());
      std::memcpy(q_next_pi_[i].data(), critic_[i].output(), sizeof(float) * batch_rows_);
    }
    if (pi_paired) {
      critic_[i].forward_pair(off, critic_in_batch_.data(), off, critic_in_pi_.data());
      std::memcpy(q_pi_[i].data(), critic_[i].output2(), sizeof(float) * batch_rows_);
    } else {
      critic_[i].forward(off, critic_in_batch_.data());
    }
    std::memcpy(q_batch_[i].data(), critic_[i].output(), sizeof(float) * batch_rows_);
  });
}

// the TD target, the maskout statistic J of each task, which tasks are extreme and the row mask;
// returns the number of extreme tasks
int Agent::td_target_and_masks(const sac::Batch& b) {
  const int* off = batch_offset_.data();
  // TD target y = r + gamma (1 - term) (min target q(s', a') - alpha log pi(a'|s'))
  for (int t = 0; t < num_tasks_; ++t) alpha_[t] = alpha_of(t);
  sac::td_target(num_tasks_, off, b.reward.data(), b.terminal.data(), target_[0].output(),
                 target_[1].output(), logp_next_.data(), alpha_.data(), (float)config_.gamma,
                 td_target_.data());
  // the entropy part of the maskout statistic: mean alpha_t log pi(a'|s')
  for (int t = 0; t < num_tasks_; ++t) {
    double ent = 0;
    for (int r = off[t]; r < off[t + 1]; ++r) ent += (double)alpha_[t] * logp_next_[r];
    task_J_[t] = (float)(ent / rows_per_task_);
  }
  // the maskout statistic J_t = 1/2 critic term + entropy term, then the masks
  for (int t = 0; t < num_tasks_; ++t) {
    double c = 0, qm = 0;
    for (int r = off[t]; r < off[t + 1]; ++r) {
      const double d0 = (double)q_batch_[0][r] - td_target_[r];
      const double d1 = (double)q_batch_[1][r] - td_target_[r];
      c += d0 * d0 + d1 * d1;
      qm += q_batch_[0][r];
    }
    stats_.task[t].q_mean = (float)(qm / rows_per_task_);
    task_J_[t] += (float)(0.5 * c / rows_per_task_);
  }
  const int num_extreme =
      mark_extreme(task_J_.data(), num_tasks_, config_.loss_threshold, task_extreme_.data());
  for (int t = 0; t < num_tasks_; ++t) {
    const bool masked = config_.maskout && task_extreme_[t];
    for (int r = off[t]; r < off[t + 1]; ++r) row_mask_[r] = masked ? 0.f : 1.f;
  }
  return num_extreme;
}

// the critic loss and each critic's backward (its dw into its own buffer); with
// actor_sees_updated_critics, then its Adam step and a recompose; then the critic on (s, a~pi)
// for the actor step unless paired. Last the critics' w grads: critic 0's then critic 1's, a
// fixed order
void Agent::backward_critics(bool pi_paired) {
  const int* off = batch_offset_.data();
  const float* wc = critic_nets_w();
  sac::critic_loss(num_tasks_, off, q_batch_[0].data(), q_batch_[1].data(), td_target_.data(),
                   row_mask_.data(), dq_[0].data(), dq_[1].data(), task_loss_.data());
  for (int t = 0; t < num_tasks_; ++t) stats_.task[t].critic_loss = task_loss_[t];
  // actor_two_step: the critic loss at half weight (exact: a power of two)
  if (config_.actor_two_step)
    for (int i = 0; i < 2; ++i)
      for (int r = 0; r < batch_rows_; ++r) dq_[i][r] *= 0.5f;
  const bool learn_wc = config_.learn_w && w_cols_ > 0;
  for_both_critics([&](int i) {
    std::fill(dw_per_critic_[i].begin(), dw_per_critic_[i].end(), 0.f);
    nn::MlpGrads g;
    g.params = true;
    g.accumulate = false;
    g.dw = critic_[i].uses_w() && learn_wc ? dw_per_critic_[i].data() : nullptr;
    critic_[i].backward(off, critic_in_batch_.data(), dq_[i].data(), wc, g);
    if (config_.actor_sees_updated_critics) {
      step_net(critic_adam_[i], critic_[i], critic_trainable_);
      critic_[i].compose(wc);
      if (config_.actor_two_step) {
        critic_[i].forward(off, critic_in_next_.data());
        std::memcpy(q_next_pi_[i].data(), critic_[i].output(), sizeof(float) * batch_rows_);
      }
    }
    if (!pi_paired) {
      critic_[i].forward(off, critic_in_pi_.data());
      std::memcpy(q_pi_[i].data(), critic_[i].output(), sizeof(float) * batch_rows_);
    }
  });
  std::fill(dw_actor_.begin(), dw_actor_.end(), 0.f);
  std::fill(dw_critic_.begin(), dw_critic_.end(), 0.f);
  if (learn_wc) {
    float* dwc = separate() ? dw_critic_.data() : dw_actor_.data();
    for (size_t j = 0; j < dw_per_critic_[0].size(); ++j)
      dwc[j] = dw_per_critic_[0][j] + dw_per_critic_[1][j];
  }
}

// ---- actor step: gradient through the critics into the action only

// the actor loss (min Q: only the smaller critic gets the gradient), the alpha loss and their
// statistics
void Agent::actor_and_alpha_losses() {
  const int* off = batch_offset_.data();
  sac::actor_loss(num_tasks_, off, q_pi_[0].data(), q_pi_[1].data(), logp_pi_.data(), alpha_.data(),
                  row_mask_.data(), dq_[0].data(), dq_[1].data(), dlogp_.data(), task_loss_.data());
  sac::alpha_loss(num_tasks_, off, logp_pi_.data(), log_alpha_.data(),
                  (float)config_.target_entropy, dlog_alpha_.data());
  // actor_two_step: the same losses at s' (on a', the TD target's action), then both averaged
  // (halving is exact: the same bits as a mean over 2N rows of equal tasks)
  if (config_.actor_two_step) {
    sac::actor_loss(num_tasks_, off, q_next_pi_[0].data(), q_next_pi_[1].data(), logp_next_.data(),
                    alpha_.data(), row_mask_.data(), dq_next_[0].data(), dq_next_[1].data(),
                    dlogp_next_.data(), task_loss_next_.data());
    sac::alpha_loss(num_tasks_, off, logp_next_.data(), log_alpha_.data(),
                    (float)config_.target_entropy, dlog_alpha_next_.data());
    for (float* g : {dq_[0].data(), dq_[1].data(), dlogp_.data(), dq_next_[0].data(),
                     dq_next_[1].data(), dlogp_next_.data()})
      for (int r = 0; r < batch_rows_; ++r) g[r] *= 0.5f;
    for (int t = 0; t < num_tasks_; ++t) {
      dlog_alpha_[t] = 0.5f * (dlog_alpha_[t] + dlog_alpha_next_[t]);
      task_loss_[t] = 0.5f * (task_loss_[t] + task_loss_next_[t]);
    }
  }
  for (int t = 0; t < num_tasks_; ++t) {
    double lp = 0;
    for (int r = off[t]; r < off[t + 1]; ++r) lp += logp_pi_[r];
    stats_.task[t].actor_loss = task_loss_[t];
    stats_.task[t].entropy = (float)(-lp / rows_per_task_);
    stats_.task[t].alpha = alpha_[t];
  }
}

// dL/da = sum over the critics of dq_i * dq_i/da (critic parameters get no gradient). A row's
// gradient flows through the smaller critic only (the other's dq is exactly 0), so each critic
// back-propagates just the rows it won, gathered per task group: half the GEMM work, the same
// result (a zero dq row would contribute exact zeros). Only the action columns of the input
// grad. The two critics write disjoint rows of da. Then (single-snapshot ordering) the critics
// take their Adam step, now that the actor step has read them, and their targets' Polyak
// average, on the same threads: memory-bound work that fills the time the other critic's
// (larger) selection takes.
void Agent::action_grads_and_critic_steps(bool pi_paired) {
  std::fill(daction_.begin(), daction_.end(), 0.f);
  std::fill(daction_next_.begin(), daction_next_.end(), 0.f);  // empty without actor_two_step
  const float* wc = critic_nets_w();
  const int a_col = critic_in_width_ - act_dim_;
  // Both critics' Adam steps and Polyak averages, as chunks shared by the two threads (each takes
  // the next chunk once its selection is done, so the one with fewer rows does more), when the
  // backward of the selection reads no critic parameter (every layer compositional: it reads the
  // composed weights) and each critic has one thread. Elementwise: the same bits in any split.
  const float tau = (float)config_.tau, keep = 1.f - tau;
  const bool pool_steps = critic_all_compositional_ && omp_get_max_threads() == 2 &&
                          !omp_in_parallel() && !config_.actor_sees_updated_critics &&
                          !config_.actor_two_step && config_.frozen_sets == 0;
  constexpr long kStepChunk = 32768;
  const long np = (long)critic_[0].num_params();
  const long chunks_per = (np + kStepChunk - 1) / kStepChunk;
  std::atomic<long> next_chunk{0};
  if (pool_steps)
    for (int i = 0; i < 2; ++i) critic_adam_[i].begin_step();
  auto step_chunk = [&](int i, long b, long e) {
    critic_adam_[i].step_range(critic_[i].params(), critic_[i].grads(), (size_t)b, (size_t)(e - b));
    float* pt = target_[i].params();
    const float* p = critic_[i].params();
    for (long j = b; j < e; ++j) pt[j] = keep * pt[j] + tau * p[j];
  };
  for_both_critics([&](int i) {
    RowSelection& sel = smaller_critic_rows_[i];
    const int n = gather_smaller_critic_rows(i, dq_[i].data(), critic_in_pi_.data());
    if (n > 0) {
      critic_[i].keep_rows(sel.rows.data(), n, pi_paired);  // (s, a~pi): the pair's 2nd batch
      nn::MlpGrads g;
      g.params = false;
      g.dw = nullptr;
      g.dx = sel.daction.data();
      g.dx_col0 = a_col;
      critic_[i].backward(sel.offset.data(), sel.input.data(), sel.dq.data(), wc, g);
      for (int j = 0; j < n; ++j)
        if (sel.rows[j] >= 0)
          for (int c = 0; c < act_dim_; ++c)
            daction_[(size_t)sel.rows[j] * act_dim_ + c] = sel.daction[(size_t)j * act_dim_ + c];
    }
    if (config_.actor_two_step) next_state_action_grads(i);
    if (pool_steps) {
      for (long c; (c = next_chunk.fetch_add(1)) < 2 * chunks_per;) {
        const int j = (int)(c / chunks_per);
        const long b = c % chunks_per * kStepChunk;
        step_chunk(j, b, std::min(np, b + kStepChunk));
      }
      return;
    }
    if (!config_.actor_sees_updated_critics)
      step_net(critic_adam_[i], critic_[i], critic_trainable_);
    float* pt = target_[i].params();
    const float* p = critic_[i].params();
    if (config_.frozen_sets > 0) {
      // frozen sets: only the learning ranges move their targets (the rest keep their values)
      for (const ParamRange& r : critic_trainable_) {
        const long b = (long)r.begin, e = (long)(r.begin + r.count);
#pragma omp parallel for schedule(static)
        for (long j = b; j < e; ++j) pt[j] = keep * pt[j] + tau * p[j];
      }
      return;
    }
#pragma omp parallel for schedule(static)
    for (long j = 0; j < np; ++j) pt[j] = keep * pt[j] + tau * p[j];
  });
}

// the rows where critic i is the smaller (dq != 0, dq (N) and their critic inputs `input`
// (N, critic_in)), gathered per task group into its selection; each group padded to whole vectors
// with zero-dq rows (exact zeros; the input grad runs its GEMM with the rows as the vector
// dimension) when every padded group still fits. Returns the selection's row count
int Agent::gather_smaller_critic_rows(int i, const float* dq, const float* input) {
  const int* off = batch_offset_.data();
  const int pad = rows_per_task_ % nn::tg_lanes() == 0 ? nn::tg_lanes() : 1;
  RowSelection& sel = smaller_critic_rows_[i];
  int n = 0;
  sel.offset[0] = 0;
  for (int t = 0; t < num_tasks_; ++t) {
    for (int r = off[t]; r < off[t + 1]; ++r) {
      if (dq[r] == 0.f) continue;
      sel.rows[n] = r;
      sel.dq[n] = dq[r];
      std::memcpy(&sel.input[(size_t)n * critic_in_width_], &input[(size_t)r * critic_in_width_],
                  sizeof(float) * critic_in_width_);
      ++n;
    }
    while ((n - sel.offset[t]) % pad != 0) {
      sel.rows[n] = -1;
      sel.dq[n] = 0.f;
      std::fill_n(&sel.input[(size_t)n * critic_in_width_], critic_in_width_, 0.f);
      ++n;
    }
    sel.offset[t + 1] = n;
  }
  return n;
}

// actor_two_step: dL/da' at the next states through critic i (its rows of the s' actor loss),
// as the s rows above: the critic runs (s', a') again (its activations were overwritten; the
// same parameters, since its Adam step comes after), then the selection's input grad into
// daction_next_ (the rows critic i won; the other critic writes the rest)
void Agent::next_state_action_grads(int i) {
  const int* off = batch_offset_.data();
  RowSelection& sel = smaller_critic_rows_[i];
  critic_[i].forward(off, critic_in_next_.data());
  const int n = gather_smaller_critic_rows(i, dq_next_[i].data(), critic_in_next_.data());
  if (n == 0) return;
  critic_[i].keep_rows(sel.rows.data(), n, false);
  nn::MlpGrads g;
  g.params = false;
  g.dw = nullptr;
  g.dx = sel.daction.data();
  g.dx_col0 = critic_in_width_ - act_dim_;
  critic_[i].backward(sel.offset.data(), sel.input.data(), sel.dq.data(), w_critic(), g);
  for (int j = 0; j < n; ++j)
    if (sel.rows[j] >= 0)
      std::memcpy(&daction_next_[(size_t)sel.rows[j] * act_dim_],
                  &sel.daction[(size_t)j * act_dim_], sizeof(float) * act_dim_);
}

// through the tanh-Gaussian head and the actor (its activations are those of the s pass; with
// actor_two_step then the s' pass's, its gradients added), the actor's Adam step, then one Adam
// step of w on the rows of the tasks that took part
void Agent::backward_actor_and_step() {
  float* wa = w_actor_.data();
  nn::tanh_gaussian_backward(head_config_, batch_rows_, actor_.output(), noise_cur_.data(),
                             daction_.data(), dlogp_.data(), dhead_.data());
  if (config_.actor_two_step)
    nn::tanh_gaussian_backward(head_config_, batch_rows_, actor_.output2(), noise_next_.data(),
                               daction_next_.data(), dlogp_next_.data(), dhead_next_.data());
  nn::MlpGrads g;
  g.params = true;
  g.accumulate = false;
  g.dw = config_.learn_w && actor_.uses_w() ? dw_actor_.data() : nullptr;
  // the nets read w / ||w|| where w is normalised
  const float* w_read = config_.w_normalize ? w_unit_.data() : wa;
  actor_.backward(batch_offset_.data(), actor_in_obs_.data(), dhead_.data(), w_read, g);
  if (config_.actor_two_step) {
    // the s' pass's activations (the pair's second batch) in place of the s pass's, then its
    // gradients added to the s pass's (and to w's)
    actor_.keep_rows(all_rows_.data(), batch_rows_, true);
    g.accumulate = true;
    actor_.backward(batch_offset_.data(), actor_in_next_.data(), dhead_next_.data(), w_read, g);
  }
  step_net(actor_adam_, actor_, actor_trainable_);
  if (!(config_.learn_w && w_cols_ > 0)) return;
  // normalised w: the nets' gradient wrt w / ||w|| becomes the gradient wrt w
  if (config_.w_normalize)
    normalize_w_rows_backward(num_tasks_, w_cols_, w_unit_.data(), w_norm_.data(),
                              dw_actor_.data());
  auto step_w = [&](nn::Adam& adam, float* w, const float* dw) {
    adam.begin_step();
    for (int t = 0; t < num_tasks_; ++t)
      if (!(config_.maskout && task_extreme_[t]))
        adam.step_range(w, dw, (size_t)t * w_cols_, w_cols_);
  };
  step_w(w_actor_adam_, wa, dw_actor_.data());
  if (separate()) step_w(w_critic_adam_, w_critic_.data(), dw_critic_.data());
}

// ---- alpha step (per task; masked tasks take no step)
void Agent::alpha_step() {
  alpha_adam_.begin_step();
  for (int t = 0; t < num_tasks_; ++t) {
    if (config_.maskout && task_extreme_[t]) continue;
    alpha_adam_.step_range(log_alpha_.data(), dlog_alpha_.data(), t, 1);
    if (config_.log_alpha_cap) log_alpha_[t] = std::min(log_alpha_[t], 0.f);
  }
}

// ---- the target w copy if configured (the target critics' Polyak step ran in the actor step)
void Agent::polyak_target_w() {
  if (!config_.polyak_w) return;
  const float tau = (float)config_.tau, keep = 1.f - tau;
  const float* wc = w_critic();
  for (size_t j = 0; j < w_target_.size(); ++j) w_target_[j] = keep * w_target_[j] + tau * wc[j];
}

// ---- w-reset of the extreme tasks (after the optimiser steps); returns how many were reset
int Agent::reset_extreme_tasks(int num_extreme) {
  if (!(config_.reset && num_extreme > 0 && w_cols_ > 0)) return 0;
  const ResetBeta kind = parse_reset_beta(config_.reset_beta.c_str());
  float* wc = w_critic();
  util::Rng same = reset_rng_;  // separate_w: the critics' w uses the same beta draws
  const ResetOutcome ro =
      reset_extreme_w(w_actor_.data(), num_tasks_, w_cols_, task_extreme_.data(), kind, &reset_rng_,
                      reset_beta_.data());
  if (separate())
    reset_extreme_w(w_critic_.data(), num_tasks_, w_cols_, task_extreme_.data(), kind, &same,
                    reset_beta_.data());
  if (ro.num_reset == 0) return 0;
  for (int t = 0; t < num_tasks_; ++t) {
    if (!task_extreme_[t]) continue;
    if (config_.polyak_w)
      std::memcpy(&w_target_[t * w_cols_], &wc[t * w_cols_], sizeof(float) * w_cols_);
    if (config_.reset_adam) {
      w_actor_adam_.reset_range((size_t)t * w_cols_, w_cols_);
      if (separate()) w_critic_adam_.reset_range((size_t)t * w_cols_, w_cols_);
    }
  }
  return ro.num_reset;
}

// ---- statistics of the update
void Agent::record_stats(int num_extreme, int num_reset) {
  ++num_updates_;
  int num_masked = 0;
  for (int t = 0; t < num_tasks_; ++t) {
    TaskStats& s = stats_.task[t];
    s.J = task_J_[t];
    s.extreme = task_extreme_[t] != 0;
    s.masked = config_.maskout && task_extreme_[t];
    s.reset = config_.reset && task_extreme_[t] && num_reset > 0;
    num_masked += s.masked;
  }
  stats_.num_extreme = num_extreme;
  stats_.num_masked = num_masked;
  stats_.num_reset = num_reset;
  stats_.all_exploded = num_extreme == num_tasks_;
  stats_.stop_relaunch = config_.stop_relaunch && num_extreme > 0;
  stats_.update_index = num_updates_;
}

const float* Agent::refresh_nets_w() {
  if (!config_.w_normalize) return w_actor_.data();
  normalize_w_rows(num_tasks_, w_cols_, w_actor_.data(), w_unit_.data(), w_norm_.data());
  return w_unit_.data();
}

std::vector<float> Agent::w_in_use() const {
  if (w_cols_ == 0) return {};
  std::vector<float> w = w_actor_;
  if (config_.w_normalize) {
    std::vector<float> norm(num_tasks_);
    normalize_w_rows(num_tasks_, w_cols_, w_actor_.data(), w.data(), norm.data());
  }
  return w;
}

void Agent::step_net(nn::Adam& adam, nn::Mlp& net, const std::vector<ParamRange>& trainable) {
  if (config_.frozen_sets == 0) {
    adam.step(net.params(), net.grads());
    return;
  }
  adam.begin_step();
  for (const ParamRange& r : trainable)
    adam.step_range(net.params(), net.grads(), r.begin, r.count);
}

double Agent::gemm_flops_per_update() const {
  const double fa = actor_.forward_flops(batch_rows_), fc = critic_[0].forward_flops(batch_rows_);
  // critic step: actor fwd, 2 target fwd, 2 critic fwd, 2 critic bwd (params)
  double f = fa + 2 * fc + 2 * fc + 2 * critic_[0].backward_flops(batch_rows_, true, false);
  // actor step: actor fwd, 2 critic fwd, the input grad (action columns) of each row through its
  // smaller critic (N rows over both; fewer when tasks are masked), actor bwd (params)
  f += fa + 2 * fc +
       critic_[0].backward_flops(batch_rows_, false, true, critic_in_width_ - act_dim_) +
       actor_.backward_flops(batch_rows_, true, false);
  // actor_two_step: the critics on (s', a') twice (for the loss, then again for its backward),
  // the input grad of the s' rows, the actor's backward over s'
  if (config_.actor_two_step)
    f += 4 * fc + critic_[0].backward_flops(batch_rows_, false, true, critic_in_width_ - act_dim_) +
         actor_.backward_flops(batch_rows_, true, false);
  return f;
}

void Agent::save(util::ByteWriter& out) const {
  out.put(kAgentMagic);
  const int32_t shape[4] = {num_tasks_, rows_per_task_, w_cols_, (int32_t)actor_.num_params()};
  for (int32_t v : shape) out.put(v);
  out.put(num_updates_);
  put_net(out, actor_);
  put_adam(out, actor_adam_);
  for (int i = 0; i < 2; ++i) {
    put_net(out, critic_[i]);
    put_adam(out, critic_adam_[i]);
    put_net(out, target_[i]);
  }
  out.put_vector(w_actor_);
  put_adam(out, w_actor_adam_);
  if (separate()) {
    out.put_vector(w_critic_);
    put_adam(out, w_critic_adam_);
  }
  if (config_.polyak_w) out.put_vector(w_target_);
  out.put_vector(log_alpha_);
  put_adam(out, alpha_adam_);
  out.put(noise_rng_);
  out.put(reset_rng_);
}

void Agent::load(util::ByteReader& in) {
  if (in.get<uint64_t>() != kAgentMagic) util::fail("agent load: not an agent section (bad magic)");
  int32_t shape[4];
  for (int32_t& v : shape) v = in.get<int32_t>();
  if (shape[0] != num_tasks_ || shape[1] != rows_per_task_ || shape[2] != w_cols_ ||
      shape[3] != (int32_t)actor_.num_params())
    util::fail(
        "agent load: saved agent has tasks=%d batch_per_task=%d K=%d actor params=%d, this "
        "config has %d/%d/%d/%d",
        shape[0], shape[1], shape[2], shape[3], num_tasks_, rows_per_task_, w_cols_,
        (int)actor_.num_params());
  num_updates_ = in.get<int64_t>();
  get_net(in, &actor_);
  get_adam(in, &actor_adam_);
  for (int i = 0; i < 2; ++i) {
    get_net(in, &critic_[i]);
    get_adam(in, &critic_adam_[i]);
    get_net(in, &target_[i]);
  }
  in.get_array(w_actor_.data(), w_actor_.size());
  get_adam(in, &w_actor_adam_);
  if (separate()) {
    in.get_array(w_critic_.data(), w_critic_.size());
    get_adam(in, &w_critic_adam_);
  }
  if (config_.polyak_w) in.get_array(w_target_.data(), w_target_.size());
  in.get_array(log_alpha_.data(), log_alpha_.size());
  get_adam(in, &alpha_adam_);
  noise_rng_ = in.get<util::Rng>();
  reset_rng_ = in.get<util::Rng>();
  actor_composed_ = false;
}

}  // namespace paco
