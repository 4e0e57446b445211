// N Sawyer task instances in one process, stepped together with an OpenMP loop over instances
// into preallocated batch buffers, with auto-reset at episode end.
//
// Schedule (more than one thread): the scenes' step costs differ several-fold (MT50: a plain reach
// against a door with its contacts), so a fixed split of the instances leaves a thread idle while
// the other finishes the costly ones. `balanced` (the default) hands the instances out one at a
// time (OpenMP dynamic), costliest first by each instance's measured step CPU time (a running
// mean): the last ones handed out are the cheapest, so the threads finish within about one cheap
// step of each other. `round_robin` is the fixed static split (chunks of 1), kept for comparison.
//
// Determinism: each instance has its own util::Rng stream ("env", i) from one seed, and nothing in
// step() depends on the thread that runs an instance, so the same seed gives bit-identical
// rollouts for any thread count.
//
// Action sanitising rule: a non-finite action component (NaN, +-inf) is replaced by 0 before the
// step; the instance's nan_action_steps counter counts the steps where that happened.
// Divergence rule: if a MuJoCo warning is raised during an instance's step, or its qpos/qvel/obs
// become non-finite, the step reports the previous observation as next_obs, reward 0, success 0,
// truncated 1, and the instance is reset (counted in divergences). No NaN leaves step().
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "env/benchmark.h"
#include "env/sawyer.h"
#include "env/task.h"
#include "env/task_vectors.h"
#include "util/rng.h"
#include "util/bytes.h"

namespace env {

// (the mt10_ names predate other benchmarks: they pick among the benchmark's 50 goal vectors per
// task, MT10(seed=0)'s for MT10)
enum class Variation {
  mt10_rand,   // each reset picks one of the task's 50 benchmark vectors (instance stream)
  mt10_fixed,  // one of the 50 chosen per instance at construction, kept for the whole run
  fresh,       // a new uniform draw per reset from the instance stream (with rejection)
};

struct VecEnvConfig {
  Benchmark benchmark;  // the task list and its goal vectors (default MT10)
  // task per instance, each one of the benchmark's (copies allowed, any order); empty = one
  // instance per benchmark task in benchmark order
  std::vector<std::string> tasks;
  std::string assets;  // "" = our scenes; else a Meta-World V2 assets dir
  uint64_t seed = 0;
  // instance i's RNG stream id under seed (empty: i); lets a run of instances be split into parts
  // that draw exactly what the whole would
  std::vector<uint64_t> stream_ids;
  int max_steps = 150;  // time limit (1..500)
  Variation variation = Variation::mt10_rand;
  int threads = 1;  // OpenMP threads for step()/reset_all()
};

// per-instance episode bookkeeping and counters
struct InstanceStats {
  uint64_t nan_action_steps = 0;  // steps with a sanitised non-finite action component
  uint64_t divergences = 0;       // resets forced by a MuJoCo warning or non-finite state
  uint64_t episodes = 0;          // finished episodes
};

// how step() and reset_all() spread the instances over the threads (see the top of this file)
enum class Schedule { balanced, round_robin };

class VecEnv {
 public:
  static constexpr int kObsDim = 39;
  static constexpr int kActDim = 4;

  explicit VecEnv(const VecEnvConfig& cfg);
  ~VecEnv();

  int size() const { return n_; }
  // fingerprint of every instance's compiled scene, in order (checkpoints compare it on resume)
  uint64_t scene_hash() const;
  int max_steps() const { return cfg_.max_steps; }
  void set_threads(int t) { cfg_.threads = t < 1 ? 1 : t; }
  // the thread schedule (never changes a result: each instance owns its state and stream)
  void set_schedule(Schedule s) { schedule_ = s; }
  Schedule schedule() const { return schedule_; }
  // (N,) each instance's running mean step time, CPU seconds (what `balanced` orders by)
  const double* step_cost() const { return step_cost_.data(); }
  // (N,) CPU seconds of each instance's steps (with their auto-resets) since construction or the
  // last clear_step_seconds()
  const double* step_seconds() const { return step_seconds_.data(); }
  void clear_step_seconds();

  // reset every instance (new episode); fills obs()
  void reset_all();
  // step all instances with actions (N, 4); fills the batch buffers below
  void step(const float* actions);

  //---- batch buffers (valid after reset_all/step) ----
  const float* obs() const { return obs_.data(); }            // (N, 39) observation to act on
  const float* next_obs() const { return next_obs_.data(); }  // (N, 39) reached by the last step
  const float* reward() const { return reward_.data(); }      // (N,)
  const uint8_t* success() const { return success_.data(); }  // (N,) per-step success
  const uint8_t* terminated() const { return terminated_.data(); }   // (N,) always 0
  const uint8_t* truncated() const { return truncated_.data(); }     // (N,) time limit / recovery
  const uint8_t* episode_done() const { return truncated_.data(); }  // (N,) step ended episode
  // of the episode that the last step belonged to (final values when episode_done)
  const uint8_t* episode_success() const { return ep_success_.data(); }  // (N,) success so far
  const double* episode_return() const { return ep_return_.data(); }     // (N,)
  const int32_t* episode_length() const { return ep_length_.data(); }    // (N,)
  const int32_t* first_success_step() const { return ep_first_success_.data(); }  // (N,), -1 none
  const int32_t* task_index() const { return task_index_.data(); }  // (N,) benchmark index
  const StepInfo* info() const { return info_.data(); }             // (N,) info of last step

  //---- per instance ----
  const Benchmark& benchmark() const { return cfg_.benchmark; }
  // instance i's task name (the benchmark's entry task_index()[i])
  const std::string& task_name(int i) const { return cfg_.benchmark.tasks()[task_index_[i]]; }
  SawyerEnv& instance(int i) { return *envs_[i]; }
  const InstanceStats& stats(int i) const { return stats_[i]; }
  // current double observation of instance i (the one obs() holds as float)
  const double* obs_double(int i) const { return obs_d_.data() + (size_t)i * kObsDim; }
  // the task vector of instance i's current episode (6 doubles)
  const double* task_vector(int i) const { return vec_.data() + (size_t)i * 6; }

  //---- checkpoints ----
  // everything a bit-identical continuation needs (a section of the trainer checkpoint)
  void save_state(util::ByteWriter& out) const;
  // restore; a state from a different layout (N, tasks, scenes) throws util::Error
  void load_state(util::ByteReader& in);

 private:
  // choose the next task vector of instance i and reset it into obs_d_
  void reset_instance(int i);
  void step_instance(int i, const float* act);
  // runs body(i) for every instance on cfg_.threads threads by the schedule; a step's calls are
  // timed into step_cost_ and step_seconds_ and order_ re-sorted by cost after them
  template <class Body>
  void for_instances(bool is_step, Body&& body);

  VecEnvConfig cfg_;
  int n_ = 0;
  std::vector<std::unique_ptr<SawyerEnv>> envs_;
  std::vector<util::Rng> rng_;          // (N,) instance streams
  std::vector<InstanceStats> stats_;    // (N,)
  std::vector<int32_t> fixed_index_;    // (N,) mt10_fixed choice
  std::vector<double> goal_vectors_;    // (tasks * 50, 6) the benchmark's goal vectors
  std::vector<SamplingSpec> sampling_;  // (N,) each instance's sampling facts (fresh mode)
  std::vector<double> vec_;             // (N, 6) current task vectors
  std::vector<double> obs_d_;           // (N, 39) current observation (double)
  std::vector<float> obs_, next_obs_;   // (N, 39)
  std::vector<float> reward_;           // (N,)
  std::vector<uint8_t> success_, terminated_, truncated_, ep_success_;  // (N,)
  std::vector<double> ep_return_;                                       // (N,)
  std::vector<int32_t> ep_length_, ep_first_success_, task_index_;      // (N,)
  std::vector<StepInfo> info_;                                          // (N,)
  Schedule schedule_ = Schedule::balanced;
  std::vector<double> step_cost_;     // (N,) running mean step seconds per instance
  std::vector<double> step_seconds_;  // (N,) summed step and reset seconds per instance
  std::vector<int32_t> order_;        // (N,) instances by decreasing step_cost_
};

}  // namespace env
