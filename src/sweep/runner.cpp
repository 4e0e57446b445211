// The points as child trainers: start / resume / skip, the exit codes, stop-relaunch, signals.
#include "sweep/runner.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "sweep/point_state.h"
#include "sweep/process.h"
#include "train/trainer.h"
#include "util/clock.h"
#include "util/error.h"
#include "util/fs.h"
#include "util/memory.h"

namespace sweep {

namespace fs = std::filesystem;

namespace {

// the files of a point folder that belong to the sweep, not to the run
bool sweep_file(const std::string& name) { return name == "point.json" || name == ".sweep.lock"; }

// the last "paco_mt10: error: ..." line written to `log` after byte `from` ("" if none)
std::string last_error(const std::string& log, std::streamoff from) {
  std::ifstream in(log, std::ios::binary);
  in.seekg(from);
  std::string line, found;
  const std::string tag = "paco_mt10: error: ";
  while (std::getline(in, line))
    if (line.rfind(tag, 0) == 0) found = line.substr(tag.size());
  return found;
}

std::streamoff file_size(const std::string& path) {
  std::error_code ec;
  const auto n = fs::file_size(path, ec);
  return ec ? 0 : (std::streamoff)n;
}

// the Slurm job this process runs in, as scontrol names an array element ("" outside Slurm)
std::string slurm_job_id() {
  const char* array_job = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  if (array_job && task) return std::string(array_job) + "_" + task;
  const char* job = std::getenv("SLURM_JOB_ID");
  return job ? job : "";
}

// what stop_relaunch.json says: which tasks passed epsilon, when, with which seed
std::string stop_relaunch_text(const std::string& run_dir, int64_t seed) {
  std::ifstream in(run_dir + "/stop_relaunch.json");
  nlohmann::json j;
  try {
    in >> j;
    std::string tasks;
    for (auto it = j.at("J").begin(); it != j.at("J").end(); ++it)
      tasks += (tasks.empty() ? "" : ", ") + it.key() + " " +
               (it->is_number() ? util::fmt("%.4g", it->get<double>()) : it->dump());
    return util::fmt("a task loss passed epsilon %s at %lld env steps with seed %lld (%s)",
                     value_text(j.at("epsilon")).c_str(),
                     (long long)j.at("env_steps").get<int64_t>(), (long long)seed, tasks.c_str());
  } catch (const std::exception&) {
    return util::fmt("a task loss passed epsilon with seed %lld", (long long)seed);
  }
}

// one point being run by a child trainer
struct Slot {
  int index = 0;
  int64_t seed = 0;
  bool resumed = false;
  double t0 = 0;
  std::streamoff log_from = 0;  // output.log's size when it started
  FileLock lock;
};

class Runner {
 public:
  Runner(const Plan& plan, const RunOptions& o) : plan_(plan), o_(o), exe_(self_exe()) {
    const int total = o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    threads_ = std::max(1, total / std::max(1, o.parallel));
  }

  int run();

 private:
  void start(int index);
  void finish(Slot& slot, int status);
  void move_attempt(const Point& p, int64_t seed);
  void clear_partial(const Point& p);
  bool requeue(const Point& p);
  void start_signal_step();
  void stop_signal_step();
  // one line of the sweep's own log (stdout)
  void say(const std::string& line) const {
    std::printf("[sweep] %s\n", line.c_str());
    std::fflush(stdout);
  }

  const Plan& plan_;
  const RunOptions& o_;
  std::string exe_;
  int threads_ = 1;
  std::deque<int> queue_;
  std::map<pid_t, Slot> running_;
  int stop_signal_ = 0;
  int finished_ = 0, failed_ = 0, stopped_ = 0, busy_ = 0;
  bool requeue_failed_ = false;
  pid_t signal_step_ = -1;  // the srun of the element's signal step (-1: none running)
  bool signal_step_started_ = false;
};

void Runner::clear_partial(const Point& p) {
  // a run folder without a checkpoint holds nothing to resume: its files go (the log stays)
  for (auto& e : fs::directory_iterator(point_dir(plan_, p))) {
    const std::string name = e.path().filename().string();
    if (sweep_file(name) || name == "output.log") continue;
    fs::remove_all(e.path());
  }
}

void Runner::move_attempt(const Point& p, int64_t seed) {
  // the discarded attempt's files, kept for a look: SWEEP_DIR/discarded/<point>-seed<seed>[-n]
  std::string dest = plan_.dir + "/discarded/" + p.name + "-seed" + std::to_string(seed);
  for (int n = 2; util::file_exists(dest); ++n)
    dest = plan_.dir + "/discarded/" + p.name + "-seed" + std::to_string(seed) + "-" +
           std::to_string(n);
  util::make_dirs(dest);
  for (auto& e : fs::directory_iterator(point_dir(plan_, p))) {
    const std::string name = e.path().filename().string();
    if (!sweep_file(name)) fs::rename(e.path(), dest + "/" + name);
  }
}

void Runner::start(int index) {
  const Point& p = plan_.points[index];
  const std::string dir = point_dir(plan_, p);
  util::make_dirs(dir);
  Slot slot;
  slot.index = index;
  std::string holder;
  if (!slot.lock.try_lock(point_lock_path(plan_, p), &holder)) {
    say(util::fmt("%s: in use by another sweep process (pid %s): skipped", p.name.c_str(),
                  holder.c_str()));
    ++busy_;
    return;
  }
  PointState s = read_state(plan_, p);
  const int64_t steps = checkpoint_steps(dir);
  // finished: its checkpoint says so, or its point.json does (checkpoints of finished runs may
  // have been deleted to save room)
  if (steps >= p.env_steps || s.state == "finished") {
    if (s.state != "finished") {
      s.state = "finished";
      s.reason = "";
      s.env_steps = steps;
      write_state(plan_, p, s);
    }
    say(util::fmt("%s: finished at %lld env steps: skipped", p.name.c_str(),
                  (long long)s.env_steps));
    ++finished_;
    return;
  }
  if (s.state == "failed" && !o_.retry_failed) {
    say(util::fmt("%s: failed earlier (%s): skipped (--retry-failed runs it again)", p.name.c_str(),
                  s.reason.c_str()));
    ++failed_;
    return;
  }
  slot.seed = s.seeds_tried.back();
  slot.resumed = steps >= 0;
  if (!slot.resumed && util::file_exists(dir + "/config.json")) clear_partial(p);
  const std::string log = dir + "/output.log";
  slot.log_from = file_size(log);
  const std::vector<std::string> args = train_args(plan_, p, slot.seed, slot.resumed, threads_);
  {
    // the command line heads each attempt's part of the log
    std::string line = "[sweep] " + exe_;
    for (auto& a : args) line += " " + a;
    line += "\n";
    std::FILE* f = std::fopen(log.c_str(), "a");
    if (!f) util::fail("%s: cannot write", log.c_str());
    std::fputs(line.c_str(), f);
    std::fclose(f);
  }
  slot.t0 = util::now_seconds();
  const pid_t pid = spawn_logged(exe_, args, log);
  s.state = "running";
  s.reason = "";
  s.env_steps = std::max<int64_t>(steps, 0);
  s.slurm_job = slurm_job_id();
  write_state(plan_, p, s);
  if (slot.resumed)
    say(util::fmt("%s: resuming at %lld env steps (seed %lld, %d threads)", p.name.c_str(),
                  (long long)steps, (long long)slot.seed, threads_));
  else
    say(util::fmt("%s: starting (seed %lld, %d threads): %s", p.name.c_str(), (long long)slot.seed,
                  threads_, dir.c_str()));
  running_.emplace(pid, std::move(slot));
}

void Runner::finish(Slot& slot, int status) {
  const Point& p = plan_.points[slot.index];
  const std::string dir = point_dir(plan_, p);
  PointState s = read_state(plan_, p);
  const int64_t steps = checkpoint_steps(dir);
  s.env_steps = std::max<int64_t>(steps, 0);
  const double secs = util::now_seconds() - slot.t0;
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 0 && steps >= p.env_steps) {
    s.state = "finished";
    s.reason = "";
    ++finished_;
    say(util::fmt("%s: finished at %lld env steps (%.1f s)", p.name.c_str(), (long long)steps,
                  secs));
  } else if (code == 0 || (stop_signal_ && WIFSIGNALED(status) &&
                           (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM))) {
    // stopped by a signal with a checkpoint (or while it was still starting): resumable
    s.state = "pending";
    s.reason = steps >= 0 ? util::fmt("stopped by a signal at %lld env steps (checkpoint written)",
                                      (long long)steps)
                          : "stopped by a signal before its first checkpoint";
    ++stopped_;
    say(p.name + ": " + s.reason);
  } else if (code == app::kExitStopRelaunch) {
    const std::string what = stop_relaunch_text(dir, slot.seed);
    const StopRelaunch& r = plan_.stop_relaunch;
    if (r.enabled && s.relaunches < r.max_relaunches) {
      move_attempt(p, slot.seed);
      s.relaunches++;
      const int64_t next = attempt_seed(plan_, p, s.relaunches);
      s.seeds_tried.push_back(next);
      s.state = "relaunched";
      s.reason = what + util::fmt("; relaunch %d of %d with seed %lld", s.relaunches,
                                  r.max_relaunches, (long long)next);
      s.env_steps = 0;
      say(p.name + ": " + s.reason);
      // launched again at once, from scratch (unless the sweep is stopping)
      if (!stop_signal_)
        queue_.push_front(slot.index);
      else
        ++stopped_;
    } else {
      s.state = "failed";
      s.reason = r.enabled ? util::fmt(
                                 "stop-relaunch: %s, after %d relaunches (the most the "
                                 "plan allows)",
                                 what.c_str(), s.relaunches)
                           : "stop-relaunch detector: " + what;
      ++failed_;
      say(p.name + ": failed: " + s.reason);
    }
  } else {
    std::string why = last_error(dir + "/output.log", slot.log_from);
    if (why.empty())
      why = WIFSIGNALED(status) ? util::fmt("the trainer was killed by signal %d (%s)",
                                            WTERMSIG(status), strsignal(WTERMSIG(status)))
                                : util::fmt("the trainer exited with code %d (see %s/output.log)",
                                            code, dir.c_str());
    s.state = "failed";
    s.reason = why;
    ++failed_;
    say(p.name + ": failed: " + s.reason);
  }
  write_state(plan_, p, s);
  slot.lock.release();
}

void Runner::start_signal_step() {
  // a Slurm element: one job step (srun) that hears what Slurm sends the job's steps and not its
  // batch shell (the SIGTERM at the start of a preemption's GraceTime, scancel --signal without
  // --batch) and relays it to this process (sweep --relay-term-to)
  signal_step_started_ = true;
  if (!std::getenv("SLURM_JOB_ID")) return;
  const std::vector<std::string> argv = {"srun",
                                         "--overlap",
                                         "--ntasks=1",
                                         "--nodes=1",
                                         "--cpus-per-task=1",
                                         "--input=none",
                                         "--kill-on-bad-exit=0",
                                         "--job-name=paco-signal-step",
                                         exe_,
                                         "sweep",
                                         "--relay-term-to",
                                         std::to_string(::getpid())};
  std::string error;
  signal_step_ = spawn_inherited(argv, &error);
  if (signal_step_ < 0)
    say(util::fmt(
        "no signal step (srun: %s): a SIGTERM that Slurm sends only to the job's steps (a "
        "preemption's grace time without preempt_send_user_signal) will not reach this element",
        error.c_str()));
}

void Runner::stop_signal_step() {
  // srun forwards SIGUSR1 to the step, which then ends; SIGKILL when it takes more than 5 s
  if (signal_step_ < 0) return;
  ::kill(signal_step_, SIGUSR1);
  int st = 0;
  for (int i = 0; i < 100 && ::waitpid(signal_step_, &st, WNOHANG) == 0; ++i) ::usleep(50000);
  if (::waitpid(signal_step_, &st, WNOHANG) == 0) {
    ::kill(signal_step_, SIGKILL);
    ::waitpid(signal_step_, &st, 0);
  }
  signal_step_ = -1;
}

bool Runner::requeue(const Point& p) {
  PointState s = read_state(plan_, p);
  if (s.state == "finished" || s.state == "failed") return true;
  const std::string job = slurm_job_id();
  // the state first: scontrol ends this job at once
  s.requeues++;
  s.reason = util::fmt("stopped by Slurm (signal %d) at %lld env steps; requeued as job %s",
                       stop_signal_, (long long)s.env_steps, job.c_str());
  write_state(plan_, p, s);
  say(p.name + ": " + s.reason);
  std::string out;
  const int rc = job.empty() ? -1 : run_command({"scontrol", "requeue", job}, &out);
  if (rc == 0) return true;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  // Slurm requeued the job itself first (a preemption with PreemptMode=REQUEUE whose grace time
  // ended: scontrol's answer is ESLURM_JOB_PENDING's text, the job is already pending again)
  if (rc > 0 && out.find("Job is pending execution") != std::string::npos) {
    s.reason = util::fmt("stopped by Slurm (signal %d) at %lld env steps; Slurm requeued job %s",
                         stop_signal_, (long long)s.env_steps, job.c_str());
    write_state(plan_, p, s);
    say(p.name + ": " + s.reason);
    return true;
  }
  s.requeues--;
  s.reason = util::fmt(
      "stopped by Slurm (signal %d) at %lld env steps; scontrol requeue %s "
      "failed (%s): submit the sweep again to resume it",
      stop_signal_, (long long)s.env_steps, job.c_str(), rc < 0 ? "not run" : out.c_str());
  write_state(plan_, p, s);
  say(p.name + ": " + s.reason);
  return false;
}

int Runner::run() {
  // SIGINT, SIGTERM and SIGCHLD arrive through sigtimedwait below; a SIGINT or SIGTERM that
  // lands on another thread (a library's) is recorded by a handler and taken within a second
  sigset_t set, old;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGCHLD}) sigaddset(&set, sig);
  sigprocmask(SIG_BLOCK, &set, &old);
  catch_signals({SIGINT, SIGTERM});
  if (o_.only.empty())
    for (const Point& p : plan_.points) queue_.push_back(p.index);
  else
    queue_.assign(o_.only.begin(), o_.only.end());
  const size_t total = queue_.size();
  while (true) {
    while (!stop_signal_ && (int)running_.size() < o_.parallel && !queue_.empty()) {
      const int i = queue_.front();
      queue_.pop_front();
      start(i);
    }
    if (o_.slurm_element && !running_.empty() && !signal_step_started_) start_signal_step();
    if (running_.empty()) break;
    siginfo_t info;
    const timespec wait = {1, 0};
    int sig = sigtimedwait(&set, &info, &wait);
    if (sig != SIGINT && sig != SIGTERM) sig = take_caught_signal();
    if (sig == SIGINT || sig == SIGTERM) {
      if (!stop_signal_)
        say(util::fmt("%s: stopping: the trainers checkpoint and stop%s", strsignal(sig),
                      o_.slurm_element ? "; then the job is requeued" : ""));
      stop_signal_ = sig;
      for (auto& [pid, slot] : running_) kill(pid, sig);
    }
    // every child that ended
    for (int st = 0;;) {
      const pid_t pid = waitpid(-1, &st, WNOHANG);
      if (pid <= 0) break;
      if (pid == signal_step_) {
        // the signal step ended before the element: say so unless it relayed a signal
        signal_step_ = -1;
        if (!stop_signal_)
          say(util::fmt(
              "the signal step ended (%s): a SIGTERM that Slurm sends only to the job's steps "
              "will not reach this element",
              WIFEXITED(st) ? util::fmt("exit code %d", WEXITSTATUS(st)).c_str()
                            : util::fmt("signal %d", WIFSIGNALED(st) ? WTERMSIG(st) : 0).c_str()));
        continue;
      }
      auto it = running_.find(pid);
      if (it == running_.end()) continue;
      finish(it->second, st);
      running_.erase(it);
    }
  }
  stop_signal_step();
  // points never started because of the signal
  stopped_ += (int)queue_.size();
  int code = failed_ > 0 ? 1 : 0;
  if (stop_signal_ && o_.slurm_element) {
    for (int i : o_.only)
      if (!requeue(plan_.points[i])) code = 1;
  } else if (stop_signal_) {
    code = 128 + stop_signal_;
  }
  std::printf("[sweep] %s: %d finished, %d failed, %d stopped or not started%s of %zu points\n",
              plan_.dir.c_str(), finished_, failed_, stopped_,
              busy_ ? util::fmt(", %d in use elsewhere", busy_).c_str() : "", total);
  std::fflush(stdout);
  sigprocmask(SIG_SETMASK, &old, nullptr);
  return code;
}

}  // namespace

int relay_term(pid_t element) {
  // SIGTERM, SIGINT and SIGUSR1 (the element's "done") recorded by a handler, whichever thread
  // they land on (catch_signals); looked at every 50 ms, with whether the element is still there
  catch_signals({SIGINT, SIGTERM, SIGUSR1});
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&set, sig);
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
  std::printf("[sweep] signal step: listening for the SIGTERM Slurm sends the job's steps\n");
  std::fflush(stdout);
  while (::kill(element, 0) == 0 || errno == EPERM) {
    const int sig = take_caught_signal();
    if (sig == SIGUSR1) return 0;
    if (sig == SIGTERM) {
      std::printf(
          "[sweep] signal step: SIGTERM to the job's steps: relayed to the element (pid %d)\n",
          (int)element);
      std::fflush(stdout);
      ::kill(element, SIGTERM);
      return 0;
    }
    ::usleep(50000);
  }
  return 0;
}

bool point_finished(const Plan& plan, const Point& p) {
  return checkpoint_steps(point_dir(plan, p)) >= p.env_steps ||
         read_state(plan, p).state == "finished";
}

int run_points(const Plan& plan, const RunOptions& o) {
  if (o.parallel < 1) util::fail("--parallel %d: expected at least 1", o.parallel);
  for (int i : o.only)
    if (i < 0 || i >= (int)plan.points.size())
      util::fail("--point %d: the plan has points 0 to %zu", i, plan.points.size() - 1);
  // the largest `parallel` points side by side must fit the machine (the learners' memory plans
  // and the rest of each process)
  std::vector<size_t> sizes;
  for (const Point& p : plan.points) sizes.push_back(p.process_bytes);
  std::sort(sizes.rbegin(), sizes.rend());
  size_t need = 0;
  for (size_t i = 0; i < sizes.size() && (int)i < o.parallel; ++i) need += sizes[i];
  if (need > util::memory_budget())
    util::fail(
        "--parallel %d: the %d largest points need %.2f GiB together (their learners' "
        "memory plans and the rest of each process), this machine has %.2f GiB available: lower "
        "--parallel",
        o.parallel, std::min<int>(o.parallel, (int)sizes.size()), need / 1073741824.0,
        util::memory_budget() / 1073741824.0);
  prepare_sweep_dir(plan);
  Runner r(plan, o);
  return r.run();
}

}  // namespace sweep
