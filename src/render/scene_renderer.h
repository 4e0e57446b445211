// MuJoCo's renderer on one model: the visual scene, its GPU context (meshes, textures, fonts),
// a camera chosen by name, and frames read back as RGB rows (top row first) with an optional
// caption drawn over the top-left corner. Needs a current GlContext on the calling thread.
#pragma once
#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>
#include <vector>

namespace render {

// the cameras a model names, in model order, plus "free" (a view of the whole table)
std::vector<std::string> camera_names(const mjModel* m);

// which geom groups are drawn: ours (0, 1 and the coloured solids of group 4; not the mocap
// marker of group 2) or MuJoCo's default (0, 1, 2: the genuine scenes' visual meshes)
enum class GeomGroups { ours, mujoco_default };

class SceneRenderer {
 public:
  // frames of width x height pixels from camera `camera` (a name of camera_names(m)); an
  // unknown camera is a one-line util::Error naming the scene and the cameras it has.
  // `m` must outlive the renderer (the scene reads it at every frame)
  SceneRenderer(const mjModel* m, int width, int height, const std::string& camera,
                GeomGroups groups, const std::string& scene_label);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // draw d's state (MuJoCo uses d's stack for scratch, the state is not changed) with a
  // caption box in the top-left corner (lines separated by '\n'; "" for none);
  // rgb (height, width, 3), top row first
  void render(mjData* d, const std::string& caption, uint8_t* rgb);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  const mjModel* m_;
  int width_, height_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<uint8_t> flipped_;  // (height, width, 3) GL's bottom-up rows
};

}  // namespace render
