// Policies as actions for the renderer, and train's clips.
#include "train/render_clips.h"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>

#include "render/gl_context.h"
#include "render/video_writer.h"
#include "run/checkpoint.h"
#include "train/benchmark_key.h"
#include "train/from_checkpoint.h"
#include "util/error.h"
#include "util/fs.h"
#include "util/rng.h"

namespace app {

Policy load_policy(const std::string& ckpt, const std::string& asked_benchmark) {
  if (!util::file_exists(ckpt)) util::fail("render: checkpoint %s: no such file", ckpt.c_str());
  CheckpointReader r(ckpt);
  const nlohmann::json cj = checkpoint_config(r);
  const std::string backend = cj.value("backend", std::string("mt10"));
  if (backend != "mt10")
    util::fail("render: %s was trained on the '%s' backend, which has no scenes to render",
               ckpt.c_str(), backend.c_str());
  Policy p;
  p.setup = checkpoint_setup(r, asked_benchmark);
  p.learner = p.setup->backend->make_learner(p.setup->train);
  p.learner->load(r, false);
  return p;
}

std::unique_ptr<env::VecEnv> policy_envs(const TrainConfig& c, const std::vector<int>& picked,
                                         const std::vector<std::string>& names, uint64_t seed,
                                         int max_steps, int threads) {
  env::VecEnvConfig vc;
  vc.benchmark = benchmark_of(c);
  for (int t : picked) {
    vc.tasks.push_back(names[t]);
    vc.stream_ids.push_back((uint64_t)t);
  }
  vc.seed = util::Rng::stream(seed, "env/render", 0).next();
  vc.max_steps = max_steps;
  vc.variation = c.variation == "fixed"   ? env::Variation::mt10_fixed
                 : c.variation == "fresh" ? env::Variation::fresh
                                          : env::Variation::mt10_rand;
  vc.assets = c.assets;
  vc.threads = threads;
  return std::make_unique<env::VecEnv>(vc);
}

render::ActionFn policy_actions(Learner& l, const std::vector<int32_t>& task_ids) {
  return [&l, &task_ids](env::VecEnv& v, float* actions) {
    l.act(v.obs(), task_ids.data(), v.size(), true, actions);
  };
}

void check_video_ready(const TrainConfig& c) {
  if (c.video_every <= 0) return;
  if (c.backend != "mt10")
    util::fail("video_every: the '%s' backend has no scenes to render", c.backend.c_str());
  if (!render::available()) util::fail("video_every: %s", render::missing_reason().c_str());
  if (render::find_ffmpeg().empty())
    util::fail(
        "video_every: the clips are MP4 files and need the ffmpeg program (Debian "
        "package ffmpeg)");
}

std::vector<std::string> render_training_clips(Learner& learner, const TrainConfig& c,
                                               const std::vector<std::string>& names,
                                               int64_t env_steps) {
  std::vector<int> picked;
  std::vector<int32_t> ids;
  for (size_t t = 0; t < names.size(); ++t) {
    picked.push_back((int)t);
    ids.push_back((int32_t)t);
  }
  auto venv =
      policy_envs(c, picked, names, (uint64_t)c.seed, std::min(c.episode_length, 500), c.threads);
  // small clips: 256 x 256, every second step at 40 frames/s (real time: 80 steps/s)
  render::RolloutOptions o;
  o.width = o.height = 256;
  o.stride = 2;
  o.genuine_scenes = !c.assets.empty();
  const std::string dir = c.run_dir + "/videos";
  util::make_dirs(dir);
  std::vector<std::unique_ptr<render::VideoWriter>> writers;
  std::vector<std::string> files;
  for (const auto& n : names) {
    files.push_back(dir + "/" + std::to_string(env_steps) + "_" + n + ".mp4");
    writers.push_back(std::make_unique<render::VideoWriter>(files.back(), o.width, o.height, 40));
  }
  // the tiled frame split back into one clip per task
  int cols = 1, rows = 1;
  render::grid_shape((int)names.size(), &cols, &rows);
  std::vector<uint8_t> tile((size_t)o.width * o.height * 3);  // (h, w, 3)
  auto sink = [&](const uint8_t* rgb, int frame_width, int) {
    for (size_t t = 0; t < writers.size(); ++t) {
      const int x0 = (int)(t % cols) * o.width, y0 = (int)(t / cols) * o.height;
      for (int y = 0; y < o.height; ++y)
        std::memcpy(&tile[(size_t)y * o.width * 3], rgb + ((size_t)(y0 + y) * frame_width + x0) * 3,
                    (size_t)o.width * 3);
      writers[t]->add_frame(tile.data());
    }
  };
  render::render_rollouts(*venv, names, policy_actions(learner, ids), o, sink);
  for (auto& w : writers) w->close();
  return files;
}

}  // namespace app
