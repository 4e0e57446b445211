// The training loop: collect one vector step on every task (task-grouped batch), store it, run one
// update per vector step after the warm-up, log, evaluate, checkpoint; resumable bit-identically.
#pragma once
#include <csignal>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "train/backend.h"
#include "config/config.h"
#include "run/logger.h"
#include "util/rng.h"
#include "util/bytes.h"

namespace app {

// a resolved configuration: the trainer's keys, the backend (with its keys) and the table
struct Setup {
  TrainConfig train;
  std::unique_ptr<Backend> backend;  // reads `train` (by reference): a Setup never moves
  Setup() = default;
  Setup(const Setup&) = delete;
  Setup& operator=(const Setup&) = delete;
  // a transfer run's source (train/transfer.h); empty for other runs
  struct Transfer {
    std::string from;       // the source checkpoint (absolute path)
    std::string from_hash;  // "crc32c:XXXXXXXX size:N" of its bytes when the run was made
  } transfer;
  ConfigTable table;
  // config.json content: every key plus a "build" object (commit, flags, seed, threads, ...)
  nlohmann::json resolved() const;
};
// defaults of `backend_name` ("mt10" | "toy"), then the benchmark (its canonical text; a bad one
// is a one-line error naming the key), then the preset and the profile resolved for the
// benchmark's number of tasks. The entry point for any command that trains or measures on a
// benchmark: setting the key later leaves the preset's and profile's per-task values at the old
// number of tasks, which Backend::validate() refuses.
std::unique_ptr<Setup> make_setup(const std::string& backend_name, const std::string& preset,
                                  const std::string& profile,
                                  const std::string& benchmark = "mt10");
// the "benchmark" of a config JSON (config.json, a checkpoint's config); "mt10" where it has none
std::string benchmark_in_config(const nlohmann::json& config);
// the setup a run folder was started with (RUN/config.json)
std::unique_ptr<Setup> load_run_setup(const std::string& run_dir);

// the exit code of a run ended by the stop-relaunch detector (sac.stop_relaunch with
// stop_relaunch_exit): a task loss passed epsilon; no checkpoint is written (CARE discards the run)
constexpr int kExitStopRelaunch = 3;

// set by SIGINT/SIGTERM; the loop checkpoints at the next vector step and exits
extern volatile std::sig_atomic_t g_stop_signal;
void install_stop_handlers();

// what the loop carries between vector steps (checkpointed)
struct TrainerState {
  int64_t env_steps = 0, vec_steps = 0, updates = 0, episodes = 0, evals = 0;
  int64_t next_log = 0, next_eval = 0, next_ckpt = 0;
  util::Rng rng;                         // trainer's stream (uniform warm-up actions)
  std::vector<double> episode_return;    // (N) return of each instance's running episode
  std::vector<uint8_t> episode_success;  // (N) success so far in the running episode
  // window since the last train.csv row
  std::vector<double> window_success, window_return, window_episodes;  // (T)
  std::vector<double> window_alpha, window_task_loss;                  // (T) sums over updates
  double window_critic = 0, window_actor = 0, window_entropy = 0;
  int64_t window_updates = 0, window_masked = 0, window_resets = 0;
  int64_t total_masked = 0, total_resets = 0;
  double last_eval_success = -1;
  int64_t last_eval_step = -1;  // env step of the last evaluation
  void save(util::ByteWriter& w) const;
  void load(util::ByteReader& r);
};

class Trainer {
 public:
  // resume: continue from `from_ckpt` (a path; "" = the run's latest checkpoint)
  Trainer(Setup& s, bool resume, const std::string& from_ckpt);
  // run to env_steps (or stop_after / a signal); returns the exit code
  int run();

  // the columns of train.csv and eval.csv
  std::vector<std::string> train_columns() const;
  std::vector<std::string> eval_columns() const;

 private:
  void collect_step();
  void log_row(double env_rate, double upd_rate);
  void run_eval();
  void write_checkpoint();
  // count an update and add its statistics to the log window
  void add_to_window(const paco::UpdateStats& update);
  // events.jsonl lines for the update's tasks above the maskout threshold
  void log_events(const paco::UpdateStats& update);
  // the summed lines of the events beyond events_per_window in this log window; then a new window
  void close_event_window();
  // fail (one line) if the learner state has a non-finite value; `when` says where it was found
  void require_finite_learner(const char* when) const;
  void dump_params() const;
  void reset_window();
  // RUN/stop_relaunch.json and a message: which tasks passed epsilon in this update, and when
  void record_stop_relaunch(const paco::UpdateStats& update);

  Setup& setup_;
  TrainConfig& config_;
  std::string run_dir_, ckpt_dir_;
  std::vector<std::string> task_names_;
  std::unique_ptr<TaskEnvs> envs_;
  std::unique_ptr<Learner> learner_;
  RunLogs logs_;
  TrainerState state_;
  std::vector<float> actions_;   // (N, A)
  std::vector<float> obs_copy_;  // (N, O) the observations acted on (step() overwrites obs())
  // events.jsonl in the current log window, per task (T): lines written, and the events past
  // events_per_window (summed into one line at the window's end); checkpointed
  struct EventWindow {
    std::vector<int64_t> lines, extra, extra_masked, extra_reset;  // (T)
    std::vector<float> extra_J_max;                                // (T)
    // an empty window for T tasks
    void clear(size_t T) {
      for (auto* v : {&lines, &extra, &extra_masked, &extra_reset}) v->assign(T, 0);
      extra_J_max.assign(T, 0.f);
    }
  } event_window_;
  // an events.jsonl line for task t: env steps, update, task, and the task's w now (fetched
  // into w / K on first use within one update)
  nlohmann::json event_line(size_t t, std::vector<float>& w, int& K) const;
  // wall time of each phase (seconds, this process only)
  struct PhaseSeconds {
    double act = 0, env = 0, store = 0, update = 0, eval = 0, ckpt = 0;
  } phase_seconds_;
};

}  // namespace app
