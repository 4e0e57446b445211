#include "env/task_vectors.h"

namespace env {

double NumpyLegacyRng::next_double() {
  uint32_t a = mt() >> 5, b = mt() >> 6;
  return (a * 67108864.0 + b) / 9007199254740992.0;
}

void NumpyLegacyRng::uniform(const TaskSpec& spec, double* out) {
  draw_task_vector(spec, [this] { return next_double(); }, out);
}

// spec §2: obj/goal ranges of each task's _random_reset_space
const SamplingSpec kMT10Sampling[10] = {
    {"reach", 6, {-0.1f, 0.6f, 0.02f, -0.1f, 0.8f, 0.05f}, {0.1f, 0.7f, 0.02f, 0.1f, 0.9f, 0.3f}, 0.15},
    {"push", 6, {-0.1f, 0.6f, 0.02f, -0.1f, 0.8f, 0.01f}, {0.1f, 0.7f, 0.02f, 0.1f, 0.9f, 0.02f}, 0.15},
    {"pick-place", 6, {-0.1f, 0.6f, 0.02f, -0.1f, 0.8f, 0.05f}, {0.1f, 0.7f, 0.02f, 0.1f, 0.9f, 0.3f},
     0.15},
    {"door-open", 3, {0.0f, 0.85f, 0.15f}, {0.1f, 0.95f, 0.15f}, 0},
    {"drawer-open", 3, {-0.1f, 0.9f, 0.0f}, {0.1f, 0.9f, 0.0f}, 0},
    {"drawer-close", 3, {-0.1f, 0.9f, 0.0f}, {0.1f, 0.9f, 0.0f}, 0},
    {"button-press-topdown", 3, {-0.1f, 0.8f, 0.115f}, {0.1f, 0.9f, 0.115f}, 0},
    {"peg-insert-side", 6, {0.0f, 0.5f, 0.02f, -0.35f, 0.4f, -0.001f},
     {0.2f, 0.7f, 0.02f, -0.25f, 0.7f, 0.001f}, 0.1},
    {"window-open", 3, {-0.1f, 0.7f, 0.16f}, {0.1f, 0.9f, 0.16f}, 0},
    {"window-close", 3, {0.0f, 0.75f, 0.2f}, {0.0f, 0.9f, 0.2f}, 0},
};

// a TaskSpec view of a sampling row (only the fields draw_task_vector reads)
static TaskSpec as_task_spec(const SamplingSpec& s) {
  TaskSpec t{};
  t.name = s.name;
  t.vec_dim = s.vec_dim;
  for (int i = 0; i < 6; ++i) t.vec_low[i] = s.low[i], t.vec_high[i] = s.high[i];
  t.reject_min_xy = s.reject_min_xy;
  return t;
}

std::vector<double> mt10_task_vectors(uint32_t seed) {
  // one numpy global stream for the whole benchmark: 50 resets per env in MT10 order
  NumpyLegacyRng rng(seed);
  std::vector<double> out((size_t)10 * kGoalsPerTask * 6, 0.0);
  for (int t = 0; t < 10; ++t) {
    TaskSpec spec = as_task_spec(kMT10Sampling[t]);
    for (int g = 0; g < kGoalsPerTask; ++g) rng.uniform(spec, &out[((size_t)t * kGoalsPerTask + g) * 6]);
  }
  return out;
}

void fresh_task_vector(const TaskSpec& spec, util::Rng& rng, double* out) {
  draw_task_vector(spec, [&rng] { return rng.uniform(); }, out);
}

}  // namespace env
