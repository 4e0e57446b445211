// What one update reports: the one statistics type across the learner/trainer seam. The agent
// fills it (paco::Agent::update), so does the trainer's toy test backend, and the trainer logs it
// (train.csv, events.jsonl) as it is.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

namespace paco {

// per-task statistics of one update
struct TaskStats {
  float critic_loss = 0;  // mean (q1 - y)^2 + (q2 - y)^2 over the task's rows
  float actor_loss = 0;   // mean alpha log pi - min Q
  float alpha = 0;        // alpha used in this update (before the alpha step)
  float entropy = 0;      // -mean log pi(a|s)
  float q_mean = 0;       // mean q1(s, a) of the batch actions
  float J = 0;            // the maskout statistic (see agent.h)
  bool extreme = false;   // J > epsilon (or not finite)
  bool masked = false;    // left out of this update
  bool reset = false;     // w-reset after this update
};

struct UpdateStats {
  std::vector<TaskStats> task;  // (T)
  int num_extreme = 0;          // tasks whose J exceeded the threshold
  int num_masked = 0;           // tasks left out of this update
  int num_reset = 0;            // tasks whose w was re-drawn
  bool all_exploded = false;    // every task extreme: no w was reset
  bool stop_relaunch = false;   // a baseline's task loss exceeded epsilon (CARE's detector)
  int64_t update_index = 0;     // updates done including this one

  // the mean over tasks of one per-task value, e.g. mean(&TaskStats::critic_loss)
  double mean(float TaskStats::*value) const {
    const int T = (int)task.size();
    double m = 0;
    for (const TaskStats& t : task) m += t.*value / T;
    return m;
  }
  // every loss, entropy, alpha and J finite
  bool finite() const {
    bool ok = true;
    for (const TaskStats& t : task)
      ok = ok && std::isfinite(t.critic_loss) && std::isfinite(t.actor_loss) &&
           std::isfinite(t.entropy) && std::isfinite(t.alpha) && std::isfinite(t.J);
    return ok;
  }
};

}  // namespace paco
