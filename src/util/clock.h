// The one clock: monotonic seconds for rates and timings, and the process's peak memory.
#pragma once
#include <sys/resource.h>

#include <chrono>

namespace util {

// seconds since an arbitrary fixed point (monotonic)
inline double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// the process's peak resident memory so far, MiB (getrusage's ru_maxrss is in KiB on Linux)
inline double peak_rss_mb() {
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

}  // namespace util
