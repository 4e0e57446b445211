// Running a plan's points as child trainers (`paco_mt10 train`, this binary again), N at a time:
// the local launcher, and the body of one Slurm array element. Each point is started fresh, or
// resumed from its checkpoint, or skipped when finished (or failed, unless asked to retry); a
// point ended by the stop-relaunch detector is launched again from scratch with the next seed of
// its reserved range, at most R times. SIGINT/SIGTERM to the sweep is forwarded to the trainers,
// which checkpoint at their next vector step; a Slurm element then requeues itself. A Slurm
// element also runs a signal step (relay_term, below) so that a SIGTERM Slurm sends only to the
// job's steps reaches it too.
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

#include "sweep/plan.h"

namespace sweep {

struct RunOptions {
  int parallel = 1;            // points at a time
  int threads = 0;             // threads in all (0: the machine's cores); each point gets
                               // max(1, threads / parallel)
  bool retry_failed = false;   // run points that failed before (else they are skipped)
  bool slurm_element = false;  // one Slurm array element: requeue the job on a stop signal
  std::vector<int> only;       // the points to run (indices); empty: every point
};

// run the points; the exit code: 0 all run points finished, 1 some failed (or a requeue
// failed), 128 + signal when stopped by a signal (a Slurm element that requeued itself: 0)
int run_points(const Plan& plan, const RunOptions& o);

// the body of a Slurm element's signal step (sweep --relay-term-to PID, run by the element with
// srun): waits for the SIGTERM that Slurm sends the job's steps and not the batch shell (at the
// start of a preemption's GraceTime without preempt_send_user_signal; scancel --signal without
// --batch), sends it on to the element PID and ends; ends as well on SIGUSR1 (the element's
// "done", which srun forwards) or when PID is gone. Returns 0
int relay_term(pid_t element);

// the "finished" test of a point: its latest checkpoint is at or past its env_steps, or its
// point.json says finished
bool point_finished(const Plan& plan, const Point& p);

}  // namespace sweep
