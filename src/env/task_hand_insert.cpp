// hand-insert-v2 (MT50 spec P2.6): carry a small block across the table (top at z 0.05) and
// down into its square hole. The goal lies 2 cm below the hole's floor.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

TaskSpec hand_insert_spec() {
  TaskSpec s = {"hand-insert",
                "hand_insert.xml",
                "sawyer_table_with_hole.xml",
                {0, 0.6, 0.2},
                6,
                {-0.1f, 0.6f, 0.05f, -0.04f, 0.8f, -0.0201f},
                {0.1f, 0.7f, 0.05f, 0.04f, 0.88f, -0.0199f},
                0.15,
                {-0.04, 0.8, -0.0201},
                {0.04, 0.88, -0.0199}};
  s.mocap_low[2] = -0.15;  // the hand may go down into the hole
  return s;
}
const TaskSpec kHandInsertSpec = hand_insert_spec();

constexpr double kTargetRadius = 0.05;
// the block's initial z: V2 keeps the z of the previous obj_init_pos, always init_config's 0.05,
// which puts the block's centre on the table top, 2 cm inside it: the contact pushes it up to
// its rest height within about 10 steps (reproduced on purpose)
constexpr double kInitZ = 0.05;

class HandInsertTask : public Task {
 public:
  const TaskSpec& spec() const override { return kHandInsertSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_joint_ = sim.joint("objjoint");
    obj_geom_ = sim.geom("objGeom");
    goal_site_ = sim.site("goal");
  }

  void reset(Sim& sim, const double* vec) override {
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1], ep_.obj_init[2] = kInitZ;
    for (int k = 0; k < 3; ++k) {
      target_[k] = vec[3 + k];
      sim.m->site_pos[3 * goal_site_ + k] = target_[k];
    }
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the block's origin and body quaternion (w, x, y, z)
    const double* p = sim.body_pos(obj_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    const double* q = sim.d->xquat + 4 * obj_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(p, tcp);
    double in_place = tolerance(obj_to_target, 0, kTargetRadius, dist3(ep_.obj_init, target_),
                                Sigmoid::long_tail);
    CagingParams cp{0.015, 0.05, 0.01, 0.005, true, false};
    double og = gripper_caging(sim, act, p, ep_.obj_init, cp);

    StepInfo info;
    info.reward = hamacher(og, in_place);
    if (tcp_to_obj < 0.02 && obs[3] > 0) info.reward += 1.0 + 7.0 * in_place;
    if (obj_to_target < kTargetRadius) info.reward = 10.0;
    info.success = obj_to_target <= kTargetRadius;
    info.near_object = tcp_to_obj <= 0.03;
    info.grasp_success =
        touching_both_pads(sim, obj_geom_) && obs[3] > 0 && p[2] - 0.02 > ep_.obj_init[2];
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* block = obs + 4;
    const double* goal = obs + 36;
    double xy_block = std::hypot(hand[0] - block[0], hand[1] - block[1]);
    double dz = std::fabs(hand[2] - block[2]);
    double to[3] = {goal[0], goal[1], goal[2]};
    if (xy_block > 0.02) {
      to[0] = block[0], to[1] = block[1], to[2] = block[2] + 0.1;  // over the block
    } else if (dz > 0.05) {
      to[0] = block[0], to[1] = block[1], to[2] = block[2] + 0.03;  // down around it
    } else if (std::hypot(hand[0] - goal[0], hand[1] - goal[1]) > 0.04) {
      to[2] = hand[2];  // carry it level to over the hole
    }                   // else down into the hole, to the goal itself
    for (int k = 0; k < 3; ++k) act[k] = 10.0 * (to[k] - hand[k]);
    act[3] = (xy_block > 0.02 || dz > 0.1) ? 0.0 : 0.65;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos (z 0.05)
  } ep_{};
  int obj_body_ = -1, obj_joint_ = -1, obj_geom_ = -1, goal_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_hand_insert_task() { return std::make_unique<HandInsertTask>(); }

}  // namespace env
