// Rendered lockstep episodes of a VecEnv, tiled.
#include "render/rollout.h"

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>

#include "render/gl_context.h"
#include "render/scene_renderer.h"
#include "util/error.h"

namespace render {

namespace {
double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
// CPU seconds of the whole process (llvmpipe draws on threads of its own)
double cpu_seconds_now() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
}  // namespace

void grid_shape(int n, int* cols, int* rows) {
  // score: blank tiles + how far the tile grid's aspect is from 16:9 (log ratio)
  double best = 1e9;
  *cols = n;
  *rows = 1;
  for (int c = 1; c <= n; ++c) {
    const int r = (n + c - 1) / c;
    const double score = (double)(c * r - n) + std::fabs(std::log((double)c / r / (16.0 / 9.0)));
    if (score < best - 1e-12) {
      best = score;
      *cols = c;
      *rows = r;
    }
  }
}

std::string caption_text(const std::string& label, int episode, int episodes, int step,
                         double reward, int first_success) {
  char buf[96];
  std::string text = label;
  if (episodes > 1) text += "  ep " + std::to_string(episode + 1) + "/" + std::to_string(episodes);
  if (step == 0)
    std::snprintf(buf, sizeof buf, "\nstep 0  reward -");
  else
    std::snprintf(buf, sizeof buf, "\nstep %d  reward %.2f", step, reward);
  text += buf;
  if (first_success < 0)
    text += "\nsuccess no";
  else
    text += "\nsuccess at step " + std::to_string(first_success);
  return text;
}

RolloutResult render_rollouts(env::VecEnv& venv, const std::vector<std::string>& labels,
                              const ActionFn& act, const RolloutOptions& o, const FrameFn& sink) {
  const double t0 = seconds_now();
  const int n = venv.size();
  if ((int)labels.size() != n) util::fail("render: %zu labels for %d instances", labels.size(), n);
  if (o.episodes < 1) util::fail("render: episodes must be >= 1 (got %d)", o.episodes);
  if (o.stride < 1) util::fail("render: stride must be >= 1 (got %d)", o.stride);
  auto gl = GlContext::create();
  RolloutResult res;
  res.gl_renderer = gl->renderer();
  // one renderer per instance (each scene has its own meshes, textures and edited bodies)
  std::vector<std::unique_ptr<SceneRenderer>> tiles;
  for (int i = 0; i < n; ++i)
    tiles.push_back(std::make_unique<SceneRenderer>(
        venv.instance(i).sim().m, o.width, o.height, o.camera,
        o.genuine_scenes ? GeomGroups::mujoco_default : GeomGroups::ours,
        venv.instance(i).sim().scene));
  int cols = 1, rows = 1;
  grid_shape(n, &cols, &rows);
  res.frame_width = cols * o.width;
  res.frame_height = rows * o.height;
  std::vector<uint8_t> frame((size_t)res.frame_width * res.frame_height * 3, 0);  // (H, W, 3)
  std::vector<uint8_t> tile((size_t)o.width * o.height * 3);                      // (h, w, 3)
  std::vector<float> actions((size_t)n * env::VecEnv::kActDim);                   // (N, 4)
  // per instance: the running episode's step, last reward, return and first success step
  std::vector<int> step(n, 0), first_success(n, -1), episode(n, 0);
  std::vector<double> last_reward(n, 0.0), ret(n, 0.0);
  res.successes.assign(n, 0);
  res.returns.assign(n, 0.0);
  std::string caption;
  const long total_steps = (long)o.episodes * venv.max_steps();
  for (long s = 0; s < total_steps; ++s) {
    // the frame of the state the next action is taken in
    if (s % venv.max_steps() % o.stride == 0) {
      const double r0 = seconds_now(), c0 = cpu_seconds_now();
      for (int i = 0; i < n; ++i) {
        caption = o.caption ? caption_text(labels[i], episode[i], o.episodes, step[i],
                                           last_reward[i], first_success[i])
                            : "";
        tiles[i]->render(venv.instance(i).sim().d, caption, tile.data());
        const int x0 = (i % cols) * o.width, y0 = (i / cols) * o.height;
        for (int y = 0; y < o.height; ++y)
          std::memcpy(&frame[((size_t)(y0 + y) * res.frame_width + x0) * 3],
                      &tile[(size_t)y * o.width * 3], (size_t)o.width * 3);
      }
      res.render_seconds += seconds_now() - r0;
      res.render_cpu_seconds += cpu_seconds_now() - c0;
      sink(frame.data(), res.frame_width, res.frame_height);
      ++res.frames;
    }
    act(venv, actions.data());
    venv.step(actions.data());
    // episode bookkeeping (the env resets an instance itself at its time limit)
    for (int i = 0; i < n; ++i) {
      last_reward[i] = venv.reward()[i];
      ret[i] += venv.reward()[i];
      if (venv.success()[i] && first_success[i] < 0) first_success[i] = step[i] + 1;
      ++step[i];
      if (venv.episode_done()[i]) {
        res.successes[i] += first_success[i] >= 0;
        res.returns[i] += ret[i] / o.episodes;
        step[i] = 0;
        first_success[i] = -1;
        ret[i] = 0;
        last_reward[i] = 0;
        ++episode[i];
      }
    }
  }
  res.total_seconds = seconds_now() - t0;
  return res;
}

}  // namespace render
