// The MT10 backend: env::VecEnv (one instance per task and copy, grouped by task) and the
// PaCo-SAC agent (paco::Agent) with its replay (sac::Replay), on the tasks of the run's benchmark
// (the `benchmark` key: MT10 by default, or MT50, MT1, any list) in the benchmark's order. Its
// keys are the learner's (paco::Config, registered by pointer as "sac.<key>"), checked together
// by paco::validate().
#include <omp.h>

#include <algorithm>

#include "train/backend.h"
#include "train/benchmark_key.h"
#include "env/registry.h"
#include "env/vec_env.h"
#include "paco/agent.h"
#include "paco/config.h"
#include "sac/replay.h"
#include "util/error.h"
#include "util/bytes.h"

namespace app {
namespace {

class Mt10Envs : public TaskEnvs {
 public:
  Mt10Envs(const TrainConfig& c, const std::string& stream, uint64_t index,
           Backend::Copies copies) {
    env::VecEnvConfig vc;
    vc.benchmark = benchmark_of(c);
    const std::vector<std::string>& names = vc.benchmark.tasks();
    for (size_t t = 0; t < names.size(); ++t)
      for (int k = copies.first; k < copies.first + copies.count; ++k) {
        vc.tasks.push_back(names[t]);
        vc.stream_ids.push_back((uint64_t)t * copies.total + k);
        task_.push_back((int32_t)t);
      }
    // the env's instance streams hang off a seed derived from (run seed, stream, index)
    vc.seed = util::Rng::stream((uint64_t)c.seed, ("env/" + stream).c_str(), index).next();
    vc.max_steps = c.episode_length;
    vc.variation = c.variation == "fixed"   ? env::Variation::mt10_fixed
                   : c.variation == "fresh" ? env::Variation::fresh
                                            : env::Variation::mt10_rand;
    vc.assets = c.assets;
    vc.threads = c.threads;
    env_ = std::make_unique<env::VecEnv>(vc);
    env_->reset_all();
  }
  int size() const override { return env_->size(); }
  int obs_dim() const override { return env::VecEnv::kObsDim; }
  int act_dim() const override { return env::VecEnv::kActDim; }
  const int32_t* task() const override { return task_.data(); }
  const float* obs() const override { return env_->obs(); }
  void step(const float* a) override { env_->step(a); }
  const float* next_obs() const override { return env_->next_obs(); }
  const float* reward() const override { return env_->reward(); }
  const uint8_t* success() const override { return env_->success(); }
  const uint8_t* terminated() const override { return env_->terminated(); }
  const uint8_t* truncated() const override { return env_->truncated(); }
  void save(util::ByteWriter& w) const override { env_->save_state(w); }
  void load(util::ByteReader& r) override { env_->load_state(r); }
  uint64_t scene_hash() const override { return env_->scene_hash(); }
  int64_t fault_count() const override {
    int64_t n = 0;
    for (int i = 0; i < env_->size(); ++i)
      n += (int64_t)(env_->stats(i).nan_action_steps + env_->stats(i).divergences);
    return n;
  }

 private:
  std::unique_ptr<env::VecEnv> env_;
  std::vector<int32_t> task_;  // (N) task id (index into the benchmark's tasks)
};

class Mt10Learner : public Learner {
 public:
  explicit Mt10Learner(const paco::Config& cfg)
      : agent_(cfg),
        replay_(cfg.num_tasks, cfg.obs_dim, cfg.act_dim, cfg.replay_capacity,
                util::Rng::stream(cfg.seed, "replay").next()),
        act_noise_(util::Rng::stream(cfg.seed, "actor_noise")),
        num_tasks_(cfg.num_tasks) {
    batch_.resize(cfg.num_tasks, cfg.batch_per_task, cfg.obs_dim, cfg.act_dim);
    act_offset_.assign(num_tasks_ + 1, 0);
  }
  int num_tasks() const override { return num_tasks_; }

  // the actor's w as the nets read it (the one w of every net unless separate_w; normalised
  // with sac.w_normalize)
  std::vector<float> task_vectors(int* K) const override {
    *K = agent_.w_cols();
    return agent_.w_in_use();
  }

  bool set_task_vector(int task, const float* w, int K) override {
    if (K <= 0 || K != agent_.w_cols() || task < 0 || task >= num_tasks_) return false;
    std::copy(w, w + K, agent_.w_actor() + (size_t)task * K);
    agent_.invalidate();
    return true;
  }

  void act(const float* obs, const int32_t* task, int n, bool deterministic,
           float* actions) override {
    const int O = agent_.config().obs_dim, A = agent_.config().act_dim;
    const int cap = agent_.batch_rows();
    // rows in chunks the agent's workspace holds; offsets of the task groups inside each chunk
    for (int start = 0; start < n; start += cap) {
      int m = std::min(cap, n - start);
      std::fill(act_offset_.begin(), act_offset_.end(), 0);
      for (int i = 0; i < m; ++i) act_offset_[task[start + i] + 1]++;
      for (int t = 0; t < num_tasks_; ++t) act_offset_[t + 1] += act_offset_[t];
      agent_.act(obs + (size_t)start * O, act_offset_.data(), deterministic, &act_noise_,
                 actions + (size_t)start * A);
    }
  }

  void store(const float* obs, const float* actions, const float* reward, const float* next_obs,
             const uint8_t* terminal, const int32_t* task, int n) override {
    const int O = agent_.config().obs_dim, A = agent_.config().act_dim;
    for (int i = 0; i < n; ++i)
      replay_.add(task[i], obs + (size_t)i * O, actions + (size_t)i * A, reward[i],
                  next_obs + (size_t)i * O, terminal[i] != 0);
  }
  bool can_update() const override {
    for (int t = 0; t < num_tasks_; ++t)
      if (replay_.size(t) < 1) return false;
    return true;
  }

  const paco::UpdateStats& update() override {
    replay_.sample(&batch_);
    return agent_.update(batch_);
  }

  bool state_finite(std::string* where) const override { return agent_.state_finite(where); }

  void save(CheckpointWriter& w, bool with_replay) const override {
    agent_.save(w.section("agent"));
    w.section("actor_noise").put(act_noise_);
    if (with_replay) replay_.save(w.section("replay"));
  }
  void load(const CheckpointReader& r, bool with_replay) override {
    util::ByteReader agent = r.section("agent");
    agent_.load(agent);
    agent.expect_done();
    util::ByteReader noise = r.section("actor_noise");
    act_noise_ = noise.get<util::Rng>();
    noise.expect_done();
    if (with_replay) {
      util::ByteReader replay = r.section("replay");
      replay_.load(replay);
      replay.expect_done();
    }
  }
  std::vector<uint8_t> state_bytes() const override {
    util::ByteWriter b;
    agent_.save(b);
    b.put(act_noise_);
    b.put(replay_.rng());
    return std::move(b.bytes());
  }
  size_t replay_size() const override { return (size_t)replay_.total_size(); }
  const paco::Agent* paco_agent() const override { return &agent_; }
  paco::Agent* mutable_paco_agent() override { return &agent_; }

 private:
  paco::Agent agent_;
  sac::Replay replay_;
  sac::Batch batch_;
  util::Rng act_noise_;  // the acting policy's noise stream
  int num_tasks_;
  std::vector<int> act_offset_;  // (T+1) task-group offsets of an act() chunk
};

class Mt10Backend : public Backend {
 public:
  explicit Mt10Backend(const TrainConfig& train) : train_(train) {}

  void add_fields(ConfigTable& t) override { paco::add_fields(t, &cfg_, "sac."); }

  // the paper's learner defaults for the benchmark's number of tasks, then the preset
  void apply_preset(const std::string& preset) override {
    cfg_.num_tasks = preset_tasks_ = benchmark_of(train_).size();
    paco::apply_preset(preset, &cfg_);
  }

  void validate() override {
    const env::Benchmark b = benchmark_of(train_);
    // the preset's K = T and the profile's per-task sizes were resolved for the preset's T
    if (b.size() != preset_tasks_)
      util::fail(
          "config key 'benchmark' = '%s' (%d tasks) was set after the preset and profile "
          "were applied for %d tasks: give it as --benchmark (before the preset)",
          train_.benchmark.c_str(), b.size(), preset_tasks_);
    try {
      paco::validate(learner_config(train_, 0), "sac.");
    } catch (const util::Error& e) {
      util::fail("learner keys (sac.*): %s", e.what());
    }
  }

  std::vector<std::string> task_names() const override { return benchmark_of(train_).tasks(); }

  std::unique_ptr<TaskEnvs> make_envs(const TrainConfig& c, const std::string& stream,
                                      uint64_t index, Copies copies) override {
    return std::make_unique<Mt10Envs>(c, stream, index, copies);
  }
  std::unique_ptr<Learner> make_learner(const TrainConfig& c) override {
    return std::make_unique<Mt10Learner>(learner_config(c, (uint64_t)c.seed));
  }
  size_t planned_learner_bytes() const override {
    const paco::Config l = learner_config(train_, 0);
    return paco::Agent::planned_bytes(l) +
           (size_t)sac::Replay::planned_bytes(l.num_tasks, l.obs_dim, l.act_dim, l.replay_capacity);
  }

 private:
  // the learner keys with the problem shape of c's benchmark
  paco::Config learner_config(const TrainConfig& c, uint64_t seed) const {
    paco::Config l = cfg_;
    l.num_tasks = benchmark_of(c).size();
    l.obs_dim = env::VecEnv::kObsDim;
    l.act_dim = env::VecEnv::kActDim;
    l.seed = seed;
    return l;
  }
  const TrainConfig& train_;  // the setup's trainer keys (the benchmark)
  paco::Config cfg_;
  int preset_tasks_ = 10;  // the number of tasks the preset and profile were applied for
};

}  // namespace

std::unique_ptr<Backend> make_mt10_backend(const TrainConfig& train) {
  return std::make_unique<Mt10Backend>(train);
}

}  // namespace app
