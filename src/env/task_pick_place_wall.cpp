// pick-place-wall-v2 (MT50 spec P3.5): lift the puck over a wall and place it at a goal behind.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kPickPlaceWallSpec = {
    "pick-place-wall", "pick_place_wall.xml", "sawyer_pick_place_wall_v2.xml", {0, 0.6, 0.2},
    6, {-0.05f, 0.6f, 0.015f, -0.05f, 0.85f, 0.05f}, {0.05f, 0.65f, 0.015f, 0.05f, 0.9f, 0.3f},
    0.15, {-0.05, 0.85, 0.05}, {0.05, 0.9, 0.3}};
// clang-format on

class PickPlaceWallTask : public Task {
 public:
  const TaskSpec& spec() const override { return kPickPlaceWallSpec; }

  void bind(const Sim& sim) override {
    obj_geom_ = sim.geom("objGeom");
    obj_joint_ = sim.joint("objjoint");
  }

  void reset(Sim& sim, const double* vec) override {
    // the puck at v[0:3]: z 0.015, 5 mm inside the table as in V2 (contact pushes it up)
    for (int k = 0; k < 3; ++k) ep_.obj_init[k] = vec[k], target_[k] = vec[3 + k];
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* p = sim.geom_pos(obj_geom_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(obj_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    const double* o0 = ep_.obj_init;
    double tcp[3];
    sim.tcp_center(tcp);
    // ip1: toward a via-point above the wall, z weighted 3x; ip2: toward the goal
    const double via[3] = {target_[0], 0.77, 0.25};
    double sp[3] = {p[0] - via[0], p[1] - via[1], 3 * (p[2] - via[2])};
    double s0[3] = {o0[0] - via[0], o0[1] - via[1], 3 * (o0[2] - via[2])};
    double ip1 = tolerance(norm3(sp), 0, 0.05, norm3(s0), Sigmoid::long_tail);
    double obj_to_target = dist3(p, target_);
    double ip2 = tolerance(obj_to_target, 0, 0.05, dist3(o0, target_), Sigmoid::long_tail);
    CagingParams cp{0.015, 0.05, 0.01, 0.005};
    double og = gripper_caging(sim, act, p, o0, cp);
    double tcp_to_obj = dist3(p, tcp);

    // lifted in the fingers: toward the via-point, then past the wall toward the goal
    double ig = hamacher(og, ip1);
    double r = ig;
    if (tcp_to_obj < 0.02 && obs[3] > 0 && p[2] - 0.015 > o0[2]) {
      r = ig + 1 + 4 * ip1;
      if (p[1] > 0.75) r = ig + 5 + 3 * ip2;
    }
    if (obj_to_target < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.07;
    info.near_object = tcp_to_obj <= 0.03;
    // cheap conditions first: the contact scan runs only when they hold
    info.grasp_success = obs[3] > 0 && p[2] - 0.02 > o0[2] && touching_both_pads(sim, obj_geom_);
    info.grasp_reward = og;
    info.in_place_reward = ip2;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* puck = obs + 4;
    const double* g = obs + 36;
    double aim[3] = {puck[0] - 0.005, puck[1], puck[2]};
    double xy = std::hypot(hand[0] - aim[0], hand[1] - aim[1]);
    double dz = std::fabs(hand[2] - aim[2]);
    // above the puck, down around it, wait for the fingers to close, straight up out of the
    // wall's zone, over it at a safe height, down to the goal's height, then to the goal
    bool wall_zone = hand[0] >= -0.15 && hand[0] <= 0.35 && hand[1] >= 0.60 && hand[1] <= 0.80;
    double to[3];
    if (xy > 0.015) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.1;
    } else if (dz > 0.04 && aim[2] < 0.03) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.03;
    } else if (obs[3] > 0.73) {
      to[0] = hand[0], to[1] = hand[1], to[2] = hand[2];
    } else if (wall_zone && hand[2] < 0.25) {
      to[0] = hand[0], to[1] = hand[1], to[2] = hand[2] + 1.0;
    } else if (wall_zone && hand[2] < 0.35) {
      to[0] = g[0], to[1] = g[1], to[2] = hand[2];
    } else if (std::fabs(hand[2] - g[2]) > 0.04) {
      to[0] = hand[0], to[1] = hand[1], to[2] = g[2];
    } else {
      to[0] = g[0], to[1] = g[1], to[2] = g[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 10.0 * (to[k] - hand[k]);
    bool near = std::hypot(hand[0] - puck[0], hand[1] - puck[1]) <= 0.015 &&
                std::fabs(hand[2] - puck[2]) <= 0.1;
    act[3] = near || puck[2] > 0.03 ? 0.9 : 0.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos = v[0:3]
  } ep_{};
  int obj_geom_ = -1, obj_joint_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_pick_place_wall_task() { return std::make_unique<PickPlaceWallTask>(); }

}  // namespace env
