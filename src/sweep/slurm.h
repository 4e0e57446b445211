// The Slurm launcher: one sbatch array script for the points still to run, submitted with sbatch.
// Each array element runs `paco_mt10 sweep --dir SWEEP_DIR --point $SLURM_ARRAY_TASK_ID`, which
// starts or resumes its point; Slurm's SIGTERM before the time limit (--signal=B:TERM@S) or on
// preemption makes the trainer checkpoint, and the element requeues itself (scontrol requeue;
// the script asks for --requeue), so the point resumes when the job runs again.
#pragma once
#include <string>
#include <vector>

#include "sweep/plan.h"

namespace sweep {

// the memory an element asks for, in MiB: the largest point's learner memory plan plus what the
// process needs besides it (process_overhead_bytes: the program, scenes, an evaluation wave), with
// 10 % to spare
int64_t element_memory_mib(const Plan& plan, const std::vector<int>& points);

// Slurm's --array text for the indices, ranges joined ("0-3,5,7-9"), with "%M" when throttled
std::string array_spec(const std::vector<int>& points, int max_running);

// the script's text (exe: this program's absolute path; cwd: the folder elements start in)
std::string sbatch_script(const Plan& plan, const SlurmOptions& o, const std::vector<int>& points,
                          const std::string& exe, const std::string& cwd);

// write SWEEP_DIR/slurm/sweep.sbatch for the points still to run and, unless `submit` is false,
// submit it with sbatch; returns the exit code
int submit_slurm(const Plan& plan, const SlurmOptions& o, bool submit, bool retry_failed);

}  // namespace sweep
