// What the trainer drives, as two small interfaces: the batched task environments and the learner
// (actor + replay + update). The MT10 backend (named for its first benchmark: it runs any of
// env::Benchmark's, the `benchmark` key) wraps env::VecEnv and the PaCo-SAC agent; the toy
// backend (a point-reaching task family and a linear learner) exists so the trainer's loop,
// checkpoints and resume can be tested in milliseconds. A backend also owns its config keys
// (joined to the trainer's table) and the learner side of the presets.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "paco/update_stats.h"
#include "run/checkpoint.h"
#include "config/config.h"

namespace paco {
class Agent;
}

namespace app {

// N instances, grouped by task (instance i runs task task()[i], non-decreasing in i)
class TaskEnvs {
 public:
  virtual ~TaskEnvs() = default;
  virtual int size() const = 0;  // N
  virtual int obs_dim() const = 0;
  virtual int act_dim() const = 0;
  virtual const int32_t* task() const = 0;  // (N) task id of each instance
  virtual const float* obs() const = 0;     // (N, obs_dim) observation to act on
  // step every instance; episodes that end are reset automatically (obs() then holds the first
  // observation of the new episode, next_obs() the last one of the old)
  virtual void step(const float* actions) = 0;       // actions (N, act_dim) in [-1, 1]
  virtual const float* next_obs() const = 0;         // (N, obs_dim) observation reached
  virtual const float* reward() const = 0;           // (N)
  virtual const uint8_t* success() const = 0;        // (N) success at this step
  virtual const uint8_t* terminated() const = 0;     // (N) true terminal (never for Meta-World)
  virtual const uint8_t* truncated() const = 0;      // (N) time limit reached at this step
  virtual void save(util::ByteWriter& w) const = 0;  // every instance's state and RNG
  virtual void load(util::ByteReader& r) = 0;
  virtual int64_t fault_count() const { return 0; }  // recovered NaN actions / diverged sims
  // fingerprint of the simulated scenes (0: none to check); a checkpoint resumes only on equal
  virtual uint64_t scene_hash() const { return 0; }
};

class Learner {
 public:
  virtual ~Learner() = default;
  virtual int num_tasks() const = 0;
  // actions for n rows grouped by task; deterministic: tanh of the mean; otherwise sampled with
  // the learner's own noise stream
  virtual void act(const float* obs, const int32_t* task, int n, bool deterministic,
                   float* actions) = 0;  // obs (n, obs_dim), task (n), actions (n, act_dim)
  // add n transitions to the replay (terminal = terminated only: truncation bootstraps)
  virtual void store(const float* obs, const float* actions, const float* reward,
                     const float* next_obs, const uint8_t* terminal, const int32_t* task,
                     int n) = 0;
  virtual bool can_update() const = 0;  // enough data in the replay for one batch
  // one update on a batch from the replay; the statistics stay valid until the next update
  virtual const paco::UpdateStats& update() = 0;
  // the whole learner state (parameters, targets, optimiser moments, w, alpha) finite; if not,
  // *where names the first non-finite part. A full scan: the trainer calls it only when an
  // update's statistics are non-finite and before each checkpoint.
  virtual bool state_finite(std::string* where) const {
    (void)where;
    return true;
  }
  // everything a bit-identical continuation needs, as checkpoint sections
  virtual void save(CheckpointWriter& w, bool with_replay) const = 0;
  virtual void load(const CheckpointReader& r, bool with_replay) = 0;
  // the learnable state (parameters, optimiser moments, alpha, w, RNGs) as bytes, for dumps
  virtual std::vector<uint8_t> state_bytes() const = 0;
  virtual size_t replay_size() const = 0;
  // the learned compositional vectors w (T, K) row by row, and K; K = 0 (and no values) for
  // methods without a w (MT-SAC, MH-SAC, single-task SAC)
  // the PaCo-SAC agent behind this learner (export, render); null for other learners
  virtual const paco::Agent* paco_agent() const { return nullptr; }
  // the same, to write into (transfer: the source's parameter sets copied in)
  virtual paco::Agent* mutable_paco_agent() { return nullptr; }
  virtual std::vector<float> task_vectors(int* K) const {
    *K = 0;
    return {};
  }
  // replace task t's w by w (K values), e.g. to act with a sampled policy; false (nothing
  // changed) for methods without a w or a K other than theirs
  virtual bool set_task_vector(int task, const float* w, int K) { return false; }
};

// A backend reads its tasks from the trainer's config it was made for (TrainConfig::benchmark,
// which make_setup sets before the preset and profile): task_names(), make_envs() and
// make_learner() all follow that key, the learner's shape (one-hot width, per-task parameters,
// per-task alpha, batch = batch_per_task x T, replay rings) included.
class Backend {
 public:
  virtual ~Backend() = default;
  // register the learner's and env's keys (prefixed, e.g. "sac.batch_per_task")
  virtual void add_fields(ConfigTable& t) = 0;
  // set the learner/env keys to a preset's (the profile is applied by the caller, through the
  // table, after this)
  virtual void apply_preset(const std::string& preset) = 0;
  // check the learner/env keys together (after every override), the benchmark included,
  // one-line util::Error
  virtual void validate() {}
  // the tasks in the order of the task ids (the benchmark's order)
  virtual std::vector<std::string> task_names() const = 0;
  // envs for training ("train") or evaluation ("eval", index = evaluation number): copies
  // [c.first, c.first + c.count) of `c.total` per task, task-major; copy k of task t has its own
  // stream derived from (seed, stream, index, t·total + k), so parts draw what the whole would
  struct Copies {
    int first = 0, count = 1, total = 1;
  };
  virtual std::unique_ptr<TaskEnvs> make_envs(const TrainConfig& c, const std::string& stream,
                                              uint64_t index, Copies copies) = 0;
  virtual std::unique_ptr<Learner> make_learner(const TrainConfig& c) = 0;
  // the bytes the learner will charge to the memory budget (nets, optimiser, update workspace,
  // replay), from the keys as they are now, before anything is built; 0 where not planned
  virtual size_t planned_learner_bytes() const { return 0; }
};

// "mt10" (the real one) or "toy" (tests), reading its tasks from `train` (kept by reference: it
// must outlive the backend, as a Setup's does)
std::unique_ptr<Backend> make_backend(const std::string& name, const TrainConfig& train);

}  // namespace app
