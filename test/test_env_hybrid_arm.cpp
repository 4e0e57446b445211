// Our scenes with the genuine arm: the tables, objects, joints and physics settings of our scenes
// against the genuine Meta-World V2 scenes, with the arm taken out of the comparison. The hybrid
// is composed in a scratch folder from a copy of models/ whose hand is replaced by MJCF includes
// of the genuine arm (objects/assets/xyz_base*.xml of ../shared/metaworld_v2_assets); nothing of
// Meta-World is written into the project. Skipped when the genuine scenes are absent.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "env/registry.h"
#include "env/sawyer.h"
#include "env/task_vectors.h"
#include "genuine_assets.h"
#include "scratch.h"

namespace fs = std::filesystem;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  REQUIRE(f.good());
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  REQUIRE(f.good());
  f << text;
}

// a copy of models/ under root whose gripper is the genuine arm (includes resolve relative to the
// scene's folder: models/gen -> the genuine objects/assets; its meshes are ../objects/meshes)
std::string compose_hybrid(const std::string& root, const std::string& assets) {
  const std::string models = root + "/models";
  fs::copy(env::models_dir(), models, fs::copy_options::recursive);
  fs::create_directory_symlink(assets + "/objects/assets", models + "/gen");
  fs::create_directory_symlink(assets + "/objects", root + "/objects");
  std::string physics = read_file(models + "/common/physics.xml");
  const size_t end = physics.rfind("</mujoco>");
  REQUIRE(end != std::string::npos);
  physics.insert(end, "  <include file=\"gen/xyz_base_dependencies.xml\"/>\n");
  write_file(models + "/common/physics.xml", physics);
  write_file(models + "/common/gripper.xml",
             "<mujoco>\n  <include file=\"gen/xyz_base.xml\"/>\n</mujoco>\n");
  write_file(models + "/common/gripper_control.xml",
             "<mujoco>\n"
             "  <actuator>\n"
             "    <position joint=\"r_close\" kp=\"400\" ctrllimited=\"true\" ctrlrange=\"-1 1\"/>\n"
             "    <position joint=\"l_close\" kp=\"400\" ctrllimited=\"true\" ctrlrange=\"-1 1\"/>\n"
             "  </actuator>\n"
             "  <equality>\n"
             "    <weld body1=\"mocap\" body2=\"hand\" solref=\"0.02 1\"/>\n"
             "  </equality>\n"
             "</mujoco>\n");
  return models;
}

std::unique_ptr<env::SawyerEnv> make_env(int task, const std::string& path) {
  std::unique_ptr<env::Task> t = env::make_task(task);
  return std::make_unique<env::SawyerEnv>(std::move(t), env::load_model(path), path);
}

}  // namespace

TEST_CASE("our scenes with the genuine arm keep the hand within 5 mm of the genuine scenes'") {
  const std::string assets = test_util::genuine_assets("objects/assets/xyz_base.xml");
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  const std::string models =
      compose_hybrid(test_util::scratch_dir("paco_test_hybrid", "arm"), assets);
  const std::vector<double> vecs = env::mt10_task_vectors(0);
  // 12 episodes: the button's episode 10 is one where a closed finger rests on the edge of the
  // box's hole; with a box of exact right angles it slipped in where it holds on the genuine box
  // (the hands 2 cm apart), with the spec's -1.57 rad frames they stay within 1 mm
  const int episodes = 12;
  for (int task : env::available_tasks()) {
    const std::string name = env::kMT10Names[task];
    CAPTURE(name);
    std::unique_ptr<env::Task> probe = env::make_task(task);
    auto hybrid = make_env(task, models + "/" + probe->spec().scene_file);
    auto genuine = make_env(task, env::scene_path(*probe, assets));
    // the hybrid carries the genuine arm (its joints), our own scene does not
    CHECK(mj_name2id(hybrid->sim().m, mjOBJ_JOINT, "right_j0") >= 0);
    auto ours = make_env(task, env::scene_path(*probe, ""));
    CHECK(mj_name2id(ours->sim().m, mjOBJ_JOINT, "right_j0") < 0);
    double worst = 0;
    for (int ep = 0; ep < episodes; ++ep) {
      const double* v = &vecs[((size_t)task * env::kGoalsPerTask + ep) * 6];
      double oh[39], og[39], a[4];
      env::StepInfo ih, ig;
      hybrid->reset(v, oh);
      genuine->reset(v, og);
      for (int s = 0; s < 150; ++s) {
        hybrid->task().expert(oh, a);
        hybrid->step(a, oh, &ih);
        genuine->step(a, og, &ig);
        const double dev = std::hypot(oh[0] - og[0], oh[1] - og[1], oh[2] - og[2]);
        worst = std::max(worst, dev);
      }
    }
    CHECK(worst < 0.005);
  }
}
