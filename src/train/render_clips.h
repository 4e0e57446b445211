// The glue between policies and the render library (src/render, which knows only env/ and
// util/): a checkpoint's policy as deterministic actions in a VecEnv of its tasks, and train's
// rendered clips (video_every). The `render` subcommand (src/cli/cmd_render.cpp) uses both.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "config/config.h"
#include "env/vec_env.h"
#include "render/rollout.h"
#include "train/backend.h"
#include "train/trainer.h"

namespace app {

// a checkpoint's setup and its learner with the trained parameters (mt10 backend only: the toy
// backend has no scenes); one-line util::Error for a missing or bad file, or one trained on
// another benchmark than `asked_benchmark` (a benchmark text; "": the checkpoint's own)
struct Policy {
  std::unique_ptr<Setup> setup;
  std::unique_ptr<Learner> learner;
};
Policy load_policy(const std::string& ckpt, const std::string& asked_benchmark = "");

// one instance per picked task (indices into names, the run's benchmark tasks, increasing), each
// on its own stream (the task's index) under `seed`, with the run's benchmark goals, variation
// and scenes (c.assets)
std::unique_ptr<env::VecEnv> policy_envs(const TrainConfig& c, const std::vector<int>& picked,
                                         const std::vector<std::string>& names, uint64_t seed,
                                         int max_steps, int threads);

// deterministic actions of the learner; task_ids (N) the learner's task of each instance
// (non-decreasing), kept alive by the caller
render::ActionFn policy_actions(Learner& learner, const std::vector<int32_t>& task_ids);

// video_every > 0 needs a build with rendering, ffmpeg and the mt10 backend: one-line util::Error
// naming what is missing (checked when training starts, not at the first clip)
void check_video_ready(const TrainConfig& c);

// one deterministic episode per task of the learner's policy, rendered to
// RUN/videos/<env_steps>_<task>.mp4 (256 x 256, every second step); returns the files written
std::vector<std::string> render_training_clips(Learner& learner, const TrainConfig& c,
                                               const std::vector<std::string>& task_names,
                                               int64_t env_steps);

}  // namespace app
