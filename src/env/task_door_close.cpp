// door-close-v2 (MT50 spec P2.3): push the cabinet door of door-open (models/door_open.xml, the
// same object file) shut from 90 degrees open. The hand starts at the mocap's x lower bound.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kDoorCloseSpec = {
    "door-close", "door_open.xml", "sawyer_door_pull.xml", {-0.5, 0.6, 0.2},
    3, {0.0f, 0.85f, 0.15f}, {0.1f, 0.95f, 0.15f},
    0.0, {0.2, 0.65, 0.1499}, {0.3, 0.75, 0.1501}};
// clang-format on

// the target: the door position plus this offset (the closed door's handle point, give or take)
constexpr double kTargetOffset[3] = {0.2, -0.2, 0.0};
// the door starts this far open (V2 sets the hinge to -1.5708)
constexpr double kOpenAngle = -1.5708;
constexpr double kSuccess = 0.08;   // success radius of the handle point
constexpr double kSaturate = 0.05;  // the reward is 10 inside this (and in_place's bound)

class DoorCloseTask : public Task {
 public:
  const TaskSpec& spec() const override { return kDoorCloseSpec; }

  void bind(const Sim& sim) override {
    door_body_ = sim.body("door");
    handle_geom_ = sim.geom("handle");
    door_joint_ = sim.joint("doorjoint");
    goal_site_ = sim.site("goal");
  }

  void reset(Sim& sim, const double* vec) override {
    // the cabinet at D (obj_init_pos = D, not the handle), the target beside it, door open
    for (int k = 0; k < 3; ++k) {
      ep_.door_pos[k] = vec[k];
      sim.m->body_pos[3 * door_body_ + k] = vec[k];
      target_[k] = vec[k] + kTargetOffset[k];
      sim.m->site_pos[3 * goal_site_ + k] = target_[k];
    }
    sim.set_joint_qpos(door_joint_, kOpenAngle);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the handle point and its frame as (x, y, z, w), as in door-open
    const double* p = sim.geom_pos(handle_geom_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(handle_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    // door near the target (margin: the door body's distance to it, 0.2828)
    double in_place =
        tolerance(obj_to_target, 0, kSaturate, dist3(ep_.door_pos, target_), Sigmoid::gaussian);
    // tcp near the target; the margin uses hand_init_pos (the mocap target, not init_tcp) and
    // the current handle point, as V2 does
    double hand_margin = dist3(kDoorCloseSpec.hand_init, p) + 0.1;
    double hand = tolerance(dist3(tcp, target_), 0, 0.0125, hand_margin, Sigmoid::gaussian);

    StepInfo info;
    info.reward = obj_to_target < kSaturate ? 10.0 : 3.0 * hand + 6.0 * in_place;
    info.success = obj_to_target <= kSuccess;
    info.near_object = 0;
    info.grasp_success = 1;
    info.grasp_reward = 1;
    // V2 reports the hand term under this key
    info.in_place_reward = hand;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    // straight to the goal: from x = -0.5 the hand sweeps +x into the open panel and shuts it
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (obs[36 + k] - obs[k]);
    act[3] = 1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double door_pos[3];  // obj_init_pos: the sampled door body position D
  } ep_{};
  int door_body_ = -1, handle_geom_ = -1, door_joint_ = -1, goal_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_door_close_task() { return std::make_unique<DoorCloseTask>(); }

}  // namespace env
