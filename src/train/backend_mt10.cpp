// The MT10 backend: env::VecEnv (one instance per task and copy, grouped by task) and the
// PaCo-SAC agent (paco::Agent) with its replay (sac::Replay). Its keys are the learner's
// (paco::Config, registered by pointer as "sac.<key>"), checked together by paco::validate().
#include <omp.h>

#include <algorithm>
#include <sstream>

#include "train/backend.h"
#include "env/registry.h"
#include "env/vec_env.h"
#include "paco/agent.h"
#include "paco/config.h"
#include "sac/replay.h"
#include "util/error.h"
#include "util/bytes.h"

namespace app {
namespace {

// the available MT10 tasks (all ten once every env module is linked)
std::vector<std::string> available_names() {
  std::vector<std::string> n;
  for (int i : env::available_tasks()) n.push_back(env::kMT10Names[i]);
  return n;
}

class Mt10Envs : public TaskEnvs {
 public:
  Mt10Envs(const TrainConfig& c, const std::string& stream, uint64_t index,
           Backend::Copies copies) {
    env::VecEnvConfig vc;
    auto names = available_names();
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
  void save(util::ByteWriter& w) const override { w.put_vector(env_->save_state()); }
  void load(util::ByteReader& r) override {
    std::vector<uint8_t> b;
    r.get_vector(b);
    env_->load_state(b);
  }
  uint64_t scene_hash() const override { return env_->scene_hash(); }
  int64_t fault_count() const override {
    int64_t n = 0;
    for (int i = 0; i < env_->size(); ++i)
      n += (int64_t)(env_->stats(i).nan_action_steps + env_->stats(i).divergences);
    return n;
  }

 private:
  std::unique_ptr<env::VecEnv> env_;
  std::vector<int32_t> task_;  // (N) task id (index into the available tasks)
};

// bytes of a stream-serialised object
template <typename F>
std::vector<uint8_t> to_bytes(F&& save) {
  std::ostringstream os(std::ios::binary);
  save(os);
  std::string s = os.str();
  return std::vector<uint8_t>(s.begin(), s.end());
}

class Mt10Learner : public Learner {
 public:
  explicit Mt10Learner(const paco::Config& cfg)
      : agent_(cfg),
        replay_(cfg.num_tasks, cfg.obs_dim, cfg.act_dim, cfg.replay_capacity,
                util::Rng::stream(cfg.seed, "replay").next()),
        noise_(util::Rng::stream(cfg.seed, "actor_noise")),
        T_(cfg.num_tasks) {
    batch_.resize(cfg.num_tasks, cfg.batch_per_task, cfg.obs_dim, cfg.act_dim);
    offset_.assign(T_ + 1, 0);
  }
  int num_tasks() const override { return T_; }

  // the actor's w (the one w of every net unless separate_w)
  std::vector<float> task_vectors(int* K) const override {
    *K = agent_.w_cols();
    return std::vector<float>(agent_.w_actor(), agent_.w_actor() + (size_t)T_ * *K);
  }

  bool set_task_vector(int task, const float* w, int K) override {
    if (K <= 0 || K != agent_.w_cols() || task < 0 || task >= T_) return false;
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
      std::fill(offset_.begin(), offset_.end(), 0);
      for (int i = 0; i < m; ++i) offset_[task[start + i] + 1]++;
      for (int t = 0; t < T_; ++t) offset_[t + 1] += offset_[t];
      agent_.act(obs + (size_t)start * O, offset_.data(), deterministic, &noise_,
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
    for (int t = 0; t < T_; ++t)
      if (replay_.size(t) < 1) return false;
    return true;
  }

  void update(UpdateStats& s) override {
    replay_.sample(&batch_);
    const paco::UpdateStats& u = agent_.update(batch_);
    s.alpha.resize(T_);
    s.task_loss.resize(T_);
    s.critic_loss = s.actor_loss = s.entropy = 0;
    for (int t = 0; t < T_; ++t) {
      const paco::TaskStats& ts = u.task[t];
      s.critic_loss += ts.critic_loss / T_;
      s.actor_loss += ts.actor_loss / T_;
      s.entropy += ts.entropy / T_;
      s.alpha[t] = ts.alpha;
      s.task_loss[t] = ts.J;
    }
    s.task_extreme.resize(T_);
    s.task_masked.resize(T_);
    s.task_reset.resize(T_);
    for (int t = 0; t < T_; ++t) {
      s.task_extreme[t] = u.task[t].extreme;
      s.task_masked[t] = u.task[t].masked;
      s.task_reset[t] = u.task[t].reset;
    }
    s.masked_tasks = u.num_masked;
    s.reset_tasks = u.num_reset;
    s.extreme_tasks = u.num_extreme;
  }

  bool state_finite(std::string* where) const override { return agent_.state_finite(where); }

  void save(CheckpointWriter& w, bool with_replay) const override {
    w.add("agent", to_bytes([&](std::ostream& o) { agent_.save(o); }));
    w.section("actor_noise").put(noise_);
    if (with_replay) w.add("replay", to_bytes([&](std::ostream& o) { replay_.save(o); }));
  }
  void load(const CheckpointReader& r, bool with_replay) override {
    load_stream(r, "agent", [&](std::istream& in) { agent_.load(in); });
    util::ByteReader n = r.section("actor_noise");
    noise_ = n.get<util::Rng>();
    n.expect_done();
    if (with_replay) load_stream(r, "replay", [&](std::istream& in) { replay_.load(in); });
  }
  std::vector<uint8_t> state_bytes() const override {
    auto b = to_bytes([&](std::ostream& o) { agent_.save(o); });
    const util::Rng& rr = const_cast<sac::Replay&>(replay_).rng();
    const uint8_t* p = (const uint8_t*)&noise_;
    b.insert(b.end(), p, p + sizeof noise_);
    p = (const uint8_t*)&rr;
    b.insert(b.end(), p, p + sizeof rr);
    return b;
  }
  size_t replay_size() const override { return (size_t)replay_.total_size(); }
  paco::Agent& agent() { return agent_; }
  const paco::Agent* paco_agent() const override { return &agent_; }

 private:
  template <typename F>
  static void load_stream(const CheckpointReader& r, const std::string& name, F&& load) {
    std::string bytes = r.section_bytes(name);
    std::istringstream in(bytes, std::ios::binary);
    load(in);
  }
  mutable paco::Agent agent_;
  sac::Replay replay_;
  sac::Batch batch_;
  util::Rng noise_;
  int T_;
  std::vector<int> offset_;  // (T+1) task-group offsets of an act() chunk
};

class Mt10Backend : public Backend {
 public:
  Mt10Backend() { cfg_.num_tasks = (int)available_names().size(); }

  void add_fields(ConfigTable& t) override { paco::add_fields(t, &cfg_, "sac."); }

  void apply_preset(const std::string& preset) override { paco::apply_preset(preset, &cfg_); }

  void validate() override {
    try {
      paco::validate(learner_config(0), "sac.");
    } catch (const util::Error& e) {
      util::fail("learner keys (sac.*): %s", e.what());
    }
  }

  std::vector<std::string> task_names() const override { return available_names(); }

  std::unique_ptr<TaskEnvs> make_envs(const TrainConfig& c, const std::string& stream,
                                      uint64_t index, Copies copies) override {
    return std::make_unique<Mt10Envs>(c, stream, index, copies);
  }
  std::unique_ptr<Learner> make_learner(const TrainConfig& c) override {
    return std::make_unique<Mt10Learner>(learner_config((uint64_t)c.seed));
  }

 private:
  paco::Config learner_config(uint64_t seed) const {
    paco::Config l = cfg_;
    l.num_tasks = (int)available_names().size();
    l.obs_dim = env::VecEnv::kObsDim;
    l.act_dim = env::VecEnv::kActDim;
    l.seed = seed;
    return l;
  }
  paco::Config cfg_;
};

}  // namespace

std::unique_ptr<Backend> make_mt10_backend() { return std::make_unique<Mt10Backend>(); }

}  // namespace app
