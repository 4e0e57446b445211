// The trainer's configuration: one flat table of typed keys (the trainer's own, the learner's as
// "sac.<key>" registered by the backend), filled in order preset -> profile -> JSON config file ->
// flags -> --set key=value. Every value is checked against its type and range; a bad one is a
// one-line util::Error naming the key and what is expected. The profiles (run sizes) live here as
// key=value lists applied through the same table; the presets are the learner's (paco/config.h).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "util/config_table.h"

namespace app {

// the one key table (src/util/config_table.h) under the names the trainer's code uses
using util::ConfigField;
using util::ConfigTable;

// the trainer's own settings (the learner's live in its own struct and join the same table)
struct TrainConfig {
  std::string backend = "mt10";   // mt10 (our MT10 + PaCo-SAC) | toy (tests only)
  std::string preset = "paco";    // name of the preset the values started from
  std::string profile = "paper";  // paper | small | reference | tiny: sizes of the run
  // the tasks of the run (env::Benchmark): mt10 | mt50 | mt1:<task> | a comma list of names
  std::string benchmark = "mt10";
  int64_t env_steps = 20000000;           // total env steps (all tasks together)
  int64_t warmup_vec_steps = 1500;        // vector steps collected before the first update
  std::string warmup_policy = "initial";  // initial (the untrained stochastic actor) | uniform
  int64_t eval_every = 200000;            // env steps between evaluations (0: only at the end)
  int64_t video_every = 0;                // env steps between clips per task (RUN/videos/), at
                                          // the evaluation points; 0: none
  int32_t eval_episodes = 10;             // evaluation episodes per task
  int64_t ckpt_every = 1000000;           // env steps between checkpoints (0: only at the end)
  int32_t keep_checkpoints = 2;           // checkpoints kept in RUN/ckpt (older are deleted)
  int64_t seed = 1;                       // root seed of every random stream
  int32_t threads = 2;                    // OpenMP threads (env stepping and update)
  std::string run_dir;                    // empty: runs/<timestamp>-<preset>-s<seed>
  std::string variation = "rand";         // rand (MT10/MT50-rand) | fixed | fresh
  std::string assets;                     // "" = our scenes; else a Meta-World V2 assets dir
  int32_t episode_length = 150;           // env steps per episode (time limit)
  int64_t log_every = 10000;              // env steps between train.csv rows
  int32_t events_per_window = 10;         // events.jsonl lines per task per log window (the
                                          // rest: one summed line at the window's end)
  bool tensorboard = true;                // write RUN/tb/events.out.tfevents.*
  int64_t stop_after = 0;                 // testing: stop (with a checkpoint) at this env step
  std::string dump_params;                // testing: write the learner's parameters here at exit
  std::string note;                       // free text, e.g. "not the paper's setting"
  bool stop_relaunch_exit = false;        // end the run (exit code kExitStopRelaunch, no
                                          // checkpoint) when the learner's stop-relaunch
                                          // detector fires (sac.stop_relaunch; set by sweeps)
};

// a named run size: what it sets, as key=value pairs applied through the table ("sac.*" pairs
// only where the backend has learner keys: the toy test backend has none). A value "<n>T" is n
// per task: n x the benchmark's number of tasks (the run lengths are per task, so MT50 runs as
// long per task as MT10)
struct Profile {
  std::string name;
  std::string meaning;  // one line
  std::vector<std::pair<std::string, std::string>> sets;
};
// paper | small | reference | tiny
const std::vector<Profile>& profiles();
// set the profile key and every key the profile sets, "<n>T" values for num_tasks tasks (10 at
// MT10); unknown name -> one-line util::Error
void apply_profile(ConfigTable& t, const std::string& name, int num_tasks = 10);
// a profile or preset value for num_tasks tasks: "<n>T" -> n x num_tasks, "T" -> num_tasks,
// anything else as it is
std::string per_task_value(const std::string& value, int num_tasks);

// the trainer's keys as a table
void add_train_fields(ConfigTable& t, TrainConfig& c);

// build information that goes into config.json
nlohmann::json build_info(const TrainConfig& c);

// the tables of every visible key (key, type, default = its value in `t`, range or choices,
// whether it may change on --resume, meaning), of the presets and of the profiles, as Markdown
// (`paco_mt10 config --markdown`; the docs embed it)
std::string config_markdown(const ConfigTable& t);

}  // namespace app
