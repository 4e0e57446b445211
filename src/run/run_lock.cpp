// The run folder lock (see run_lock.h).
#include "run/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "util/error.h"

namespace app {

RunLock::RunLock(const std::string& run_dir) {
  const std::string path = run_dir + "/.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    util::fail("%s: cannot open the run folder's lock (%s)", path.c_str(), std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    // the holder wrote its pid into the file
    char buf[32] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK)
      util::fail("%s is in use by another paco_mt10 (pid %s): one trainer per run folder",
                 run_dir.c_str(), n > 0 ? buf : "unknown");
    util::fail("%s: cannot lock (%s)", path.c_str(), std::strerror(e));
  }
  // ours now: record our pid for the message above
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != (ssize_t)pid.size())
    util::fail("%s: cannot write the lock file (%s)", path.c_str(), std::strerror(errno));
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays (harmless)
}

}  // namespace app
