// The PaCo-SAC agent: twin critics with Polyak targets, a tanh-Gaussian actor, per-task
// temperature, the compositional parameter layout (paco::Config::layout), loss maskout and w-reset.
// Every baseline of the paper (MT-SAC, MH-SAC, single-task SAC) is a layout of the same agent.
//
// One update() = critic step -> actor step -> alpha step -> Polyak targets -> w-reset, on a
// task-grouped batch, with no allocation inside (every buffer is sized at construction).
// How it runs (the same arithmetic in any order of threads): both actor passes (s' and s) come
// first, since neither depends on the critic step; the twin critics and their targets run side
// by side on two halves of the threads; in the actor step each row's dQ/da is back-propagated
// through its smaller critic only (the other's gradient is exactly zero), and each critic's Adam
// step and its target's Polyak average follow on the same threads (so PhaseTimes::actor includes
// them and PhaseTimes::target is the polyak_w copy only).
//
// Choices (documented here, see also paco_reference.md §1-§2):
//  * w: one (T, K) matrix shared by the actor and both critics (the paper's theta_tau = Phi w_tau
//    over all parameters); separate_w gives the actor and the critics their own. w takes ONE Adam
//    step per update on the sum of its critic-loss and actor-loss gradients (like the reference's
//    single combined loss). The actor loss reaches w only through the actor (dQ/da is treated as
//    a constant w.r.t. critic parameters and w, as the reference's surrogate does).
//  * target critics read the LIVE w (as the reference) unless polyak_w, which Polyak-averages a
//    target copy of w with the same tau.
//  * the maskout statistic J_tau (per-task mean over the task's rows of the batch):
//      J_tau = 1/2 mean[(q1 - y)^2 + (q2 - y)^2] + mean[alpha_tau log pi(a'|s')]
//    i.e. the reference's time-averaged critic term (its critic loss enters with weight 1/2) plus
//    the entropy part of its actor term, evaluated on the next states the target pass already
//    sampled. The reference's 1/2 |dQ/da|^2 surrogate value is NOT included (it needs a critic
//    backward before the critic step; paco_reference.md §6.4 advises matching the critic part).
//    J_tau is computed before any gradient, so masking happens in the same update.
//  * a masked task contributes nothing: its rows get zero weight in the critic and actor losses
//    (they still count in the 1/N batch-mean denominator, as the reference), its w row and its
//    alpha take no Adam step (their moments stay as they were).
//  * parameter snapshot: by default every loss of an update reads the same parameters, as the
//    reference's single combined loss does (the critics take their Adam step after the actor step
//    has read them; this also saves re-composing both critics). actor_sees_updated_critics = true
//    gives the ordering of the PyTorch peer / mtrl: critic step first, the actor reads the
//    updated critics.
//  * losses optimised (N rows, m_r = 0 for rows of masked tasks, 1 otherwise):
//      critic: 1/N sum_r m_r [(q1 - y)^2 + (q2 - y)^2],
//              y = r + gamma (1 - terminal) (min(q1', q2')(s', a') - alpha_tau log pi(a'|s'))
//      actor:  1/N sum_r m_r [alpha_tau log pi(a|s) - min(q1, q2)(s, a)],  a ~ pi(.|s)
//      alpha:  per task, -log alpha_tau * mean(log pi(a|s) + target_entropy)
//    actor_two_step (the reference's length-2 sequences): the actor and alpha losses are the means
//    over both states of each transition, s and s' (2N states: at s' the critics read the a' the
//    TD target used, a' ~ pi(.|s')), and the critic loss enters at half weight (the time-average
//    of a sequence whose second step has no TD term), as the reference's mean over [2, N]
//    alpha_tau is the value before this update's alpha step; all policy noise comes from the
//    agent's own "update-noise" stream (or from the caller, for fixtures).
//  * w_normalize (off by default): every net reads u_t = w_t / ||w_t|| (the paper's "normalize
//    activation" of its subspace study, §5.4); w's Adam step takes dL/dw through the
//    normalisation (w_normalize.h). w-reset acts on the raw w.
//  * frozen_sets (0 by default; transfer on a frozen Phi): sets [0, frozen_sets) of every
//    compositional layer and every non-compositional layer take no Adam step, and the target
//    critics' copies of them no Polyak average (they keep the values they were loaded with).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "nn/adam.h"
#include "nn/mlp.h"
#include "nn/tanh_gaussian.h"
#include "paco/config.h"
#include "paco/stability.h"
#include "paco/update_stats.h"
#include "sac/replay.h"
#include "util/aligned.h"
#include "util/bytes.h"
#include "util/rng.h"

namespace paco {

// wall time of each phase of the last update, milliseconds
struct PhaseTimes {
  double compose = 0, critic = 0, actor = 0, alpha = 0, target = 0, reset = 0, total = 0;
};

class Agent {
 public:
  // builds and initialises every net from named rng streams of cfg.seed; validates cfg
  explicit Agent(const Config& cfg);
  // the bytes such an agent allocates (nets, Adam moments, the update's workspace: what its
  // constructor charges to the memory budget), without allocating them; the constructor refuses
  // a config that does not fit the budget before it allocates anything
  static size_t planned_bytes(const Config& cfg);

  const Config& config() const { return config_; }
  int num_tasks() const { return num_tasks_; }
  // T * batch_per_task: the update's batch and act's max
  int batch_rows() const { return batch_rows_; }

  // actions (B, A) for obs (B, obs_dim) grouped by task: offset (T+1), B = offset[T] <= batch_rows;
  // deterministic = tanh(mean); otherwise noise from *rng. No gradient, no allocation.
  void act(const float* obs, const int* offset, bool deterministic, util::Rng* rng, float* actions);

  // one full update on a task-grouped batch (shape must match: T tasks x batch_per_task rows).
  // eps_next / eps_cur (N, A): the policy noise for the target pass and the actor step; null
  // draws them from the agent's update stream (tests pass fixed noise).
  const UpdateStats& update(const sac::Batch& batch, const float* eps_next = nullptr,
                            const float* eps_cur = nullptr);

  const PhaseTimes& last_phase_times() const { return phase_times_; }
  int64_t num_updates() const { return num_updates_; }
  // GEMM FLOPs of one update (2 M N K per GEMM, composing excluded)
  double gemm_flops_per_update() const;

  // checkpoint: every parameter, Adam moment, alpha, w, counters and rng state
  void save(util::ByteWriter& out) const;
  // restore what save() wrote from an agent of the same config; mismatch/short -> util::Error
  void load(util::ByteReader& in);
  // every parameter, target, Adam moment, w and log alpha finite; otherwise false and *where
  // (if given) names the first non-finite buffer, e.g. "critic 1 params". A scan of the whole
  // learner state (≈ 0.3 ms at the paper's size): for rare checks, not every update.
  bool state_finite(std::string* where = nullptr) const;

  // the nets and parameters (for tests, the trainer's logs and checkpoints)
  nn::Mlp& actor() { return actor_; }
  const nn::Mlp& actor() const { return actor_; }
  nn::Mlp& critic(int i) { return critic_[i]; }
  nn::Mlp& target(int i) { return target_[i]; }
  bool has_w() const { return w_cols_ > 0; }
  int w_cols() const { return w_cols_; }        // K of w (0 if no net uses w)
  float* w_actor() { return w_actor_.data(); }  // (T, K) the actor's w
  const float* w_actor() const { return w_actor_.data(); }
  float* w_critic() { return separate() ? w_critic_.data() : w_actor_.data(); }   // (T, K)
  float* w_target() { return config_.polyak_w ? w_target_.data() : w_critic(); }  // (T, K)
  float* log_alpha() { return log_alpha_.data(); }                                // (T)
  const float* dw_actor() const { return dw_actor_.data(); }  // (T, K) last update's w grads
  // (T, K) the task vectors as the nets read them: w itself, or its rows normalised
  // (w_normalize); empty when no net uses w
  std::vector<float> w_in_use() const;
  // mark parameters as changed from outside (tests writing params or w): recompose before use
  void invalidate() { actor_composed_ = false; }

 private:
  bool separate() const { return config_.separate_w; }
  float alpha_of(int t) const;
  // actor input rows (obs [| one-hot]) and critic input rows (obs [| one-hot] | action)
  void build_actor_input(const float* obs, const int* offset, float* out) const;
  void build_critic_input(const float* obs, const float* a, const int* offset, float* out) const;

  // the steps of update(), in the order it runs them (agent.cpp says what each does)
  void require_valid_batch(const sac::Batch& batch) const;
  void draw_policy_noise(const float* eps_next, const float* eps_cur);
  void compose_nets();
  void sample_policy_actions(const sac::Batch& batch);
  void forward_critics(bool pi_paired);
  int td_target_and_masks(const sac::Batch& batch);
  void backward_critics(bool pi_paired);
  void actor_and_alpha_losses();
  void action_grads_and_critic_steps(bool pi_paired);
  int gather_smaller_critic_rows(int i, const float* dq, const float* input);
  void next_state_action_grads(int i);
  void backward_actor_and_step();
  void alpha_step();
  void polyak_target_w();
  int reset_extreme_tasks(int num_extreme);
  void record_stats(int num_extreme, int num_reset);
  // the w the nets read: w_actor_, or (w_normalize) its rows normalised into w_unit_ now
  const float* refresh_nets_w();
  // the w the critics and the targets read (after refresh_nets_w in this update)
  const float* critic_nets_w() { return config_.w_normalize ? w_unit_.data() : w_critic(); }
  const float* target_nets_w() { return config_.w_normalize ? w_unit_.data() : w_target(); }
  // a range of a net's flat parameter buffer
  struct ParamRange {
    size_t begin = 0, count = 0;
  };
  // one Adam step of a net: every parameter, or only `trainable` when sets are frozen
  void step_net(nn::Adam& adam, nn::Mlp& net, const std::vector<ParamRange>& trainable);

  Config config_;
  int num_tasks_, rows_per_task_, batch_rows_, act_dim_, obs_dim_;
  int actor_in_width_;   // obs [+ one-hot]
  int critic_in_width_;  // obs [+ one-hot] + action
  bool actor_onehot_, critic_onehot_;
  int w_cols_ = 0;  // columns of w (0: no compositional layer anywhere)

  nn::Mlp actor_, critic_[2], target_[2];
  nn::TanhGaussianConfig head_config_;
  nn::Adam actor_adam_, critic_adam_[2], w_actor_adam_, w_critic_adam_, alpha_adam_;

  std::vector<float> w_actor_;     // (T, K) the w (shared by every net unless separate_w)
  std::vector<float> w_critic_;    // (T, K) the critics' w (separate_w only)
  std::vector<float> w_target_;    // (T, K) Polyak copy read by the target critics (polyak_w only)
  std::vector<float> dw_actor_;    // (T, K) grads of w_actor_ (both losses when shared)
  std::vector<float> dw_critic_;   // (T, K) grads of w_critic_ (separate_w only)
  std::vector<float> log_alpha_;   // (T)
  std::vector<float> dlog_alpha_;  // (T)
  std::vector<float> alpha_;       // (T) alpha used by this update
  std::vector<float> task_loss_;   // (T) per-task loss scratch
  // actor_two_step only (empty otherwise): the actor and alpha losses at the next states s'
  util::FloatBuffer q_next_pi_[2];      // (N) the critics at (s', a')
  util::FloatBuffer dq_next_[2];        // (N) the s' actor loss's grads wrt those
  util::FloatBuffer dlogp_next_;        // (N) dL/dlog pi(a'|s')
  util::FloatBuffer daction_next_;      // (N, A) dL/da'
  util::FloatBuffer dhead_next_;        // (N, 2A) through the head at s'
  std::vector<int> all_rows_;           // (N) 0..N-1: the actor's s' batch moved whole for backward
  std::vector<float> dlog_alpha_next_;  // (T) the alpha loss's grads at s'
  std::vector<float> task_loss_next_;   // (T) the s' actor loss per task
  std::vector<float> w_unit_;           // (T, K) rows of w normalised (w_normalize only)
  std::vector<float> w_norm_;           // (T) their norms (w_normalize only)
  // the parameters that learn when sets are frozen (frozen_sets > 0): the actor's, the critics'
  // (the same layout for both critics and their targets)
  std::vector<ParamRange> actor_trainable_, critic_trainable_;

  // workspace (all (N, ...) for the update; act uses the first B rows)
  std::vector<int> batch_offset_;      // (T+1) row offsets of the update batch
  util::FloatBuffer actor_in_obs_;     // (N, actor_in) actor input of s
  util::FloatBuffer actor_in_next_;    // (N, actor_in) actor input of s'
  util::FloatBuffer critic_in_batch_;  // (N, critic_in) critic input of the batch (s, a)
  util::FloatBuffer critic_in_next_;   // (N, critic_in) target critics' input (s', a')
  util::FloatBuffer critic_in_pi_;     // (N, critic_in) critic input of the actor step (s, a~pi)
  util::FloatBuffer noise_next_;       // (N, A) policy noise of the target pass
  util::FloatBuffer noise_cur_;        // (N, A) policy noise of the actor step (and of act)
  util::FloatBuffer action_pi_;        // (N, A) a ~ pi(.|s)
  util::FloatBuffer logp_pi_;          // (N) log pi(a|s)
  util::FloatBuffer action_next_;      // (N, A) a' ~ pi(.|s')
  util::FloatBuffer logp_next_;        // (N) log pi(a'|s')
  util::FloatBuffer td_target_;        // (N) y
  util::FloatBuffer q_batch_[2];       // (N) critic outputs at the batch (s, a)
  util::FloatBuffer q_pi_[2];          // (N) critic outputs at (s, a~pi)
  util::FloatBuffer dq_[2];            // (N) grads wrt the critic outputs (critic, then actor loss)
  std::vector<float> dw_per_critic_[2];  // (T, K) each critic's w grads, summed in a fixed order
  // the rows of the actor step one critic back-propagates (those where it is the smaller)
  struct RowSelection {
    util::FloatBuffer input;    // (N, critic_in) their critic input
    util::FloatBuffer dq;       // (N) their dq
    util::FloatBuffer daction;  // (N, A) grad of their action
    std::vector<int> rows;      // (N) their batch rows (ascending; -1 = padding)
    std::vector<int> offset;    // (T+1) their task groups
  };
  RowSelection smaller_critic_rows_[2];
  util::FloatBuffer daction_;          // (N, A) dL/da
  util::FloatBuffer dlogp_;            // (N) dL/dlog pi
  util::FloatBuffer dhead_;            // (N, 2A)
  util::FloatBuffer row_mask_;         // (N) 1 = row counts, 0 = its task is masked
  std::vector<float> task_J_;          // (T) maskout statistic
  std::vector<uint8_t> task_extreme_;  // (T)
  std::vector<double> reset_beta_;     // (T) reset workspace

  util::Rng noise_rng_;  // policy noise of updates
  util::Rng reset_rng_;  // w-reset draws
  bool actor_composed_ = false;
  bool pair_critic_passes_ = false;  // the critics run (s, a) and (s, a~pi) as one forward_pair
  bool critic_all_compositional_ = false;  // the selection's backward reads no critic parameter
  int64_t num_updates_ = 0;
  UpdateStats stats_;
  PhaseTimes phase_times_;
};

}  // namespace paco
