#include "util/mujoco_handlers.h"

#include <mujoco/mujoco.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace util {

static std::atomic<uint64_t> g_warnings{0};

// fatal MuJoCo error: one line, non-zero exit, never waits on stdin
static void on_mujoco_error(const char* msg) {
  std::fprintf(stderr, "paco_mt10: error: MuJoCo: %s\n", msg);
  std::fflush(stderr);
  std::_Exit(3);
}

// warning: counted; the env handles the instance it concerns
static void on_mujoco_warning(const char* msg) {
  g_warnings.fetch_add(1, std::memory_order_relaxed);
}

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}

uint64_t mujoco_warning_count() { return g_warnings.load(std::memory_order_relaxed); }

}  // namespace util
