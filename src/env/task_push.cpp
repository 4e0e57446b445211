// push-v2 (spec §2.2): push the puck across the table to a goal on the table.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kPushSpec = {
    "push", "push.xml", "sawyer_push_v2.xml", {0, 0.6, 0.2},
    6, {-0.1f, 0.6f, 0.02f, -0.1f, 0.8f, 0.01f}, {0.1f, 0.7f, 0.02f, 0.1f, 0.9f, 0.02f},
    0.15, {-0.1, 0.8, 0.01}, {0.1, 0.9, 0.02}};
// clang-format on

class PushTask : public Task {
 public:
  const TaskSpec& spec() const override { return kPushSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_geom_ = sim.geom("objGeom");
    obj_joint_ = sim.joint("objjoint");
  }

  void reset(Sim& sim, const double* vec) override {
    // the puck keeps its resting height z0; the goal lies at that height too (v2, v5 unused)
    double z0 = sim.body_pos(obj_body_)[2];
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1], ep_.obj_init[2] = z0;
    target_[0] = vec[3], target_[1] = vec[4], target_[2] = z0;
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* p = sim.body_pos(obj_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(obj_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(p, tcp);
    double in_place =
        tolerance(obj_to_target, 0, 0.05, dist3(ep_.obj_init, target_), Sigmoid::long_tail);
    CagingParams cp{0.015, 0.05, 0.01, 0.005, true, false};
    double og = gripper_caging(sim, act, p, ep_.obj_init, cp);

    // shaped reward; the bonus once the puck is between the fingers; 10 at the goal
    double r = 2 * og;
    if (tcp_to_obj < 0.02 && obs[3] > 0) r = r + 1 + r + 5 * in_place;
    if (obj_to_target < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.05;
    info.near_object = tcp_to_obj <= 0.03;
    // cheap conditions first: the contact scan runs only when they hold
    info.grasp_success =
        obs[3] > 0 && p[2] - 0.02 > ep_.obj_init[2] && touching_both_pads(sim, obj_geom_);
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    double aim[3] = {obs[4] - 0.005, obs[5], obs[6]};
    double xy = std::hypot(hand[0] - aim[0], hand[1] - aim[1]);
    double dz = std::fabs(hand[2] - aim[2]);
    // above the puck, then down beside it, then carry it to the goal at table height; once
    // down at the puck, a puck that slips up to 4 cm in the grasp is still carried
    double xy_tol = dz < 0.04 ? 0.04 : 0.02;
    double to[3];
    if (xy > xy_tol) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.2;
    } else if (dz > 0.04) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.03;
    } else {
      to[0] = obs[36], to[1] = obs[37], to[2] = obs[38];
    }
    for (int k = 0; k < 3; ++k) act[k] = 10 * (to[k] - hand[k]);
    act[3] = (xy > xy_tol || std::fabs(hand[2] - obs[6]) > 0.10) ? 0.0 : 0.6;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos
  } ep_{};
  int obj_body_ = -1, obj_geom_ = -1, obj_joint_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_push_task() { return std::make_unique<PushTask>(); }

}  // namespace env
