// reach-v2 (spec §2.1): bring the fingertips (tcp_center) to a goal in the air.
#include <algorithm>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kReachSpec = {
    "reach", "reach.xml", "sawyer_reach_v2.xml", {0, 0.6, 0.2},
    6, {-0.1f, 0.6f, 0.02f, -0.1f, 0.8f, 0.05f}, {0.1f, 0.7f, 0.02f, 0.1f, 0.9f, 0.3f},
    0.15, {-0.1, 0.8, 0.05}, {0.1, 0.9, 0.3}};
// clang-format on

class ReachTask : public Task {
 public:
  const TaskSpec& spec() const override { return kReachSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_geom_ = sim.geom("objGeom");
    obj_joint_ = sim.joint("objjoint");
  }

  void reset(Sim& sim, const double* vec) override {
    // puck at v[0:3] (unused by the reward), goal v[3:6]
    sim.set_free_joint_pos(obj_joint_, vec);
    for (int k = 0; k < 3; ++k) target_[k] = vec[3 + k];
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* p = sim.body_pos(obj_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(obj_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    // R = 10 tol(|tcp - goal|; [0, 0.05], |hand_init - goal|, long_tail)
    double tcp[3];
    sim.tcp_center(tcp);
    double d = dist3(tcp, target_);
    double margin = dist3(sim.hand_init, target_);
    double in_place = tolerance(d, 0, 0.05, margin, Sigmoid::long_tail);
    StepInfo info;
    info.reward = 10 * in_place;
    info.success = d <= 0.05;
    info.near_object = d;
    info.grasp_success = 1;
    info.grasp_reward = d;
    info.in_place_reward = in_place;
    info.obj_to_target = d;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    // go to the goal with gain 5, gripper 0
    for (int k = 0; k < 3; ++k) act[k] = 5 * (obs[36 + k] - obs[k]);
    act[3] = 0;
  }

  EpisodeState episode_state() override { return {nullptr, 0}; }

 private:
  int obj_body_ = -1, obj_geom_ = -1, obj_joint_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_reach_task() { return std::make_unique<ReachTask>(); }

}  // namespace env
