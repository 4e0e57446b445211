// The hybrid-arm check, shared by test_env_hybrid_arm*.cpp: our scenes with the genuine arm
// against the genuine Meta-World V2 scenes, so that the tables, objects, joints and physics
// settings of our scenes are compared with the arm taken out. The hybrid is composed in a scratch
// folder from a copy of models/ whose hand is replaced by MJCF includes of the genuine arm
// (objects/assets/xyz_base*.xml of ../shared/metaworld_v2_assets); nothing of Meta-World is
// written into the project. The suites skip when the genuine scenes are absent.
//
// The statistic: the episode's worst step (the largest hand distance over its 150 steps), and of
// the 12 episodes per task the third largest, which must stay under 5 mm. Contact-rich episodes
// diverge chaotically with floating-point details (a finger resting on an edge slips off in one
// build and holds in another: button-press-topdown's worst episode is 1.7 mm in the release build,
// 5.8 mm in the sanitizer build), so the check tolerates two such episodes per task and still
// fails where a scene differs, which parts the hands in more of them. docs/environment.md has the
// numbers of every build.
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "env/benchmark.h"
#include "env/registry.h"
#include "env/sawyer.h"
#include "env/task_vectors.h"
#include "genuine_assets.h"
#include "scratch.h"
#include "util/stats.h"

namespace hybrid_arm {

// episodes per task (PACO_HYBRID_EPISODES overrides, for measuring), the bound, and how many of a
// task's episodes may exceed it
constexpr int kEpisodes = 12;
constexpr double kBoundM = 0.005;
constexpr int kChaoticEpisodes = 2;

// tasks whose scenes still differ from the genuine ones (the hands parted in more episodes than
// chaos explains, in every build), each bounded at about 1.5 times its largest measured statistic
// over the builds, so that it cannot grow unnoticed; docs/environment.md has the numbers
struct KnownGap {
  const char* task;
  double bound_m;
};
// none at present: plate-slide-side, the last one, is under 5 mm since its nets are convex meshes
// fitted to the genuine hulls' faces (76.1 mm as boxes, 4.99 as box-shaped meshes, 2.3 now); an
// entry reads {"task-name", bound_m}
constexpr std::array<KnownGap, 0> kKnownGaps{};

// the bound of a task's checked statistic: 5 mm, or its known gap's
inline double bound_for(const std::string& task) {
  for (const KnownGap& g : kKnownGaps)
    if (task == g.task) return g.bound_m;
  return kBoundM;
}

inline int episodes() {
  const char* e = std::getenv("PACO_HYBRID_EPISODES");
  return e ? std::max(kChaoticEpisodes + 1, std::min(env::kGoalsPerTask, std::atoi(e))) : kEpisodes;
}

inline std::string read_text(const std::string& path) {
  std::ifstream f(path);
  REQUIRE(f.good());
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  REQUIRE(f.good());
  f << text;
}

// a copy of models/ under root whose gripper is the genuine arm (includes resolve relative to the
// scene's folder: models/gen -> the genuine objects/assets; its meshes are ../objects/meshes);
// returns the copy's models folder
inline std::string compose(const std::string& root, const std::string& assets) {
  namespace fs = std::filesystem;
  const std::string models = root + "/models";
  fs::copy(env::models_dir(), models, fs::copy_options::recursive);
  fs::create_directory_symlink(assets + "/objects/assets", models + "/gen");
  fs::create_directory_symlink(assets + "/objects", root + "/objects");
  std::string physics = read_text(models + "/common/physics.xml");
  const size_t end = physics.rfind("</mujoco>");
  REQUIRE(end != std::string::npos);
  physics.insert(end, "  <include file=\"gen/xyz_base_dependencies.xml\"/>\n");
  write_text(models + "/common/physics.xml", physics);
  write_text(models + "/common/gripper.xml",
             "<mujoco>\n  <include file=\"gen/xyz_base.xml\"/>\n</mujoco>\n");
  write_text(
      models + "/common/gripper_control.xml",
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

inline std::unique_ptr<env::SawyerEnv> make_env(const std::string& task, const std::string& path) {
  std::unique_ptr<env::Task> t = env::make_task(task);
  return std::make_unique<env::SawyerEnv>(std::move(t), env::load_model(path), path);
}

// each episode's largest distance between the hybrid's hand and the genuine one: our expert acts
// on the hybrid's observation, the genuine scene gets the same actions; vecs: (n, 6), one per
// episode; returns (n)
inline std::vector<double> episode_max_dev(const std::string& task, const std::string& models,
                                           const std::string& assets, const double* vecs, int n) {
  std::unique_ptr<env::Task> probe = env::make_task(task);
  auto hybrid = make_env(task, models + "/" + probe->spec().scene_file);
  auto genuine = make_env(task, env::scene_path(*probe, assets));
  // the hybrid carries the genuine arm (its joints)
  CHECK(mj_name2id(hybrid->sim().m, mjOBJ_JOINT, "right_j0") >= 0);
  std::vector<double> out(n, 0.0);
  for (int ep = 0; ep < n; ++ep) {
    double oh[39], og[39], a[4];
    env::StepInfo ih, ig;
    hybrid->reset(vecs + 6 * ep, oh);
    genuine->reset(vecs + 6 * ep, og);
    for (int s = 0; s < 150; ++s) {
      hybrid->task().expert(oh, a);
      hybrid->step(a, oh, &ih);
      genuine->step(a, og, &ig);
      out[ep] = std::max(out[ep], std::hypot(oh[0] - og[0], oh[1] - og[1], oh[2] - og[2]));
    }
  }
  return out;
}

// the check for a list of tasks; vecs_of(name) gives the task's 50 goal vectors ((50, 6)); one
// line per task: the median, the checked and the worst of its episodes' worst steps
template <class Vectors>
void check_tasks(const std::vector<std::string>& tasks, const char* label, Vectors vecs_of) {
  const std::string assets = test_util::genuine_assets("objects/assets/xyz_base.xml");
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  const std::string models = compose(test_util::scratch_dir("paco_test_hybrid", label), assets);
  // our own scenes do not carry the arm
  {
    std::unique_ptr<env::Task> probe = env::make_task(tasks[0]);
    auto ours = make_env(tasks[0], env::scene_path(*probe, ""));
    CHECK(mj_name2id(ours->sim().m, mjOBJ_JOINT, "right_j0") < 0);
  }
  const int n = episodes();
  for (const std::string& name : tasks) {
    CAPTURE(name);
    const std::vector<double> vecs = vecs_of(name);
    REQUIRE(vecs.size() >= (size_t)n * 6);
    std::vector<double> em = episode_max_dev(name, models, assets, vecs.data(), n);
    std::sort(em.begin(), em.end());
    const double checked = em[n - 1 - kChaoticEpisodes];
    std::string sorted;
    char cell[32];
    for (double m : em) {
      std::snprintf(cell, sizeof(cell), " %.1f", 1e3 * m);
      sorted += cell;
    }
    const double bound = bound_for(name);
    std::printf(
        "hybrid %-26s median %.2f mm, checked (%d-th of %d) %.2f mm < %.0f mm%s, worst "
        "%.2f mm; episodes' worst steps (mm):%s\n",
        name.c_str(), 1e3 * util::median(em), n - kChaoticEpisodes, n, 1e3 * checked, 1e3 * bound,
        bound > kBoundM ? " (known gap)" : "", 1e3 * em.back(), sorted.c_str());
    CHECK(checked < bound);
  }
}

// part 1..4 of the forty MT50 tasks beyond MT10 (ten each, in MT50 order, as the spec's parts),
// with the goals of MT50(seed=0)
inline void check_mt50_part(int part) {
  const env::Benchmark mt50 = env::Benchmark::parse("mt50");
  std::vector<std::string> further;
  for (const std::string& name : mt50.tasks())
    if (env::mt10_index(name) < 0) further.push_back(name);
  REQUIRE(further.size() == 40);
  const std::vector<std::string> tasks(further.begin() + 10 * (part - 1),
                                       further.begin() + 10 * part);
  const std::vector<double> vecs = mt50.task_vectors();  // (50 x 50, 6)
  check_tasks(tasks, ("mt50_p" + std::to_string(part)).c_str(), [&](const std::string& name) {
    const size_t row = (size_t)mt50.index(name) * env::kGoalsPerTask * 6;
    return std::vector<double>(vecs.begin() + row, vecs.begin() + row + env::kGoalsPerTask * 6);
  });
}

}  // namespace hybrid_arm
