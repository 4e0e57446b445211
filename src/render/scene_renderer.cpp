// MuJoCo's offscreen renderer on one model.
#include "render/scene_renderer.h"

#include <algorithm>
#include <cstring>

#include "render/gl_context.h"
#include "util/error.h"

namespace render {

std::vector<std::string> camera_names(const mjModel* m) {
  std::vector<std::string> names;
  for (int i = 0; i < m->ncam; ++i) {
    const char* n = mj_id2name(m, mjOBJ_CAMERA, i);
    if (n && *n) names.push_back(n);
  }
  names.push_back("free");
  return names;
}

SceneRenderer::SceneRenderer(const mjModel* m, int width, int height, const std::string& camera,
                             GeomGroups groups, const std::string& scene_label)
    : m_(m), width_(width), height_(height) {
  if (!available()) util::fail("render: %s", missing_reason().c_str());
  if (width < 1 || height < 1 || width > 4096 || height > 4096)
    util::fail("render: frame size %dx%d outside 1..4096", width, height);
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);

  // the camera: a named one of the model, or the free view over the table
  if (camera == "free") {
    camera_.type = mjCAMERA_FREE;
    camera_.lookat[0] = 0;
    camera_.lookat[1] = 0.65;
    camera_.lookat[2] = 0.1;
    camera_.distance = 1.5;
    camera_.azimuth = 135;
    camera_.elevation = -30;
  } else {
    const int id = mj_name2id(m, mjOBJ_CAMERA, camera.c_str());
    if (id < 0) {
      std::string list;
      for (const auto& n : camera_names(m)) list += (list.empty() ? "" : ", ") + n;
      util::fail("render: no camera '%s' in %s (cameras: %s)", camera.c_str(), scene_label.c_str(),
                 list.c_str());
    }
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = id;
  }

  // geom groups: ours hide the mocap marker (2) and show the solids (4); sites 0-2 (the goals)
  if (groups == GeomGroups::ours) {
    for (int g = 0; g < mjNGROUP; ++g) option_.geomgroup[g] = (g == 0 || g == 1 || g == 4);
    // the arm-reach tendons are a model of the arm's stretch, not something to see
    option_.flags[mjVIS_TENDON] = 0;
  }

  // the offscreen buffer must hold a frame: MuJoCo 2.2 sizes it from the model's
  // visual/global offwidth/offheight, so the context is made from a copy that asks for ours
  mjModel* sized = mj_copyModel(nullptr, m);
  sized->vis.global.offwidth = width;
  sized->vis.global.offheight = height;
  // the shadow map at about twice the frame (MuJoCo's 4096 cost llvmpipe 1.5x the CPU time
  // of 2048 per 480 x 480 frame, and 1024 looks the same there)
  sized->vis.quality.shadowsize = std::max(width, height) > 512 ? 2048 : 1024;
  mjv_makeScene(m, &scene_, 4000);
  // the caption font at a readable size for the frame (MuJoCo's fonts are ~15 px at 100 %)
  const int font = std::min(width, height) >= 720   ? mjFONTSCALE_150
                   : std::min(width, height) >= 320 ? mjFONTSCALE_100
                                                    : mjFONTSCALE_50;
  mjr_makeContext(sized, &context_, font);
  mj_deleteModel(sized);
  if (context_.offWidth < width || context_.offHeight < height)
    util::fail("render: offscreen buffer %dx%d is smaller than the frame %dx%d", context_.offWidth,
               context_.offHeight, width, height);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  flipped_.resize((size_t)width * height * 3);
}

SceneRenderer::~SceneRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void SceneRenderer::render(mjData* d, const std::string& caption, uint8_t* rgb) {
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  mjv_updateScene(m_, d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  // a brighter headlight than MuJoCo's default (our scenes have one dim overhead light)
  for (int i = 0; i < scene_.nlight; ++i)
    if (scene_.lights[i].headlight) {
      for (int k = 0; k < 3; ++k) {
        scene_.lights[i].ambient[k] = 0.25f;
        scene_.lights[i].diffuse[k] = 0.6f;
      }
    }
  mjr_render(viewport, &scene_, &context_);
  // a named camera whose image "up" points down in the world (the genuine scenes' corner: y axis
  // -0.2 -0.2 -1) gives a picture on its head: turned 180 degrees (before the caption is drawn),
  // it is the view from there upright
  const size_t pixels = (size_t)width_ * height_;
  if (camera_.type == mjCAMERA_FIXED && d->cam_xmat[9 * camera_.fixedcamid + 7] < 0) {
    mjr_readPixels(flipped_.data(), nullptr, viewport, &context_);
    for (size_t i = 0, j = pixels - 1; i < j; ++i, --j)
      for (int k = 0; k < 3; ++k) std::swap(flipped_[3 * i + k], flipped_[3 * j + k]);
    mjr_drawPixels(flipped_.data(), nullptr, viewport, &context_);
  }
  if (!caption.empty())
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, caption.c_str(), nullptr, &context_);
  mjr_readPixels(flipped_.data(), nullptr, viewport, &context_);
  // GL's rows run bottom-up: the image's top row is the last one read
  const size_t row = (size_t)width_ * 3;
  for (int y = 0; y < height_; ++y)
    std::memcpy(rgb + (size_t)y * row, flipped_.data() + (size_t)(height_ - 1 - y) * row, row);
}

}  // namespace render
