// Evaluation by the paper's protocol: deterministic (mean) actions, separate env instances with
// their own stream (seed, "eval", evaluation number), N episodes per task with sampled goals,
// success = success at any step of the episode (episode_length steps).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "train/backend.h"

namespace app {

struct EvalResult {
  int episodes_per_task = 0;
  std::vector<double> success;  // (T) fraction of episodes that succeeded
  std::vector<double> ret;      // (T) mean undiscounted episode return
  double success_mean = 0, return_mean = 0;
  double seconds = 0;
};

// episodes per task run side by side (instances alive at once) at most
constexpr int kEvalWaveEpisodes = 10;

// run eval_episodes episodes per task, side by side in waves of wave_episodes per task (the
// result does not depend on the wave size)
EvalResult evaluate(Backend& backend, Learner& learner, const TrainConfig& c, uint64_t index,
                    int wave_episodes = kEvalWaveEpisodes);

// the per-task and mean success and return of T × copies episodes: any_success (T, copies) 0/1,
// ret (T, copies) returns; success rates are counts over episodes (10 of 10 is exactly 1)
EvalResult eval_aggregate(int T, int copies, const uint8_t* any_success, const double* ret);

// {"env_steps":..., "success_mean":..., "tasks": {"reach": {"success":..., "return":...}, ...}}
// the learned w of a learner as JSON: {"K", "w": {task: [K values]}, "cosine": {task: {task: c}}}
// (cosine similarity of the task vectors); null when the method has no w
nlohmann::json task_vectors_json(const Learner& l, const std::vector<std::string>& task_names);

nlohmann::json eval_json(const EvalResult& r, const std::vector<std::string>& task_names,
                         int64_t env_steps, int64_t updates);

}  // namespace app
