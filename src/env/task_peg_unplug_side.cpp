// peg-unplug-side-v2 (MT50 spec P4.2): grip the plug held in its wall socket and pull it out
// along +x, 11 cm to the target.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kPegUnplugSideSpec = {
    "peg-unplug-side", "peg_unplug_side.xml", "sawyer_peg_unplug_side.xml", {0, 0.6, 0.2},
    3, {-0.25f, 0.6f, -0.001f}, {-0.15f, 0.8f, 0.001f},
    0, {-0.056, 0.6, 0.130}, {0.044, 0.8, 0.132}};
// clang-format on

// the gripper effort the caging reward asks for (C_e, MT50 spec P4.0.2)
constexpr double kDesiredEffort = 0.8;
// the expert's hand heights: where it grips the plug's body (V2's policy's), and the height it
// comes over the plug at (the open fingers clear the plug's knob, top z ~0.171)
constexpr double kGraspHeight = 0.15;
constexpr double kHoverHeight = 0.25;

class PegUnplugSideTask : public Task {
 public:
  const TaskSpec& spec() const override { return kPegUnplugSideSpec; }

  void bind(const Sim& sim) override {
    plug_body_ = sim.body("plug1");
    plug_joint_ = sim.m->body_jntadr[plug_body_];
    if (plug_joint_ < 0) util::fail("%s: body plug1 has no joint", sim.scene.c_str());
    wall_body_ = sim.body("box");
    peg_end_ = sim.site("pegEnd");
  }

  void reset(Sim& sim, const double* vec) override {
    // the wall to B; the plug into its socket at B + (0.044, 0, 0.131), upright and at rest
    // (V2 zeroes only the linear velocity and keeps a spin the plug may have picked up in the
    // hand reset; we zero all of it, the clean variant the spec recommends)
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * wall_body_ + k] = vec[k];
    const double plug[3] = {vec[0] + 0.044, vec[1], vec[2] + 0.131};
    sim.set_free_joint_pos(plug_joint_, plug);
    double* q = sim.d->qpos + sim.m->jnt_qposadr[plug_joint_] + 3;
    q[0] = 1, q[1] = 0, q[2] = 0, q[3] = 0;
    sim.forward();
    const double* e = sim.site_pos(peg_end_);
    for (int k = 0; k < 3; ++k) ep_.obj_init[k] = e[k];
    // the target 15 cm beyond the plug's position, 11 cm beyond the pegEnd
    target_[0] = plug[0] + 0.15, target_[1] = plug[1], target_[2] = plug[2];
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the pegEnd site and the plug's body quaternion (w, x, y, z)
    const double* p = sim.site_pos(peg_end_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    const double* q = sim.d->xquat + 4 * plug_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    const double* o0 = ep_.obj_init;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(tcp, p);
    // C_e: the base caging reward with the closing effort measured against 0.8
    const double act_e[4] = {act[0], act[1], act[2],
                             std::min(std::max(0.0, act[3]), kDesiredEffort) / kDesiredEffort};
    CagingParams cp{0.025, 0.05, 0.01, 0.005, true, false};
    double og = gripper_caging(sim, act_e, p, o0, cp);
    double in_place = tolerance(obj_to_target, 0, 0.05, dist3(o0, target_), Sigmoid::long_tail);
    // held: the gripper still at least half open and the plug moved 1.5 cm out
    bool grasped = obs[3] > 0.5 && p[0] - o0[0] > 0.015;
    double r = 2 * og;
    if (grasped && tcp_to_obj < 0.035) r = 1 + 2 * og + 5 * in_place;
    if (obj_to_target <= 0.05) r = 10;
    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.07;
    info.near_object = tcp_to_obj <= 0.03;
    info.grasp_success = grasped;
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  // our expert (not V2's policy, which closes its fingers while still coming down, squeezes at
  // 0.1 and creeps out at 2.5 mm a step, and so runs out of its 150 steps in about one episode
  // of ten): over the plug's body with the fingers open, down to hand height 0.15, close firmly
  // and, once the fingers have met the body, pull along +x until the pegEnd is at the target
  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double aim[3] = {obs[4] - 0.02, obs[5], obs[6] + 0.035};
    double xy = std::hypot(hand[0] - aim[0], hand[1] - aim[1]);
    bool down = std::fabs(hand[2] - kGraspHeight) <= 0.01;
    double to[3] = {aim[0], aim[1], kGraspHeight};
    double grip = -1.0;
    if (xy > (down ? 0.04 : 0.02)) {
      to[2] = kHoverHeight;  // over the aim point first (a wider window once down)
    } else if (down) {
      grip = 0.5;
      // pull once the fingers have closed on the plug's body (openness 1 is fully open)
      if (obs[3] < 0.95) {
        double dx = std::min(0.01, std::max(-0.01, obs[36] - obs[4]));  // 2.5 mm a step
        to[0] = hand[0] + dx, to[1] = hand[1];
      }
    }
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    act[3] = grip;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos: the pegEnd at reset
  } ep_{};
  int plug_body_ = -1, plug_joint_ = -1, wall_body_ = -1, peg_end_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_peg_unplug_side_task() { return std::make_unique<PegUnplugSideTask>(); }

}  // namespace env
