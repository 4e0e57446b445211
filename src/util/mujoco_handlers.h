// MuJoCo's default error handler writes MUJOCO_LOG.TXT and waits for Enter on stdin: we install our
// own. Errors print one line and exit non-zero; warnings are counted (the env also reads the
// per-instance warning counters in mjData to detect diverging simulations).
#pragma once
#include <cstdint>

namespace util {

// install the handlers once per process (idempotent, thread-safe)
void install_mujoco_handlers();

// number of MuJoCo warnings raised through the global handler since start
uint64_t mujoco_warning_count();

}  // namespace util
