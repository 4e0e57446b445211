// A sweep plan: a sweep folder, a base configuration and a grid of config keys, read from JSON
// and checked whole before anything starts. Every grid point is resolved through the trainer's
// own key table (preset -> profile -> the point's keys, as `train` does), so a bad key or value
// is the same one-line util::Error as `train` gives, prefixed by the plan and the point's name.
//
//   {"dir": SWEEP_DIR, "base": {KEY: VALUE, ...}, "grid": {KEY: [VALUE, ...], ...},
//    "stop_relaunch": {"max_relaunches": R, "seed_offset": O},      (optional; off when absent)
//    "slurm": {"cpus_per_task": C, "mem": "4G", "time": "04:00:00", "partition": P,
//              "account": A, "signal_s": S, "max_running": M, "extra": ["--qos=x"]},  (optional)
//    "about": "free text"}
//
// Point names (docs/sweeps.md): the preset, then "-KEY=VALUE" for every other grid key but the
// seed (keys in alphabetical order, characters outside [A-Za-z0-9._=+-] as '_'), then "-s<seed>";
// e.g. paco-s1, paco-sac.K=3-s1. A point's method is its name without the "-s<seed>" part.
// Points are ordered with the preset varying slowest and the seed fastest (the plan's value
// order within each key); a point's index in that order is its Slurm array index.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sweep {

// one grid point, resolved
struct Point {
  int index = 0;       // position in the plan's order (the Slurm array index)
  std::string name;    // e.g. "paco-s1"
  std::string method;  // the name without its seed part, e.g. "paco"
  std::string backend = "mt10", preset = "paco", profile = "paper";
  int64_t seed = 1;          // the seed the plan gives this point
  nlohmann::json keys;       // every other key it sets (base, then its grid values): flat object
  int64_t env_steps = 0;     // the run's length once resolved (a run is finished at >= this)
  size_t planned_bytes = 0;  // the learner's memory plan (nets, optimiser, workspace, replay)
  size_t process_bytes = 0;  // what the trainer process holds in all: the plan and the rest
};

// a trainer process's memory beyond its learner's plan (the program, MuJoCo models and data of the
// training envs and of an evaluation wave of min(eval_episodes, 10) episodes per task), measured
// as peak RSS less the plan on tiny runs: 139 MiB with 1 evaluation episode per task, 727 MiB
// with 10 (docs/sweeps.md): 74 MiB + 66 MiB per episode of the wave
size_t process_overhead_bytes(int eval_episodes);

// CARE's stop-relaunch (off unless the plan has the object)
struct StopRelaunch {
  bool enabled = false;
  int max_relaunches = 3;      // R: a point runs at most R + 1 times
  int64_t seed_offset = 1000;  // relaunch r of a point with plan seed s runs seed s + r * offset
};

// the resources of one Slurm array element (plan values; flags override them)
struct SlurmOptions {
  int cpus_per_task = 2;
  std::string mem;   // sbatch --mem ("4G", "4000M"); "" = from the memory plan
  std::string time;  // sbatch --time; "" = the partition's default
  std::string partition, account;
  int signal_s = 180;              // SIGTERM this many seconds before the time limit
  int max_running = 0;             // array throttle (%M); 0 = none
  std::vector<std::string> extra;  // more sbatch options, one per #SBATCH line
};

struct Plan {
  std::string path;     // the file it was read from
  std::string text;     // the file as given (copied to SWEEP_DIR/plan.json)
  nlohmann::json json;  // parsed
  std::string dir;      // the sweep folder (absolute)
  StopRelaunch stop_relaunch;
  SlurmOptions slurm;
  std::vector<Point> points;
};

// read the plan at `path` and check it whole: its shape, every point through the trainer's key
// table and cross-key checks, unique point names. `dir` non-empty: the sweep folder (the plan's
// "dir" is then not needed). Any problem: one-line util::Error naming the plan (and the point).
Plan load_plan(const std::string& path, const std::string& dir = "");

// the seed of relaunch r (0 = the first launch) of point p
int64_t attempt_seed(const Plan& plan, const Point& p, int relaunch);

// the run folder of a point: SWEEP_DIR/runs/<name>
std::string point_dir(const Plan& plan, const Point& p);

// the arguments of `paco_mt10` (after the program name) that train point p with `seed` on
// `threads` threads: a fresh run, or a resume of its run folder
std::vector<std::string> train_args(const Plan& plan, const Point& p, int64_t seed, bool resume,
                                    int threads);

// a memory size as sbatch --mem takes it: digits, then nothing, K, M, G or T
bool check_mem_text(const std::string& mem);

// a JSON value as --set text ("paco", "3", "0.0003", "true")
std::string value_text(const nlohmann::json& v);

}  // namespace sweep
