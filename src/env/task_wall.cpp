// reach-wall-v2 and push-wall-v2 (MT50 spec P4.7, P4.6): the MT10 reach and push with a short
// wall (x -0.02..0.22, y 0.74..0.76, z 0..0.12) between the start and the goal.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kReachWallSpec = {
    "reach-wall", "reach_wall.xml", "sawyer_reach_wall_v2.xml", {0, 0.6, 0.2},
    6, {-0.05f, 0.6f, 0.015f, -0.05f, 0.85f, 0.05f}, {0.05f, 0.65f, 0.015f, 0.05f, 0.9f, 0.3f},
    0.15, {-0.05, 0.85, 0.05}, {0.05, 0.9, 0.3}};
// clang-format on

// clang-format off
const TaskSpec kPushWallSpec = {
    "push-wall", "push_wall.xml", "sawyer_push_wall_v2.xml", {0, 0.6, 0.2},
    6, {-0.05f, 0.6f, 0.015f, -0.05f, 0.85f, 0.01f}, {0.05f, 0.65f, 0.015f, 0.05f, 0.9f, 0.02f},
    0.15, {-0.05, 0.85, 0.01}, {0.05, 0.9, 0.02}};
// clang-format on

class ReachWallTask : public Task {
 public:
  const TaskSpec& spec() const override { return kReachWallSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_geom_ = sim.geom("objGeom");
    obj_joint_ = sim.joint("objjoint");
  }

  void reset(Sim& sim, const double* vec) override {
    // the puck at v[0:3] (z 0.015 is its resting height; unused by the reward), goal v[3:6]
    sim.set_free_joint_pos(obj_joint_, vec);
    for (int k = 0; k < 3; ++k) target_[k] = vec[3 + k];
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the puck's body position, the objGeom orientation (x, y, z, w)
    const double* p = sim.body_pos(obj_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(obj_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act, (void)obs;
    // R = 10 tol(|tcp - g|; [0, 0.05], |hand_init_pos - g|, long_tail)
    double tcp[3];
    sim.tcp_center(tcp);
    double d = dist3(tcp, target_);
    double in_place = tolerance(d, 0, 0.05, dist3(sim.hand_init, target_), Sigmoid::long_tail);
    StepInfo info;
    info.reward = 10 * in_place;
    info.success = d <= 0.05;
    info.in_place_reward = in_place;
    info.obj_to_target = d;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* goal = obs + 36;
    // in front of the wall and low: climb steeply while closing in; then straight to the goal
    bool before_wall =
        hand[0] >= -0.1 && hand[0] <= 0.3 && hand[1] >= 0.6 && hand[1] <= 0.8 && hand[2] < 0.25;
    double to[3] = {goal[0], goal[1], goal[2] + (before_wall ? 1.0 : 0.0)};
    for (int k = 0; k < 3; ++k) act[k] = 5 * (to[k] - hand[k]);
    act[3] = 0;
  }

  EpisodeState episode_state() override { return {nullptr, 0}; }

 private:
  int obj_body_ = -1, obj_geom_ = -1, obj_joint_ = -1;
};

class PushWallTask : public Task {
 public:
  const TaskSpec& spec() const override { return kPushWallSpec; }

  void bind(const Sim& sim) override {
    obj_geom_ = sim.geom("objGeom");
    obj_joint_ = sim.joint("objjoint");
  }

  void reset(Sim& sim, const double* vec) override {
    // the puck keeps its resting height z0; the goal lies at that height too (v2, v5 unused)
    double z0 = sim.geom_pos(obj_geom_)[2];
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1], ep_.obj_init[2] = z0;
    target_[0] = vec[3], target_[1] = vec[4], target_[2] = z0;
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the objGeom position and orientation (x, y, z, w)
    const double* p = sim.geom_pos(obj_geom_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(obj_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(p, tcp);
    // part1: toward the midpoint past the wall's end (its z follows the puck), x weighted 3x
    const double mid[3] = {-0.05, 0.77, p[2]};
    double dm = std::sqrt(9 * (p[0] - mid[0]) * (p[0] - mid[0]) +
                          (p[1] - mid[1]) * (p[1] - mid[1]) + (p[2] - mid[2]) * (p[2] - mid[2]));
    const double* o0 = ep_.obj_init;
    double dm0 =
        std::sqrt(9 * (o0[0] - mid[0]) * (o0[0] - mid[0]) + (o0[1] - mid[1]) * (o0[1] - mid[1]) +
                  (o0[2] - mid[2]) * (o0[2] - mid[2]));
    double part1 = tolerance(dm, 0, 0.05, dm0, Sigmoid::long_tail);
    double part2 = tolerance(obj_to_target, 0, 0.05, dist3(o0, target_), Sigmoid::long_tail);
    CagingParams cp{0.015, 0.05, 0.01, 0.005, true, false};
    double og = gripper_caging(sim, act, p, o0, cp);

    // shaped reward; once the puck is held: toward the midpoint, then (past the wall) the goal
    double r = 2 * og;
    if (tcp_to_obj < 0.02 && obs[3] > 0) {
      r = 2 * og + 1 + 4 * part1;
      if (p[1] > 0.75) r = 2 * og + 5 + 3 * part2;
    }
    if (obj_to_target < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.07;
    info.near_object = tcp_to_obj <= 0.03;
    // cheap conditions first: the contact scan runs only when they hold
    info.grasp_success = obs[3] > 0 && p[2] - 0.02 > o0[2] && touching_both_pads(sim, obj_geom_);
    info.grasp_reward = og;
    info.in_place_reward = part2;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* puck = obs + 4;
    const double* goal = obs + 36;
    double aim[3] = {puck[0] - 0.005, puck[1], puck[2]};
    double xy = std::hypot(hand[0] - aim[0], hand[1] - aim[1]);
    double dz = std::fabs(hand[2] - aim[2]);
    // above the puck, down around it, then carry it: out to x -0.1 while in front of the wall,
    // +y past its end, then to the goal
    double to[3];
    if (xy > 0.02) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.2;
    } else if (dz > 0.04) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.03;
    } else if (aim[0] >= -0.1 && aim[0] <= 0.3 && aim[1] >= 0.65 && aim[1] <= 0.75) {
      to[0] = hand[0] - 1, to[1] = hand[1], to[2] = hand[2];
    } else if (((aim[0] > -0.15 && aim[0] < 0.05) || (aim[0] > 0.15 && aim[0] < 0.35)) &&
               aim[1] >= 0.695 && aim[1] <= 0.755) {
      to[0] = hand[0], to[1] = hand[1] + 1, to[2] = hand[2];
    } else {
      to[0] = goal[0], to[1] = goal[1], to[2] = goal[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 10 * (to[k] - hand[k]);
    act[3] = (xy > 0.02 || std::fabs(hand[2] - puck[2]) > 0.1) ? 0.0 : 0.6;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos
  } ep_{};
  int obj_geom_ = -1, obj_joint_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_reach_wall_task() { return std::make_unique<ReachWallTask>(); }
std::unique_ptr<Task> make_push_wall_task() { return std::make_unique<PushWallTask>(); }

}  // namespace env
