#include "env/task_vectors.h"

#include "env/registry.h"
#include "util/error.h"

namespace env {

double NumpyLegacyRng::next_double() {
  uint32_t a = mt() >> 5, b = mt() >> 6;
  return (a * 67108864.0 + b) / 9007199254740992.0;
}

void NumpyLegacyRng::uniform(const SamplingSpec& spec, double* out) {
  draw_task_vector(
      spec, [this] { return next_double(); }, out);
}

void NumpyLegacyRng::uniform(const TaskSpec& spec, double* out) {
  uniform(as_sampling_spec(spec), out);
}

// sweep-into compares the puck with its fixed goal (0, 0.84, 0.02), re-copied from a constant at
// every reset (0.84 the double literal, not a float32)
constexpr double kSweepIntoGoalXY[2] = {0.0, 0.84};

// mt50_task_vectors.md §4 (and MT10 spec §2): each task's _random_reset_space, object range then
// goal range, written as the decimals whose float32 is the bound gym stores (basketball's goal y
// 0.9000001 is Meta-World's 0.9 + 1e-7; disassemble's v0 range is reversed, 0.1 down to 0.0, and
// is used as is). The rules of assembly, basketball, peg-insert-side, pick-place-wall,
// stick-push, stick-pull, push-wall, reach-wall and shelf-place can never fire with these bounds;
// they are kept as Meta-World writes them.
// clang-format off
constexpr SamplingSpec kMT50Sampling[50] = {
    // part 1
    {"assembly", 6, {0.0f, 0.6f, 0.02f, -0.1f, 0.75f, 0.1f},
     {0.0f, 0.6f, 0.02f, 0.1f, 0.85f, 0.1f}, 0.1, nullptr},  // 0
    {"basketball", 6, {-0.1f, 0.6f, 0.0299f, -0.1f, 0.85f, 0.0f},
     {0.1f, 0.7f, 0.0301f, 0.1f, 0.9000001f, 0.0f}, 0.15, nullptr},  // 1
    {"bin-picking", 6, {-0.21f, 0.65f, 0.02f, 0.1199f, 0.699f, -0.001f},
     {-0.03f, 0.75f, 0.02f, 0.1201f, 0.701f, 0.001f}, 0, nullptr},  // 2
    {"box-close", 6, {-0.05f, 0.5f, 0.02f, -0.1f, 0.7f, 0.133f},
     {0.05f, 0.55f, 0.02f, 0.1f, 0.8f, 0.133f}, 0.25, nullptr},  // 3
    {"button-press-topdown", 3, {-0.1f, 0.8f, 0.115f}, {0.1f, 0.9f, 0.115f}, 0, nullptr},  // 4
    {"button-press-topdown-wall", 3, {-0.1f, 0.8f, 0.115f}, {0.1f, 0.9f, 0.115f}, 0,
     nullptr},  // 5
    {"button-press", 3, {-0.1f, 0.85f, 0.115f}, {0.1f, 0.9f, 0.115f}, 0, nullptr},  // 6
    {"button-press-wall", 3, {-0.05f, 0.85f, 0.1149f}, {0.05f, 0.9f, 0.1151f}, 0, nullptr},  // 7
    {"coffee-button", 3, {-0.1f, 0.8f, -0.001f}, {0.1f, 0.9f, 0.001f}, 0, nullptr},  // 8
    {"coffee-pull", 6, {-0.05f, 0.7f, -0.001f, -0.1f, 0.55f, -0.001f},
     {0.05f, 0.75f, 0.001f, 0.1f, 0.65f, 0.001f}, 0.15, nullptr},  // 9
    {"coffee-push", 6, {-0.1f, 0.55f, -0.001f, -0.05f, 0.7f, -0.001f},
     {0.1f, 0.65f, 0.001f, 0.05f, 0.75f, 0.001f}, 0.15, nullptr},  // 10
    // part 2
    {"dial-turn", 3, {-0.1f, 0.7f, 0.0f}, {0.1f, 0.8f, 0.0f}, 0, nullptr},  // 11
    {"disassemble", 6, {0.1f, 0.6f, 0.025f, -0.1f, 0.6f, 0.1699f},
     {0.0f, 0.75f, 0.02501f, 0.1f, 0.75f, 0.1701f}, 0.1, nullptr},  // 12
    {"door-close", 3, {0.0f, 0.85f, 0.15f}, {0.1f, 0.95f, 0.15f}, 0, nullptr},  // 13
    {"door-lock", 3, {-0.1f, 0.8f, 0.15f}, {0.1f, 0.85f, 0.15f}, 0, nullptr},  // 14
    {"door-open", 3, {0.0f, 0.85f, 0.15f}, {0.1f, 0.95f, 0.15f}, 0, nullptr},  // 15
    {"door-unlock", 3, {-0.1f, 0.8f, 0.15f}, {0.1f, 0.85f, 0.15f}, 0, nullptr},  // 16
    {"hand-insert", 6, {-0.1f, 0.6f, 0.05f, -0.04f, 0.8f, -0.0201f},
     {0.1f, 0.7f, 0.05f, 0.04f, 0.88f, -0.0199f}, 0.15, nullptr},  // 17
    {"drawer-close", 3, {-0.1f, 0.9f, 0.0f}, {0.1f, 0.9f, 0.0f}, 0, nullptr},  // 18
    {"drawer-open", 3, {-0.1f, 0.9f, 0.0f}, {0.1f, 0.9f, 0.0f}, 0, nullptr},  // 19
    {"faucet-open", 3, {-0.05f, 0.8f, 0.0f}, {0.05f, 0.85f, 0.0f}, 0, nullptr},  // 20
    {"faucet-close", 3, {-0.1f, 0.8f, 0.0f}, {0.1f, 0.85f, 0.0f}, 0, nullptr},  // 21
    {"hammer", 3, {-0.1f, 0.4f, 0.0f}, {0.1f, 0.5f, 0.0f}, 0, nullptr},  // 22
    {"handle-press-side", 3, {-0.35f, 0.65f, -0.001f}, {-0.25f, 0.75f, 0.001f}, 0,
     nullptr},  // 23
    // part 3
    {"handle-press", 3, {-0.1f, 0.8f, -0.001f}, {0.1f, 0.9f, 0.001f}, 0, nullptr},  // 24
    {"handle-pull-side", 3, {-0.35f, 0.65f, 0.0f}, {-0.25f, 0.75f, 0.0f}, 0, nullptr},  // 25
    {"handle-pull", 3, {-0.1f, 0.8f, -0.001f}, {0.1f, 0.9f, 0.001f}, 0, nullptr},  // 26
    {"lever-pull", 3, {-0.1f, 0.7f, 0.0f}, {0.1f, 0.8f, 0.0f}, 0, nullptr},  // 27
    {"peg-insert-side", 6, {0.0f, 0.5f, 0.02f, -0.35f, 0.4f, -0.001f},
     {0.2f, 0.7f, 0.02f, -0.25f, 0.7f, 0.001f}, 0.1, nullptr},  // 28
    {"pick-place-wall", 6, {-0.05f, 0.6f, 0.015f, -0.05f, 0.85f, 0.05f},
     {0.05f, 0.65f, 0.015f, 0.05f, 0.9f, 0.3f}, 0.15, nullptr},  // 29
    {"pick-out-of-hole", 6, {0.0f, 0.75f, 0.02f, -0.1f, 0.5f, 0.15f},
     {0.0f, 0.75f, 0.02f, 0.1f, 0.6f, 0.3f}, 0.15, nullptr},  // 30
    {"reach", 6, {-0.1f, 0.6f, 0.02f, -0.1f, 0.8f, 0.05f},
     {0.1f, 0.7f, 0.02f, 0.1f, 0.9f, 0.3f}, 0.15, nullptr},  // 31
    {"push-back", 6, {-0.1f, 0.8f, 0.02f, -0.1f, 0.6f, 0.0199f},
     {0.1f, 0.85f, 0.02f, 0.1f, 0.7f, 0.0201f}, 0.15, nullptr},  // 32
    {"push", 6, {-0.1f, 0.6f, 0.02f, -0.1f, 0.8f, 0.01f},
     {0.1f, 0.7f, 0.02f, 0.1f, 0.9f, 0.02f}, 0.15, nullptr},  // 33
    {"pick-place", 6, {-0.1f, 0.6f, 0.02f, -0.1f, 0.8f, 0.05f},
     {0.1f, 0.7f, 0.02f, 0.1f, 0.9f, 0.3f}, 0.15, nullptr},  // 34
    {"plate-slide", 6, {0.0f, 0.6f, 0.0f, -0.1f, 0.85f, 0.0f},
     {0.0f, 0.6f, 0.0f, 0.1f, 0.9f, 0.0f}, 0, nullptr},  // 35
    {"plate-slide-side", 6, {0.0f, 0.6f, 0.0f, -0.3f, 0.54f, 0.0f},
     {0.0f, 0.6f, 0.0f, -0.25f, 0.66f, 0.0f}, 0, nullptr},  // 36
    {"plate-slide-back", 6, {0.0f, 0.85f, 0.0f, -0.1f, 0.6f, 0.015f},
     {0.0f, 0.85f, 0.0f, 0.1f, 0.6f, 0.015f}, 0, nullptr},  // 37
    // part 4
    {"plate-slide-back-side", 6, {-0.25f, 0.6f, 0.0f, -0.05f, 0.6f, 0.015f},
     {-0.25f, 0.6f, 0.0f, 0.15f, 0.6f, 0.015f}, 0, nullptr},  // 38
    {"peg-unplug-side", 3, {-0.25f, 0.6f, -0.001f}, {-0.15f, 0.8f, 0.001f}, 0, nullptr},  // 39
    {"soccer", 6, {-0.1f, 0.6f, 0.03f, -0.1f, 0.8f, 0.0f},
     {0.1f, 0.7f, 0.03f, 0.1f, 0.9f, 0.0f}, 0.15, nullptr},  // 40
    {"stick-push", 6, {-0.08f, 0.58f, 0.0f, 0.399f, 0.55f, 0.1319f},
     {-0.03f, 0.62f, 0.001f, 0.401f, 0.6f, 0.1321f}, 0.1, nullptr},  // 41
    {"stick-pull", 6, {-0.1f, 0.55f, 0.0f, 0.35f, 0.45f, 0.0199f},
     {0.0f, 0.65f, 0.001f, 0.45f, 0.55f, 0.0201f}, 0.1, nullptr},  // 42
    {"push-wall", 6, {-0.05f, 0.6f, 0.015f, -0.05f, 0.85f, 0.01f},
     {0.05f, 0.65f, 0.015f, 0.05f, 0.9f, 0.02f}, 0.15, nullptr},  // 43
    {"reach-wall", 6, {-0.05f, 0.6f, 0.015f, -0.05f, 0.85f, 0.05f},
     {0.05f, 0.65f, 0.015f, 0.05f, 0.9f, 0.3f}, 0.15, nullptr},  // 44
    {"shelf-place", 6, {-0.1f, 0.5f, 0.019f, -0.1f, 0.8f, 0.299f},
     {0.1f, 0.6f, 0.021f, 0.1f, 0.9f, 0.301f}, 0.1, nullptr},  // 45
    {"sweep-into", 6, {-0.1f, 0.6f, 0.02f, -0.001f, 0.8399f, 0.0199f},
     {0.1f, 0.7f, 0.02f, 0.001f, 0.8401f, 0.0201f}, 0.15, kSweepIntoGoalXY},  // 46
    {"sweep", 3, {-0.1f, 0.6f, 0.02f}, {0.1f, 0.7f, 0.02f}, 0, nullptr},  // 47
    {"window-open", 3, {-0.1f, 0.7f, 0.16f}, {0.1f, 0.9f, 0.16f}, 0, nullptr},  // 48
    {"window-close", 3, {0.0f, 0.75f, 0.2f}, {0.0f, 0.9f, 0.2f}, 0, nullptr},  // 49
};
// clang-format on

// the MT10 ten in MT10 order: reach, push, pick-place, door-open, drawer-open, drawer-close,
// button-press-topdown, peg-insert-side, window-open, window-close
// clang-format off
constexpr SamplingSpec kMT10Sampling[10] = {
    kMT50Sampling[31], kMT50Sampling[33], kMT50Sampling[34], kMT50Sampling[15],
    kMT50Sampling[19], kMT50Sampling[18], kMT50Sampling[4],  kMT50Sampling[28],
    kMT50Sampling[48], kMT50Sampling[49]};
// clang-format on

const SamplingSpec* sampling_spec(const std::string& name) {
  const int i = mt50_index(name);
  return i < 0 ? nullptr : &kMT50Sampling[i];
}

SamplingSpec as_sampling_spec(const TaskSpec& spec) {
  SamplingSpec s{spec.name, spec.vec_dim, {}, {}, spec.reject_min_xy, nullptr};
  for (int i = 0; i < 6; ++i) s.low[i] = spec.vec_low[i], s.high[i] = spec.vec_high[i];
  return s;
}

std::vector<double> benchmark_task_vectors(const std::vector<int>& mt50_indices, uint32_t seed) {
  // one numpy global stream for the whole benchmark: 50 resets per env in benchmark order
  NumpyLegacyRng rng(seed);
  std::vector<double> out(mt50_indices.size() * kGoalsPerTask * 6, 0.0);
  for (size_t t = 0; t < mt50_indices.size(); ++t) {
    const int m = mt50_indices[t];
    PACO_CHECK(m >= 0 && m < 50, "MT50 index out of range");
    for (int g = 0; g < kGoalsPerTask; ++g)
      rng.uniform(kMT50Sampling[m], &out[(t * kGoalsPerTask + g) * 6]);
  }
  return out;
}

std::vector<double> mt10_task_vectors(uint32_t seed) {
  std::vector<int> order;
  for (int t = 0; t < kMT10Count; ++t) order.push_back(mt50_index(kMT10Names[t]));
  return benchmark_task_vectors(order, seed);
}

std::vector<double> mt50_task_vectors(uint32_t seed) {
  std::vector<int> order;
  for (int t = 0; t < kMT50Count; ++t) order.push_back(t);
  return benchmark_task_vectors(order, seed);
}

std::vector<double> mt1_task_vectors(const std::string& task, uint32_t seed) {
  const int m = mt50_index(task);
  if (m < 0) util::fail("MT1: unknown task '%s'", task.c_str());
  return benchmark_task_vectors({m}, seed);
}

void fresh_task_vector(const SamplingSpec& spec, util::Rng& rng, double* out) {
  draw_task_vector(
      spec, [&rng] { return rng.uniform(); }, out);
}

void fresh_task_vector(const TaskSpec& spec, util::Rng& rng, double* out) {
  const SamplingSpec* row = sampling_spec(spec.name);
  fresh_task_vector(row ? *row : as_sampling_spec(spec), rng, out);
}

}  // namespace env
