// One trainer per run folder: an exclusive lock on RUN/.lock, held while the process lives (the
// kernel drops it when the process ends, also on kill -9, so a stale lock never blocks a resume).
#pragma once
#include <string>

namespace app {

class RunLock {
 public:
  // take the lock of run_dir (which must exist); if another process holds it, fail with one
  // line naming it (its pid, from the lock file)
  explicit RunLock(const std::string& run_dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace app
