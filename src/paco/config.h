// The learner's configuration: one flat struct of plain values (immutable once the agent is built),
// the paper's defaults, and the named presets of every experiment. Every field but the problem
// shape and the seed registers into the one typed key table (util::ConfigTable) by pointer, so the
// trainer exposes them as "sac.<key>" with their types, ranges and meanings, and the presets are
// key=value lists applied through that same table.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace util {
class ConfigTable;
}

namespace paco {

struct Config {
  // problem shape (MT10: 10 tasks, 39-d observation, 4-d action)
  int num_tasks = 10;
  int obs_dim = 39;
  int act_dim = 4;

  // networks: actor and both critics are `hidden_layers` x `hidden` ReLU MLPs
  int hidden = 400;
  int hidden_layers = 3;

  // parameter-set layout. layout: "ac-shared" (every layer of actor and critics compositional),
  // "actor-only" (critics are MT-SAC nets), "output-only" (only the output layers compositional),
  // "shared" (K = 1, w = 1: MT-SAC), "multi-head" (shared trunk, per-task output layer: MH-SAC),
  // "single-task" (K = T, fixed one-hot w: T independent nets)
  std::string layout = "ac-shared";
  int K = 5;                      // parameter sets per compositional layer
  std::string w_init = "normal";  // "normal" N(0,1) (reference), "onehot" (needs K == T)
  bool learn_w = true;            // false: w stays at its init (single-task SAC, MH-SAC)
  bool separate_w = false;        // true: actor and critics each own a w (default: one shared w)
  bool polyak_w = false;          // true: target critics read a Polyak copy of w (default: live w)
  bool identical_init = true;     // the K sets of every layer start as copies of one init
  bool append_task_id = false;    // one-hot task id appended to the network inputs (MT-SAC)
  // GEMM precision: "fp32" (default, the paper's) or "bf16" (opt-in, not the paper's setting: the
  // hidden-to-hidden layers' forward, input-grad and weight-grad GEMMs round both operands to
  // bfloat16 and sum in fp32; parameters, gradients, Adam, losses stay fp32; see nn/bf16_gemm.h)
  std::string precision = "fp32";

  // stability: loss maskout, w-reset, CARE's stop-relaunch detector
  bool maskout = true;
  bool reset = true;
  double loss_threshold = 3e3;           // epsilon: a task with J_tau > epsilon is "extreme"
  std::string reset_beta = "dirichlet";  // "dirichlet" (paper) or "uniform-normalised" (reference)
  bool reset_adam = false;               // zero the reset task's Adam moments of w (ref: no)
  bool stop_relaunch = false;            // report (never mask) when a task loss exceeds epsilon

  // SAC
  int batch_per_task = 128;
  double gamma = 0.99;
  double tau = 0.005;
  double actor_lr = 3e-4;
  double critic_lr = 3e-4;
  double w_lr = 3e-4;
  double alpha_lr = 3e-4;        // the reference uses 1e-4
  bool adam_tf_eps = false;      // TF-style epsilon (eps-hat inside the step) as the reference
  double adam_eps = 1e-8;        // 1e-7 with the TF-style variant in the reference
  double target_entropy = -4.0;  // -|A|; the reference ALF default is 4 ln 0.2 = -6.44
  double log_alpha_init = 0.0;
  bool log_alpha_cap = false;               // clamp log alpha <= 0 after each step (reference)
  bool log_alpha_floor = false;             // read alpha as exp(max(log alpha, -10)) (reference)
  bool actor_sees_updated_critics = false;  // false: one parameter snapshot per update (reference)
  // the actor and alpha losses also on the batch's next states s' (2N states, as the reference's
  // length-2 sequences), the critic loss at half weight (its time-average over such a sequence)
  bool actor_two_step = false;
  double log_std_min = -10.0;  // the policy log-std is clipped to [min, max]
  double log_std_max = 2.0;

  // replay
  int64_t replay_capacity = 1000000;  // transitions in total, split evenly over tasks (the
                                      // presets: kPaperReplayPerTask x num_tasks)

  // every net reads w_t / ||w_t|| (the paper's "normalize activation", §5.4: policies on the unit
  // circle of w-space for K = 2), with the gradient through the normalisation (w_normalize.h)
  bool w_normalize = false;
  // transfer on a frozen Phi: parameter sets [0, frozen_sets) of every compositional layer, and
  // every layer that is not compositional, take no Adam step and no Polyak average (w and alpha
  // still learn); 0 = nothing frozen
  int frozen_sets = 0;

  uint64_t seed = 1;
};

// the paper's learner defaults that depend on the number of tasks (the struct's values above are
// MT10's): K = 5 parameter sets, 20 at MT50 (the paper's appendix, "PaCo (K=20)" on MT50-rand);
// a replay of 1e5 transitions per task (MT10's 1e6 in all; MT50: 5e6)
constexpr int64_t kPaperReplayPerTask = 100000;
int paper_K(int num_tasks);

// register every key of `cfg` (all but num_tasks, obs_dim, act_dim and seed, which the caller sets
// from its environment and root seed) into `t` as prefix + name, pointing into *cfg
void add_fields(util::ConfigTable& t, Config* cfg, const std::string& prefix);

// a named experiment: the paper defaults with `sets` applied (learner keys without prefix; the
// value "T" stands for num_tasks)
struct Preset {
  std::string name;
  std::string meaning;  // one line
  std::vector<std::pair<std::string, std::string>> sets;
};
// every preset, in a stable order
const std::vector<Preset>& presets();
// the preset names, in the same order
const std::vector<std::string>& preset_names();
// set `cfg` to the paper defaults for cfg->num_tasks tasks (paper_K, kPaperReplayPerTask) with
// the named preset applied (the problem shape is kept); unknown name -> util::Error
void apply_preset(const std::string& name, Config* cfg);

// every key in its type and range (prefix + name in messages), the problem shape, and the
// consistency between keys (e.g. onehot w needs K == T); failure -> one-line util::Error
void validate(const Config& cfg, const std::string& prefix = "");

}  // namespace paco
