// pick-out-of-hole-v2 (MT50 spec P3.6): lift a light puck out of a hole in a raised table top
// and carry it to a goal in the air.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// the mocap may go 5 cm below the table top (the hole's floor stops the fingers)
// clang-format off
const TaskSpec kPickOutOfHoleSpec = {
    "pick-out-of-hole", "pick_out_of_hole.xml", "sawyer_pick_out_of_hole.xml", {0, 0.6, 0.2},
    6, {0.0f, 0.75f, 0.02f, -0.1f, 0.5f, 0.15f}, {0.0f, 0.75f, 0.02f, 0.1f, 0.6f, 0.3f},
    0.15, {-0.1, 0.5, 0.15}, {0.1, 0.6, 0.3}, {-0.5, 0.40, -0.05}, {0.5, 1.0, 0.5}};
// clang-format on

class PickOutOfHoleTask : public Task {
 public:
  const TaskSpec& spec() const override { return kPickOutOfHoleSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_joint_ = sim.joint("objjoint");
  }

  void reset(Sim& sim, const double* vec) override {
    // the puck at its fixed start in the hole; the goal v[3:6]
    for (int k = 0; k < 3; ++k) ep_.obj_init[k] = vec[k], target_[k] = vec[3 + k];
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the body origin and its quaternion as MuJoCo stores it, (w, x, y, z)
    const double* p = sim.body_pos(obj_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    for (int k = 0; k < 4; ++k) quat[k] = sim.d->xquat[4 * obj_body_ + k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    const double* o0 = ep_.obj_init;
    double tcp[3];
    sim.tcp_center(tcp);
    double d = dist3(p, target_);
    double in_place = tolerance(d, 0, 0.02, dist3(o0, target_), Sigmoid::long_tail);
    // a funnel around the hole: away from it the tcp should stay above a log-shaped floor
    double rho = dist_xy(tcp, o0);
    double floor = rho <= 0.03 ? 0.0 : 0.015 * std::log(rho - 0.03) + 0.15;
    double above_floor = tcp[2] >= floor ? 1.0
                                         : tolerance(std::max(floor - tcp[2], 0.0), 0, 0.01, 0.02,
                                                     Sigmoid::long_tail);
    CagingParams cp{0.015, 0.02, 0.01, 0.03, true, false, 0.1};
    double og = gripper_caging(sim, act, p, o0, cp);
    double tcp_to_obj = dist3(p, tcp);

    // lifted in the fingers: a bonus toward the goal above the floor; 10 at the goal
    double r = hamacher(og, in_place);
    bool grasped = tcp_to_obj < 0.04 && p[2] - 0.02 > o0[2] && obs[3] >= 0.33;
    if (grasped) r += 1 + 5 * hamacher(in_place, above_floor);
    if (d < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = d <= 0.07;
    info.near_object = tcp_to_obj <= 0.03;
    info.grasp_success = grasped;
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = d;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* puck = obs + 4;
    const double* g = obs + 36;
    double aim[3] = {puck[0], puck[1], puck[2] + 0.02};
    double xy = std::hypot(hand[0] - aim[0], hand[1] - aim[1]);
    double dz = std::fabs(hand[2] - aim[2]);
    // above the puck, down into the hole (the fingertips reach its floor), wait there until the
    // fingers have closed on the puck, up to the goal's height, then to the goal. V2's policy
    // squeezes with 0.1 and lifts at once, so the hand bobs until the slow fingers close; ours
    // squeezes with 1 (the reward's C_e saturates at 0.1 either way) and waits
    bool in_hole = puck[2] < 0.03;
    double to[3];
    bool squeeze = !(xy > 0.02 || dz > 0.15);
    if (xy > 0.02) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.15;
    } else if (dz > 0.01 && in_hole && obs[3] > 0.5) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2];
      squeeze = false;
    } else if (in_hole && obs[3] > 0.5) {
      to[0] = hand[0], to[1] = hand[1], to[2] = hand[2];
    } else if (std::fabs(hand[2] - g[2]) > 0.04) {
      to[0] = hand[0], to[1] = hand[1], to[2] = g[2];
    } else {
      to[0] = g[0], to[1] = g[1], to[2] = g[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = squeeze ? 1.0 : 0.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos = v[0:3]
  } ep_{};
  int obj_body_ = -1, obj_joint_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_pick_out_of_hole_task() { return std::make_unique<PickOutOfHoleTask>(); }

}  // namespace env
