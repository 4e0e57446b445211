// door-open-v2 (spec §2.4): swing a hinged cabinet door open by its handle, toward the robot.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kDoorOpenSpec = {
    "door-open", "door_open.xml", "sawyer_door_pull.xml", {0, 0.6, 0.2},
    3, {0.0f, 0.85f, 0.15f}, {0.1f, 0.95f, 0.15f},
    0.0, {-0.3, 0.4, 0.1499}, {-0.2, 0.5, 0.1501}};
// clang-format on

// the target sits at the door position plus this offset (the open door's handle x)
constexpr double kTargetOffset[3] = {-0.3, -0.45, 0.0};
// success: the handle's x within this of the target's x
constexpr double kSuccessX = 0.08;

class DoorOpenTask : public Task {
 public:
  const TaskSpec& spec() const override { return kDoorOpenSpec; }

  void bind(const Sim& sim) override {
    door_body_ = sim.body("door");
    handle_geom_ = sim.geom("handle");
    door_joint_ = sim.joint("doorjoint");
    goal_site_ = sim.site("goal");
  }

  void reset(Sim& sim, const double* vec) override {
    // the cabinet at D, the door closed, the target in front and to the left of it
    for (int k = 0; k < 3; ++k) {
      ep_.door_pos[k] = vec[k];
      sim.m->body_pos[3 * door_body_ + k] = vec[k];
      target_[k] = vec[k] + kTargetOffset[k];
      sim.m->site_pos[3 * goal_site_ + k] = target_[k];
    }
    sim.set_joint_qpos(door_joint_, 0.0);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the handle geom's position and its orientation as (x, y, z, w)
    const double* p = sim.geom_pos(handle_geom_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(handle_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    double theta = sim.joint_qpos(door_joint_);
    double grab = (std::min(1.0, std::max(-1.0, act[3])) + 1.0) / 2.0;
    double ready = 0, opened = 0;
    shaping(obs, theta, &ready, &opened);

    StepInfo info;
    info.success = std::fabs(obs[4] - target_[0]) <= kSuccessX;
    info.reward = info.success ? 10.0 : 2.0 * hamacher(ready, grab) + 8.0 * opened;
    info.near_object = ready;
    info.grasp_success = grab >= 0.5 ? 1.0 : 0.0;
    info.grasp_reward = grab;
    info.in_place_reward = opened;
    info.obj_to_target = 0;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    // aim 5 cm toward -x of the handle point; it moves with the door, so the hand keeps swinging
    double aim[3] = {obs[4] - 0.05, obs[5], obs[6]};
    double to[3];
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.12) {
      // above the handle, between the grip bar and the door
      to[0] = aim[0] + 0.06, to[1] = aim[1] + 0.02, to[2] = aim[2] + 0.2;
    } else if (std::fabs(hand[2] - aim[2]) > 0.04) {
      // behind the bar: first over it, well above the handle (closed fingers reaching down
      // early catch the handle's end), then down
      to[0] = aim[0] + 0.06, to[1] = aim[1] + 0.02;
      const bool over = std::hypot(hand[0] - to[0], hand[1] - to[1]) <= 0.02;
      to[2] = over ? aim[2] : aim[2] + 0.12;
    } else {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = 1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

  // the two shaping terms of the V2 reward (ready to pull, door opened)
  static void shaping(const double obs[39], double theta, double* ready, double* opened) {
    const double* h = obs;
    double q[3] = {obs[4] - 0.05, obs[5], obs[6]};
    // a floor that rises with the xy distance from the handle: stay high while far away
    double radius = std::hypot(h[0] - q[0], h[1] - q[1]);
    double floor = radius <= 0.12 ? 0.0 : 0.04 * std::log(radius - 0.12) + 0.4;
    double above =
        h[2] >= floor ? 1.0 : tolerance(floor - h[2], 0.0, 0.01, floor / 2.0, Sigmoid::long_tail);
    double off[3] = {h[0] - q[0] - 0.05, h[1] - q[1] - 0.03, h[2] - q[2] + 0.01};
    double near = tolerance(norm3(off), 0.0, 0.06, 0.5, Sigmoid::long_tail);
    *ready = hamacher(above, near);
    // a little for any opening, the rest for opening to 2pi/3 - [0, 0.5]
    *opened = 0.2 * (theta < -M_PI / 90.0 ? 1.0 : 0.0) +
              0.8 * tolerance(2.0 * M_PI / 3.0 + theta, 0.0, 0.5, M_PI / 3.0, Sigmoid::long_tail);
  }

 private:
  struct Episode {
    double door_pos[3];  // obj_init_pos: the sampled door body position D
  } ep_{};
  int door_body_ = -1, handle_geom_ = -1, door_joint_ = -1, goal_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_door_open_task() { return std::make_unique<DoorOpenTask>(); }

}  // namespace env
