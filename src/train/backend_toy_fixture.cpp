// The toy backend: a family of 10 point-reaching tasks and a linear policy-gradient learner with a
// per-task replay. Not a benchmark: it exists so the trainer (loop, logs, eval, checkpoints,
// resume) is tested in milliseconds, with the same interfaces the MT10 backend implements.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "train/backend.h"
#include "util/error.h"
#include "util/rng.h"
#include "util/bytes.h"

namespace app {
namespace {

constexpr int kTasks = 10, kObs = 8, kAct = 4;

// the toy task t: move a point in 3-d from a random start to the task's goal
class ToyEnvs : public TaskEnvs {
 public:
  ToyEnvs(uint64_t seed, const std::string& stream, uint64_t index, Backend::Copies copies,
          int episode_len, bool rand_goals)
      : num_envs_(kTasks * copies.count), episode_length_(episode_len), random_goals_(rand_goals) {
    task_.resize(num_envs_);
    rng_.resize(num_envs_);
    pos_.assign(num_envs_ * 3, 0);
    goal_.assign(num_envs_ * 3, 0);
    episode_step_.assign(num_envs_, 0);
    obs_.assign(num_envs_ * kObs, 0);
    next_obs_.assign(num_envs_ * kObs, 0);
    reward_.assign(num_envs_, 0);
    success_.assign(num_envs_, 0);
    terminated_.assign(num_envs_, 0);
    truncated_.assign(num_envs_, 0);
    for (int i = 0; i < num_envs_; ++i) {
      task_[i] = i / copies.count;
      const uint64_t id = (uint64_t)task_[i] * copies.total + copies.first + i % copies.count;
      rng_[i] = util::Rng::stream(seed, (stream + "/toy_env").c_str(), index * 100000 + id);
      reset(i);
      write_obs(i, obs_.data() + i * kObs);
    }
  }
  int size() const override { return num_envs_; }
  int obs_dim() const override { return kObs; }
  int act_dim() const override { return kAct; }
  const int32_t* task() const override { return task_.data(); }
  const float* obs() const override { return obs_.data(); }
  const float* next_obs() const override { return next_obs_.data(); }
  const float* reward() const override { return reward_.data(); }
  const uint8_t* success() const override { return success_.data(); }
  const uint8_t* terminated() const override { return terminated_.data(); }
  const uint8_t* truncated() const override { return truncated_.data(); }

  void step(const float* a) override {
    for (int i = 0; i < num_envs_; ++i) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        double ak = std::max(-1.0, std::min(1.0, (double)a[i * kAct + k]));
        pos_[i * 3 + k] += 0.05 * ak;
        double e = pos_[i * 3 + k] - goal_[i * 3 + k];
        d2 += e * e;
      }
      double d = std::sqrt(d2);
      reward_[i] = (float)(1.0 - d);
      success_[i] = d < 0.1;
      terminated_[i] = 0;
      truncated_[i] = ++episode_step_[i] >= episode_length_;
      write_obs(i, next_obs_.data() + i * kObs);
      if (truncated_[i]) reset(i);
      write_obs(i, obs_.data() + i * kObs);
    }
  }

  void save(util::ByteWriter& w) const override {
    w.put_vector(pos_);
    w.put_vector(goal_);
    w.put_vector(episode_step_);
    for (auto& r : rng_) w.put(r);
  }
  void load(util::ByteReader& r) override {
    r.get_array(pos_.data(), pos_.size());
    r.get_array(goal_.data(), goal_.size());
    r.get_array(episode_step_.data(), episode_step_.size());
    for (auto& g : rng_) g = r.get<util::Rng>();
    for (int i = 0; i < num_envs_; ++i) write_obs(i, obs_.data() + i * kObs);
  }

 private:
  void reset(int i) {
    episode_step_[i] = 0;
    for (int k = 0; k < 3; ++k) {
      pos_[i * 3 + k] = rng_[i].uniform(-0.3, 0.3);
      double base = 0.3 * std::sin(1.7 * task_[i] + 2.1 * k);
      goal_[i * 3 + k] = base + (random_goals_ ? rng_[i].uniform(-0.05, 0.05) : 0.0);
    }
  }
  void write_obs(int i, float* o) const {
    for (int k = 0; k < 3; ++k) {
      o[k] = (float)pos_[i * 3 + k];
      o[3 + k] = (float)goal_[i * 3 + k];
    }
    o[6] = (float)episode_step_[i] / episode_length_;
    o[7] = 1.0f;
  }
  int num_envs_, episode_length_;
  bool random_goals_;
  std::vector<int32_t> task_;
  std::vector<util::Rng> rng_;
  std::vector<double> pos_, goal_;                         // (N, 3)
  std::vector<int32_t> episode_step_;                      // (N) steps into the episode
  std::vector<float> obs_, next_obs_;                      // (N, kObs)
  std::vector<float> reward_;                              // (N)
  std::vector<uint8_t> success_, terminated_, truncated_;  // (N)
};

struct ToyConfig {
  int32_t batch_per_task = 16;
  int64_t replay_per_task = 5000;
  double lr = 0.05;
  double noise = 0.3;
};

// a linear Gaussian policy per task improved by reward-weighted regression on replayed data
class ToyLearner : public Learner {
 public:
  ToyLearner(const ToyConfig& c, uint64_t seed) : config_(c) {
    weights_.assign(kTasks * kAct * kObs, 0.0f);
    baseline_.assign(kTasks, 0.0f);
    noise_ = util::Rng::stream(seed, "toy/actor_noise");
    sample_ = util::Rng::stream(seed, "toy/replay_sample");
    size_t cap = (size_t)config_.replay_per_task;
    obs_.assign(kTasks * cap * kObs, 0);
    actions_.assign(kTasks * cap * kAct, 0);
    reward_.assign(kTasks * cap, 0);
    head_.assign(kTasks, 0);
    count_.assign(kTasks, 0);
  }
  int num_tasks() const override { return kTasks; }

  void act(const float* obs, const int32_t* task, int n, bool deterministic,
           float* actions) override {
    for (int i = 0; i < n; ++i) {
      const float* w = weights_.data() + task[i] * kAct * kObs;
      for (int a = 0; a < kAct; ++a) {
        float m = 0;
        for (int k = 0; k < kObs; ++k) m += w[a * kObs + k] * obs[i * kObs + k];
        if (!deterministic) m += (float)(config_.noise * noise_.normal());
        actions[i * kAct + a] = std::tanh(m);
      }
    }
  }

  void store(const float* obs, const float* actions, const float* reward, const float* next_obs,
             const uint8_t* terminal, const int32_t* task, int n) override {
    size_t cap = (size_t)config_.replay_per_task;
    for (int i = 0; i < n; ++i) {
      int t = task[i];
      size_t slot = t * cap + head_[t];
      std::memcpy(&obs_[slot * kObs], obs + i * kObs, kObs * sizeof(float));
      std::memcpy(&actions_[slot * kAct], actions + i * kAct, kAct * sizeof(float));
      reward_[slot] = reward[i];
      head_[t] = (head_[t] + 1) % cap;
      count_[t] = std::min<int64_t>(count_[t] + 1, cap);
    }
  }
  bool can_update() const override {
    for (auto c : count_)
      if (c < 1) return false;
    return true;
  }

  const paco::UpdateStats& update() override {
    size_t cap = (size_t)config_.replay_per_task;
    stats_.task.resize(kTasks);
    for (int t = 0; t < kTasks; ++t) {
      float* w = weights_.data() + t * kAct * kObs;
      float task_loss = 0;
      double rsum = 0;
      for (int b = 0; b < config_.batch_per_task; ++b) {
        size_t slot = t * cap + sample_.below(count_[t]);
        const float* o = &obs_[slot * kObs];
        float adv = reward_[slot] - baseline_[t];
        rsum += reward_[slot];
        // move the mean toward the replayed action where it did better than the baseline
        for (int a = 0; a < kAct; ++a) {
          float m = 0;
          for (int k = 0; k < kObs; ++k) m += w[a * kObs + k] * o[k];
          float err =
              std::atanh(std::max(-0.999f, std::min(0.999f, actions_[slot * kAct + a]))) - m;
          for (int k = 0; k < kObs; ++k)
            w[a * kObs + k] += (float)(config_.lr / config_.batch_per_task) * adv * err * o[k];
          task_loss += err * err / config_.batch_per_task;
        }
      }
      baseline_[t] = 0.9f * baseline_[t] + 0.1f * (float)(rsum / config_.batch_per_task);
      // the regression loss stands for both losses and J; no entropy, no maskout
      paco::TaskStats& ts = stats_.task[t];
      ts = paco::TaskStats{};
      ts.critic_loss = ts.J = task_loss;
      ts.actor_loss = -task_loss;
      ts.alpha = (float)config_.noise;
    }
    stats_.update_index = ++updates_;
    return stats_;
  }

  void save(CheckpointWriter& w, bool with_replay) const override {
    w.add("toy_learner", state_bytes());
    if (with_replay) {
      auto& r = w.section("toy_replay");
      r.put_vector(obs_);
      r.put_vector(actions_);
      r.put_vector(reward_);
      r.put_vector(head_);
      r.put_vector(count_);
    }
  }
  void load(const CheckpointReader& cr, bool with_replay) override {
    util::ByteReader r = cr.section("toy_learner");
    r.get_array(weights_.data(), weights_.size());
    r.get_array(baseline_.data(), baseline_.size());
    noise_ = r.get<util::Rng>();
    sample_ = r.get<util::Rng>();
    updates_ = r.get<int64_t>();
    r.expect_done();
    if (with_replay) {
      util::ByteReader q = cr.section("toy_replay");
      q.get_array(obs_.data(), obs_.size());
      q.get_array(actions_.data(), actions_.size());
      q.get_array(reward_.data(), reward_.size());
      q.get_array(head_.data(), head_.size());
      q.get_array(count_.data(), count_.size());
      q.expect_done();
    }
  }
  std::vector<uint8_t> state_bytes() const override {
    util::ByteWriter b;
    b.put_vector(weights_);
    b.put_vector(baseline_);
    b.put(noise_);
    b.put(sample_);
    b.put(updates_);
    return b.bytes();
  }
  size_t replay_size() const override {
    size_t n = 0;
    for (auto c : count_) n += (size_t)c;
    return n;
  }

 private:
  ToyConfig config_;
  std::vector<float> weights_;   // (T, A, O)
  std::vector<float> baseline_;  // (T)
  util::Rng noise_, sample_;
  int64_t updates_ = 0;
  paco::UpdateStats stats_;                    // of the last update
  std::vector<float> obs_, actions_, reward_;  // (T, cap, O), (T, cap, A), (T, cap)
  std::vector<int64_t> head_, count_;          // (T)
};

class ToyBackend : public Backend {
 public:
  explicit ToyBackend(const TrainConfig& train) : train_(train) {}
  void add_fields(ConfigTable& t) override {
    t.add_int("toy.batch_per_task", &config_.batch_per_task, 1, 1e6,
              "toy: rows per task per update");
    t.add_int("toy.replay_per_task", &config_.replay_per_task, 1, 1e8, "toy: replay rows per task");
    t.add_float("toy.lr", &config_.lr, 0, 10, "toy: step size");
    t.add_float("toy.noise", &config_.noise, 0, 10, "toy: action noise");
    // a test fixture: its keys work but stay out of --help and the docs
    for (const char* k : {"toy.batch_per_task", "toy.replay_per_task", "toy.lr", "toy.noise"})
      t.mark_hidden(k);
  }
  void apply_preset(const std::string& preset) override {}
  // its ten point-reaching tasks are its own: the benchmark key stays at its default
  void validate() override {
    if (train_.benchmark != "mt10")
      util::fail(
          "config key 'benchmark' = '%s': the toy backend has its own ten tasks (leave "
          "the key at mt10)",
          train_.benchmark.c_str());
  }
  std::vector<std::string> task_names() const override {
    std::vector<std::string> n;
    for (int i = 0; i < kTasks; ++i) n.push_back(util::fmt("toy%d", i));
    return n;
  }
  std::unique_ptr<TaskEnvs> make_envs(const TrainConfig& c, const std::string& stream,
                                      uint64_t index, Copies copies) override {
    return std::make_unique<ToyEnvs>((uint64_t)c.seed, stream, index, copies, c.episode_length,
                                     c.variation == "rand");
  }
  std::unique_ptr<Learner> make_learner(const TrainConfig& c) override {
    return std::make_unique<ToyLearner>(config_, (uint64_t)c.seed);
  }

 private:
  const TrainConfig& train_;  // the setup's trainer keys (the benchmark)
  ToyConfig config_;
};

}  // namespace

std::unique_ptr<Backend> make_toy_backend(const TrainConfig& train) {
  return std::make_unique<ToyBackend>(train);
}

}  // namespace app
