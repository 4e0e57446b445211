// The learner's keys (registered by pointer into the one key table), its presets and validation.
#include "paco/config.h"

#include <cmath>

#include "nn/bf16_gemm.h"
#include "util/config_table.h"
#include "util/error.h"

namespace paco {

void add_fields(util::ConfigTable& t, Config* c, const std::string& p) {
  // registration order is part of the learning hash of every checkpoint: append, never reorder
  const double inf = INFINITY;
  t.add_int(p + "hidden", &c->hidden, 1, 16384, "hidden units per layer of actor and critics");
  t.add_int(p + "hidden_layers", &c->hidden_layers, 1, 16, "hidden layers of actor and critics");
  t.add_choice(p + "layout", &c->layout,
               {"ac-shared", "actor-only", "output-only", "shared", "multi-head", "single-task"},
               "which layers are compositional: every layer of actor and critics, the actor "
               "only, the output layers only, none (K = 1: MT-SAC), per-task heads (MH-SAC), "
               "T independent nets");
  t.add_int(p + "K", &c->K, 1, 256, "parameter sets per compositional layer");
  t.add_choice(p + "w_init", &c->w_init, {"normal", "onehot"},
               "initial task vectors w: normal N(0, 1) or onehot (needs K = T)");
  t.add_bool(p + "learn_w", &c->learn_w, "false: w stays at its initial value");
  t.add_bool(p + "separate_w", &c->separate_w,
             "true: the actor and the critics each own a w (default: one shared w)");
  t.add_bool(p + "polyak_w", &c->polyak_w,
             "true: the target critics read a Polyak copy of w (default: the live w)");
  t.add_bool(p + "identical_init", &c->identical_init,
             "the K sets of every layer start as copies of one initialisation");
  t.add_bool(p + "append_task_id", &c->append_task_id,
             "append a one-hot task id to the network inputs");
  t.add_choice(p + "precision", &c->precision, {"fp32", "bf16"},
               "GEMM precision: fp32 (the paper's) or bf16 (opt-in, needs AVX-512 BF16)");
  t.add_bool(p + "maskout", &c->maskout, "loss maskout: leave a task with J > epsilon out");
  t.add_bool(p + "reset", &c->reset, "w-reset: re-draw a masked task's w (needs maskout)");
  t.add_float(p + "loss_threshold", &c->loss_threshold, 0, inf,
              "epsilon: a task with J_tau > epsilon is extreme", true);
  t.add_choice(p + "reset_beta", &c->reset_beta, {"dirichlet", "uniform-normalised"},
               "reset weights: dirichlet (the paper) or uniform-normalised (the reference code)");
  t.add_bool(p + "reset_adam", &c->reset_adam, "zero the reset task's Adam moments of w");
  t.add_bool(p + "stop_relaunch", &c->stop_relaunch,
             "report (never mask) when a task loss exceeds epsilon (the baselines' detector)");
  t.add_int(p + "batch_per_task", &c->batch_per_task, 1, 1e6,
            "replay rows per task in a batch (batch = T x this)");
  t.add_float(p + "gamma", &c->gamma, 0, 1, "discount");
  t.add_float(p + "tau", &c->tau, 0, 1, "Polyak rate of the target critics", true);
  t.add_float(p + "actor_lr", &c->actor_lr, 0, inf, "Adam learning rate of the actor", true);
  t.add_float(p + "critic_lr", &c->critic_lr, 0, inf, "Adam learning rate of the critics", true);
  t.add_float(p + "w_lr", &c->w_lr, 0, inf, "Adam learning rate of w", true);
  t.add_float(p + "alpha_lr", &c->alpha_lr, 0, inf,
              "Adam learning rate of the per-task temperatures (the reference: 1e-4)", true);
  t.add_bool(p + "adam_tf_eps", &c->adam_tf_eps,
             "TensorFlow-style Adam epsilon (inside the step, as the reference)");
  t.add_float(p + "adam_eps", &c->adam_eps, 0, inf, "Adam epsilon", true);
  t.add_float(p + "target_entropy", &c->target_entropy, util::kAnyLo, util::kAnyHi,
              "target entropy of the temperature step (-|A|)");
  t.add_float(p + "log_alpha_init", &c->log_alpha_init, util::kAnyLo, util::kAnyHi,
              "initial log alpha of every task");
  t.add_bool(p + "log_alpha_cap", &c->log_alpha_cap, "clamp log alpha <= 0 after each step");
  t.add_bool(p + "log_alpha_floor", &c->log_alpha_floor, "read alpha as exp(max(log alpha, -10))");
  t.add_bool(p + "actor_sees_updated_critics", &c->actor_sees_updated_critics,
             "false: one parameter snapshot per update; true: the actor reads the stepped critics");
  t.add_float(p + "log_std_min", &c->log_std_min, util::kAnyLo, util::kAnyHi,
              "lower clip of the policy's log std");
  t.add_float(p + "log_std_max", &c->log_std_max, util::kAnyLo, util::kAnyHi,
              "upper clip of the policy's log std");
  t.add_int(p + "replay_capacity", &c->replay_capacity, 1, 1e15,
            "replay transitions in total, split evenly over the tasks (the presets: 1e5 per task)");
  t.add_bool(p + "actor_two_step", &c->actor_two_step,
             "actor and alpha losses on s and s' of each transition (2N states), the critic loss "
             "at half weight: the reference's length-2 sequences");
  // added after checkpoints existed: off, it keeps their learning hash
  t.mark_hash_neutral(p + "actor_two_step", false);
  // keys added after runs were checkpointed: out of the learning hash at their defaults, so
  // those runs still resume
  t.add_bool(p + "w_normalize", &c->w_normalize,
             "every net reads w / ||w|| (policies on the unit circle for K = 2; the paper's "
             "subspace study), gradients through the normalisation");
  t.mark_hash_neutral(p + "w_normalize", false);
  t.add_int(p + "frozen_sets", &c->frozen_sets, 0, 256,
            "transfer: parameter sets [0, n) of the compositional layers and every other layer "
            "are frozen (no Adam step, no Polyak average); 0 = none");
  t.mark_hash_neutral(p + "frozen_sets", 0);
}

int paper_K(int num_tasks) { return num_tasks >= 50 ? 20 : 5; }

// the presets: each starts from the paper defaults (Config{}) and changes only what it names
const std::vector<Preset>& presets() {
  static const std::vector<Preset> p = {
      {"paco", "PaCo: K=5 in every actor/critic layer, shared w, loss maskout + w-reset", {}},
      {"paco-maskout", "PaCo with loss maskout only (no w-reset)", {{"reset", "false"}}},
      {"paco-vanilla",
       "PaCo without maskout and without w-reset",
       {{"maskout", "false"}, {"reset", "false"}}},
      {"paco-k3", "PaCo with K=3", {{"K", "3"}}},
      {"paco-k8", "PaCo with K=8", {{"K", "8"}}},
      {"paco-k10-onehot",
       "PaCo with K=T=10 and one-hot initial w (learned)",
       {{"K", "10"}, {"w_init", "onehot"}}},
      {"paco-output-only",
       "PaCo with only the output layers of actor and critics compositional",
       {{"layout", "output-only"}}},
      {"paco-actor-only",
       "PaCo actor, critics plain MT-SAC nets (one-hot appended)",
       {{"layout", "actor-only"}}},
      // the reference code's MT10 learner settings where they differ from ours
      // (paco_reference.md §2-§3; docs/training.md has the table; run sizes: --profile reference)
      {"paco-reference",
       "PaCo with the reference code's learner settings: target entropy 4 ln 0.2, alpha lr 1e-4 "
       "with log alpha in [-10, 0], TF-style Adam eps 1e-7, two-step actor/alpha losses, "
       "normalised-uniform w-reset",
       {{"target_entropy", "-6.437751649736401"},
        {"alpha_lr", "1e-4"},
        {"log_alpha_cap", "true"},
        {"log_alpha_floor", "true"},
        {"adam_tf_eps", "true"},
        {"adam_eps", "1e-7"},
        {"actor_two_step", "true"},
        {"reset_beta", "uniform-normalised"}}},
      {"mt-sac",
       "MT-SAC: K=1 shared nets, one-hot task id appended, stop-relaunch detector",
       {{"layout", "shared"},
        {"K", "1"},
        {"w_init", "normal"},
        {"learn_w", "false"},
        {"append_task_id", "true"},
        {"maskout", "false"},
        {"reset", "false"},
        {"stop_relaunch", "true"}}},
      {"mh-sac",
       "MH-SAC: shared trunk, per-task output layer (K=T one-hot w), one-hot input",
       {{"layout", "multi-head"},
        {"K", "T"},
        {"w_init", "onehot"},
        {"learn_w", "false"},
        {"identical_init", "false"},
        {"append_task_id", "true"},
        {"maskout", "false"},
        {"reset", "false"},
        {"stop_relaunch", "true"}}},
      {"single-task-sac",
       "T independent SAC nets: K=T, fixed one-hot w, independent init",
       {{"layout", "single-task"},
        {"K", "T"},
        {"w_init", "onehot"},
        {"learn_w", "false"},
        {"identical_init", "false"},
        {"append_task_id", "false"},
        {"maskout", "false"},
        {"reset", "false"},
        {"stop_relaunch", "true"}}},
      {"paco-subspace",
       "PaCo with K=2 and w normalised onto the unit circle (the paper's 3-task subspace study)",
       {{"K", "2"}, {"w_normalize", "true"}}},
  };
  return p;
}

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& p : presets()) n.push_back(p.name);
    return n;
  }();
  return names;
}

void apply_preset(const std::string& name, Config* cfg) {
  for (const auto& p : presets()) {
    if (name != p.name) continue;
    // the paper defaults for T tasks with the problem shape kept (presets with K = T need T)
    Config c;
    c.num_tasks = cfg->num_tasks;
    c.obs_dim = cfg->obs_dim;
    c.act_dim = cfg->act_dim;
    c.K = paper_K(c.num_tasks);
    c.replay_capacity = kPaperReplayPerTask * c.num_tasks;
    util::ConfigTable t;
    add_fields(t, &c, "");
    for (const auto& [key, value] : p.sets)
      t.set_text(key, value == "T" ? std::to_string(c.num_tasks) : value, "preset " + p.name);
    *cfg = c;
    return;
  }
  std::string all;
  for (const auto& n : preset_names()) all += (all.empty() ? "" : ", ") + n;
  util::fail("unknown preset '%s' (expected one of: %s)", name.c_str(), all.c_str());
}

void validate(const Config& c, const std::string& prefix) {
  // each key on its own: type and range as the table has them (values may have been set directly)
  Config copy = c;
  util::ConfigTable t;
  add_fields(t, &copy, prefix);
  t.check_values("config");
  // the problem shape and the keys together
  auto need = [](bool ok, const char* what) {
    if (!ok) util::fail("config: %s", what);
  };
  need(c.num_tasks >= 1 && c.num_tasks <= 1000, "num_tasks must be in [1, 1000]");
  need(c.obs_dim >= 1 && c.act_dim >= 1, "obs_dim and act_dim must be >= 1");
  need(c.layout != "shared" || c.K == 1, "layout=shared (MT-SAC) needs K=1");
  need((c.layout != "multi-head" && c.layout != "single-task") || c.K == c.num_tasks,
       "layout=multi-head/single-task needs K = num_tasks");
  need(c.w_init != "onehot" || c.K == c.num_tasks, "w_init=onehot needs K = num_tasks");
  need(c.precision != "bf16" || nn::bf16_native(),
       "precision=bf16 needs a CPU (and a build) with AVX-512 BF16; this one has none");
  need(!c.reset || c.maskout, "reset=true needs maskout=true (reset acts on masked tasks)");
  need(c.log_std_min < c.log_std_max, "log_std_min must be < log_std_max");
  need(c.replay_capacity >= c.num_tasks, "replay_capacity must be >= num_tasks");
  const bool compositional =
      c.layout == "ac-shared" || c.layout == "actor-only" || c.layout == "output-only";
  need(!c.w_normalize || (compositional && c.learn_w),
       "w_normalize=true needs a compositional layout (ac-shared, actor-only, output-only) "
       "with learn_w=true");
  need(!c.w_normalize || (!c.separate_w && !c.polyak_w),
       "w_normalize=true needs separate_w=false and polyak_w=false (one w, read live)");
  need(c.frozen_sets <= c.K, "frozen_sets must be <= K");
}

}  // namespace paco
