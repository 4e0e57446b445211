// posix_spawn of the trainer and of Slurm's commands; the point lock.
#include "sweep/process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include "util/error.h"

extern char** environ;

namespace sweep {

std::string self_exe() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) util::fail("sweep: cannot find this program's path (/proc/self/exe)");
  return std::string(buf, (size_t)n);
}

// argv as posix_spawn takes it (pointers into `all`)
static std::vector<char*> argv_of(std::vector<std::string>& all) {
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

// spawn attributes: an empty signal mask and default dispositions for the signals a sweep handles
static void child_signals(posix_spawnattr_t* attr) {
  posix_spawnattr_init(attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGINT, SIGTERM, SIGCHLD, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(attr, &none);
  posix_spawnattr_setsigdefault(attr, &defaults);
  posix_spawnattr_setflags(attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
}

// start argv[0] (looked up on PATH when on_path) with the child signals above and the file
// actions that `files` adds; 0 or posix_spawn's error number, the child's pid in *pid
template <class Files>
static int spawn_child(const std::vector<std::string>& argv_in, bool on_path, Files files,
                       pid_t* pid) {
  std::vector<std::string> all = argv_in;
  std::vector<char*> argv = argv_of(all);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  files(&fa);
  posix_spawnattr_t attr;
  child_signals(&attr);
  *pid = -1;
  const int e = on_path ? posix_spawnp(pid, all[0].c_str(), &fa, &attr, argv.data(), environ)
                        : posix_spawn(pid, all[0].c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  return e;
}

pid_t spawn_logged(const std::string& exe, const std::vector<std::string>& args,
                   const std::string& log_path) {
  std::vector<std::string> all = {exe};
  all.insert(all.end(), args.begin(), args.end());
  pid_t pid = -1;
  const int e = spawn_child(
      all, false,
      [&](posix_spawn_file_actions_t* fa) {
        posix_spawn_file_actions_addopen(fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND,
                                         0644);
        posix_spawn_file_actions_adddup2(fa, 1, 2);
      },
      &pid);
  if (e != 0) util::fail("sweep: cannot start %s (%s)", exe.c_str(), std::strerror(e));
  return pid;
}

// the last signal a catch_signals handler recorded (0: none); lock-free, so a handler may write it
static std::atomic<int> g_caught_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

static void record_signal(int sig) { g_caught_signal.store(sig); }

void catch_signals(const std::vector<int>& sigs) {
  struct sigaction sa = {};
  sa.sa_handler = record_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  for (int sig : sigs) sigaction(sig, &sa, nullptr);
}

int take_caught_signal() { return g_caught_signal.exchange(0); }

pid_t spawn_inherited(const std::vector<std::string>& argv, std::string* error) {
  pid_t pid = -1;
  const int e = spawn_child(
      argv, true,
      [](posix_spawn_file_actions_t* fa) {
        posix_spawn_file_actions_addopen(fa, 0, "/dev/null", O_RDONLY, 0);
      },
      &pid);
  if (e != 0) {
    *error = std::strerror(e);
    return -1;
  }
  return pid;
}

int run_command(const std::vector<std::string>& argv_in, std::string* out) {
  out->clear();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) util::fail("sweep: pipe failed (%s)", std::strerror(errno));
  pid_t pid = -1;
  const int e = spawn_child(
      argv_in, true,
      [&](posix_spawn_file_actions_t* fa) {
        posix_spawn_file_actions_adddup2(fa, fds[1], 1);
        posix_spawn_file_actions_adddup2(fa, fds[1], 2);
      },
      &pid);
  ::close(fds[1]);
  if (e != 0) {
    ::close(fds[0]);
    return -1;
  }
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    out->append(buf, (size_t)n);
  }
  ::close(fds[0]);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
  // a command that exec could not run reports 127
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

bool FileLock::try_lock(const std::string& path, std::string* holder) {
  release();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) util::fail("%s: cannot open the lock (%s)", path.c_str(), std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {0};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    if (holder) *holder = n > 0 ? std::string(buf, (size_t)n) : "unknown";
    ::close(fd);
    return false;
  }
  // ours: the pid for the message of whoever finds it taken
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != (ssize_t)pid.size()) {
    ::close(fd);
    util::fail("%s: cannot write the lock (%s)", path.c_str(), std::strerror(errno));
  }
  fd_ = fd;
  return true;
}

void FileLock::release() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool lock_in_use(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);  // releases it if we took it
  return busy;
}

}  // namespace sweep
