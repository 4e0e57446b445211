// VecEnv::step allocates nothing: every buffer is made at construction (also across auto-resets
// and for sanitised NaN actions). Its own binary, because it replaces malloc for the process.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "env/vec_env.h"

// count heap allocations from any library (operator new included) while g_count is set
static std::atomic<bool> g_count{false};
static std::atomic<long> g_allocs{0};
// AddressSanitizer owns malloc: under it (a debugging build, never CI) nothing is counted
#ifndef __SANITIZE_ADDRESS__
extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* malloc(size_t n) {
  if (g_count.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  if (g_count.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_count.load(std::memory_order_relaxed)) ++g_allocs;
  return __libc_realloc(p, n);
}
#endif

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
    g_count = true;
    for (int s = 0; s < 100; ++s) {
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < 4; ++k)
          act[(size_t)i * 4 + k] = (s % 17 == 3 && k == 1) ? NAN : std::sin(0.1f * s + i + k);
      venv.step(act.data());
    }
    g_count = false;
    CHECK_MESSAGE(g_allocs.load() == 0, "threads ", threads);
    // the counted window did cross episode ends and sanitise actions
    uint64_t episodes = 0, nan_steps = 0;
    for (int i = 0; i < n; ++i) episodes += venv.stats(i).episodes, nan_steps += venv.stats(i).nan_action_steps;
    CHECK(episodes >= (uint64_t)n * 2);
    CHECK(nan_steps > 0);
  }
}
