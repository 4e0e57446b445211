// SWEEP_DIR/runs/<point>/point.json: what a sweep knows about one point, written atomically by
// the process that runs it (and read by `sweep --status` and `summarize`):
//   {"point": name, "method": name without the seed part, "seed": the plan's seed,
//    "seeds_tried": [...], "relaunches": r, "state": "pending|running|finished|failed|relaunched",
//    "reason": one line or "", "env_steps": n,
//    "requeues": times Slurm stopped and requeued it, "slurm_job": "JOB_INDEX" or "",
//    "updated": the date of this write}
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "sweep/plan.h"

namespace sweep {

struct PointState {
  std::string point, method;
  int64_t seed = 0;
  std::vector<int64_t> seeds_tried;  // the first launch's seed, then each relaunch's
  int relaunches = 0;
  std::string state = "pending";
  std::string reason;
  int64_t env_steps = 0;  // of its latest checkpoint (the final one when finished)
  int requeues = 0;
  std::string slurm_job;
};

// the point's state: its point.json, or a fresh "pending" state when there is none; an
// unreadable file is a one-line util::Error
PointState read_state(const Plan& plan, const Point& p);
// write point.json atomically
void write_state(const Plan& plan, const Point& p, const PointState& s);

// the env steps of a run folder's latest checkpoint (from its file name; -1: none)
int64_t checkpoint_steps(const std::string& run_dir);

// the lock file a point's manager holds: SWEEP_DIR/runs/<point>/.sweep.lock
std::string point_lock_path(const Plan& plan, const Point& p);

// SWEEP_DIR ready for the plan: the folder, plan.json (the plan as given; a different plan
// already there is refused in one line), and runs/<point>/point.json for every point that has none
void prepare_sweep_dir(const Plan& plan);

// `sweep --status`: one line per point (state, env steps, seeds, reason) and the counts
void print_status(const Plan& plan, std::FILE* out);

}  // namespace sweep
