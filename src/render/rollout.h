// Rendered episodes: every instance of an env::VecEnv stepped in lockstep by an action function
// (a policy, the scripted experts), one tile per instance in a grid, each tile with a caption
// (task, episode, step, last reward, success so far). Frames go to a callback (a VideoWriter,
// a test's buffer). Creates its own headless GL context for the call.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "env/vec_env.h"

namespace render {

struct RolloutOptions {
  int width = 480, height = 480;  // one tile (the frame is cols x rows tiles)
  std::string camera = "corner";  // a camera name of the scenes, or "free"
  int episodes = 1;               // episodes per instance (each max_steps steps)
  int stride = 1;                 // a frame every stride steps
  bool caption = true;
  bool genuine_scenes = false;  // draw MuJoCo's default geom groups (the genuine scenes)
};

// actions (N, 4) in [-1, 1] for venv's current observations
using ActionFn = std::function<void(env::VecEnv& venv, float* actions)>;
// one finished frame: rgb (height, width, 3), top row first
using FrameFn = std::function<void(const uint8_t* rgb, int width, int height)>;

struct RolloutResult {
  int frames = 0;
  int frame_width = 0, frame_height = 0;
  std::vector<int> successes;     // (N) episodes with a success at any step
  std::vector<double> returns;    // (N) mean episode return
  double render_seconds = 0;      // drawing and reading back the tiles (wall clock)
  double render_cpu_seconds = 0;  // the same in CPU time of all the process's threads
  double total_seconds = 0;       // everything (simulation and actions included)
  std::string gl_renderer;        // the GL renderer string (e.g. llvmpipe)
};

// the grid for n tiles: few blank tiles and a landscape frame (10 -> 5 x 2, 4 -> 2 x 2)
void grid_shape(int n, int* cols, int* rows);

// a tile's caption: the label (and episode), the step and the last step's reward, and the step
// of the first success so far (-1: none yet)
std::string caption_text(const std::string& label, int episode, int episodes, int step,
                         double reward, int first_success);

// render `o.episodes` episodes of every instance; labels (N) name the tiles
RolloutResult render_rollouts(env::VecEnv& venv, const std::vector<std::string>& labels,
                              const ActionFn& act, const RolloutOptions& o, const FrameFn& sink);

}  // namespace render
