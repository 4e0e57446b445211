// Child processes of a sweep: the trainer (this binary again, `paco_mt10 train ...`) and the Slurm
// commands (sbatch, squeue, scontrol), started with posix_spawn; and the per-point lock file.
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

namespace sweep {

// the absolute path of this program (/proc/self/exe)
std::string self_exe();

// start `exe` with `args` (argv[1..]); stdout and stderr appended to `log_path`; the child gets
// an empty signal mask and default SIGINT/SIGTERM/SIGCHLD handling whatever the parent has.
// Failure to start: one-line util::Error.
pid_t spawn_logged(const std::string& exe, const std::vector<std::string>& args,
                   const std::string& log_path);

// Signals and threads: libraries start threads of their own (OpenBLAS's, before main), which do
// not block what the main thread blocks, so a process-directed SIGTERM can land on one of them
// while the main thread is between two sigtimedwait calls, and its default action ends the
// process. catch_signals gives `sigs` a handler (in every thread) that only records the signal;
// take_caught_signal returns the last one recorded (0: none) and clears it.
void catch_signals(const std::vector<int>& sigs);
int take_caught_signal();

// start a command found on PATH with this process's stdout and stderr (stdin /dev/null), the
// child's signals as spawn_logged's; -1 (and *error) when it could not be started
pid_t spawn_inherited(const std::vector<std::string>& argv, std::string* error);

// run a command found on PATH to its end; its stdout and stderr together in *out. The exit code,
// or -1 when it could not be started (not installed)
int run_command(const std::vector<std::string>& argv, std::string* out);

// an exclusive lock on a file (flock), held while the object lives; for one point's folder:
// one sweep process or Slurm element manages a point at a time
class FileLock {
 public:
  FileLock() = default;
  ~FileLock() { release(); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  FileLock(FileLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  // take it without waiting; false (and *holder = the holder's pid text) when another has it
  bool try_lock(const std::string& path, std::string* holder);
  void release();
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// whether another process holds the lock at path now (false when the file does not exist)
bool lock_in_use(const std::string& path);

}  // namespace sweep
