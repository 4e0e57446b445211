// Small agents and random batches shared by the PaCo agent suites (test code only).
#pragma once
#include <cstdint>
#include <vector>

#include "paco/config.h"
#include "sac/replay.h"
#include "util/rng.h"

namespace test_util {

// a small agent config of a preset (3 tasks, 2 x 16 nets, 8 rows per task) with the given seed
inline paco::Config small_paco_config(const char* preset, uint64_t seed) {
  paco::Config c;
  c.num_tasks = 3;
  paco::apply_preset(preset, &c);
  c.obs_dim = 6;
  c.act_dim = 2;
  c.hidden = 16;
  c.hidden_layers = 2;
  c.batch_per_task = 8;
  c.target_entropy = -2;
  c.replay_capacity = 3000;
  c.seed = seed;
  return c;
}

// a random task-grouped batch from the named stream
inline sac::Batch random_paco_batch(const paco::Config& c, uint64_t seed, const char* stream) {
  sac::Batch b;
  b.resize(c.num_tasks, c.batch_per_task, c.obs_dim, c.act_dim);
  util::Rng r = util::Rng::stream(seed, stream);
  for (auto& x : b.obs) x = (float)r.normal();
  for (auto& x : b.next_obs) x = (float)r.normal();
  for (auto& x : b.act) x = (float)r.uniform(-0.9, 0.9);
  for (auto& x : b.reward) x = (float)r.uniform();
  for (auto& x : b.terminal) x = r.uniform() < 0.1 ? 1.f : 0.f;
  return b;
}

// n floats from p, copied
inline std::vector<float> flat(const float* p, size_t n) { return std::vector<float>(p, p + n); }

}  // namespace test_util
