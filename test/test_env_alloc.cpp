// VecEnv::step allocates nothing: every buffer is made at construction (also across auto-resets
// and for sanitised NaN actions). Its own binary, because it replaces malloc for the process.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "alloc_counter.h"
#include "env/vec_env.h"

TEST_CASE("VecEnv::step allocates nothing, across auto-resets and NaN actions, 1 and 2 threads") {
  for (int threads : {1, 2}) {
    env::VecEnvConfig cfg;
    cfg.seed = 5;
    cfg.max_steps = 40;  // several auto-resets in the counted window
    cfg.threads = threads;
    env::VecEnv venv(cfg);
    venv.reset_all();
    const int n = venv.size();
    std::vector<float> act((size_t)n * 4);
    // one step of warm-up (OpenMP's thread pool is created on the first parallel region)
    for (auto& a : act) a = 0.3f;
    venv.step(act.data());
    g_allocs = 0;
    g_count_allocs = true;
    for (int s = 0; s < 100; ++s) {
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < 4; ++k)
          act[(size_t)i * 4 + k] = (s % 17 == 3 && k == 1) ? NAN : std::sin(0.1f * s + i + k);
      venv.step(act.data());
    }
    g_count_allocs = false;
    CHECK_MESSAGE(g_allocs.load() == 0, "threads ", threads);
    // the counted window did cross episode ends and sanitise actions
    uint64_t episodes = 0, nan_steps = 0;
    for (int i = 0; i < n; ++i)
      episodes += venv.stats(i).episodes, nan_steps += venv.stats(i).nan_action_steps;
    CHECK(episodes >= (uint64_t)n * 2);
    CHECK(nan_steps > 0);
  }
}
