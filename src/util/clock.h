// The one clock: monotonic seconds for rates and timings, and the process's peak memory.
#pragma once
#include <sys/resource.h>
#include <time.h>

#include <chrono>

namespace util {

// seconds since an arbitrary fixed point (monotonic)
inline double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU seconds the calling thread has run (not counting time it waited for a core): a cost that a
// loaded machine's preemptions do not inflate
inline double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// the process's peak resident memory so far, MiB (getrusage's ru_maxrss is in KiB on Linux)
inline double peak_rss_mb() {
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

}  // namespace util
