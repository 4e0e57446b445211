// hammer-v2 (MT50 spec P2.9): pick the hammer up by its handle and drive the nail 9 cm into the
// block with the hammer's head. The only part-2 task with a second observed object (the nail).
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kHammerSpec = {
    "hammer", "hammer.xml", "sawyer_hammer.xml", {0, 0.4, 0.2},
    3, {-0.1f, 0.4f, 0.0f}, {0.1f, 0.5f, 0.0f},
    0.0, {0.2399, 0.7399, 0.109}, {0.2401, 0.7401, 0.111}};
// clang-format on

// the nail block's fixed place (its XML position, so V2's missing mj_forward changes nothing)
constexpr double kBoxPos[3] = {0.24, 0.85, 0.0};
constexpr double kHalfHandle = 0.07;  // half of HAMMER_HANDLE_LENGTH (0.14)
// the head relative to the hammer origin, a fixed world offset whatever the hammer's turn
constexpr double kHeadOffset[3] = {0.16, 0.06, 0.0};
// the expert's hitting position, hard-coded (it does not read the goal)
constexpr double kHit[3] = {0.05, 0.71, 0.16};

class HammerTask : public Task {
 public:
  const TaskSpec& spec() const override { return kHammerSpec; }

  void bind(const Sim& sim) override {
    hammer_body_ = sim.body("hammerbody");
    hammer_joint_ = sim.m->body_jntadr[hammer_body_];
    box_body_ = sim.body("box");
    nail_body_ = sim.body("nail_link");
    nail_joint_ = sim.joint("NailSlideJoint");
    goal_site_ = sim.site("goal");
  }

  void reset(Sim& sim, const double* vec) override {
    // the block at its place; the target is its goal site
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * box_body_ + k] = kBoxPos[k];
    // the hammer at v, keeping the orientation it settled to during the hand hold. v.z = 0
    // puts its axis at table level, 2-4 cm inside the table: it pops up within 10-20 steps,
    // as in V2 (reproduced on purpose)
    for (int k = 0; k < 3; ++k) ep_.obj_init[k] = vec[k];
    sim.set_free_joint_pos(hammer_joint_, ep_.obj_init);
    sim.forward();
    for (int k = 0; k < 3; ++k) target_[k] = sim.site_pos(goal_site_)[k];
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the hammer's origin and body quaternion (w, x, y, z)
    body_obs(sim, hammer_body_, pos, quat);
  }

  void object2_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the nail's origin (0.24, 0.64 + q, 0.11) and body quaternion (1, 0, 0, 0)
    body_obs(sim, nail_body_, pos, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* h = obs;
    const double* p = obs + 4;
    const double head[3] = {p[0] + kHeadOffset[0], p[1] + kHeadOffset[1], p[2] + kHeadOffset[2]};
    // any grip point along the handle counts as centred in x
    double grip[3] = {p[0], p[1], p[2]};
    if (std::fabs(p[0] - h[0]) < kHalfHandle) grip[0] = h[0];
    // upright: 1 minus the quaternion's distance from identity / 0.4
    double dq = std::sqrt((obs[7] - 1) * (obs[7] - 1) + obs[8] * obs[8] + obs[9] * obs[9] +
                          obs[10] * obs[10]);
    double quat = std::max(1.0 - dq / 0.4, 0.0);
    CagingParams cp{0.015, 0.02, 0.01, 0.01, true, false};
    double grab = gripper_caging(sim, act, grip, ep_.obj_init, cp);
    // lifted (the 0.1 is on from the start: the head rests at z 0.028) and head at the target
    double in_place = 0.1 * (head[2] > 0.02 ? 1.0 : 0.0) +
                      0.9 * tolerance(dist3(target_, head), 0, 0.02, 0.2, Sigmoid::long_tail);

    StepInfo info;
    info.success = sim.joint_qpos(nail_joint_) > 0.09;
    info.reward = (2.0 * grab + 6.0 * in_place) * quat;
    if (info.success && info.reward > 5.0) info.reward = 10.0;
    info.near_object = quat;  // V2 reports the upright term under this key
    info.grasp_success = grab >= 0.5;
    info.grasp_reward = grab;
    info.in_place_reward = in_place;
    info.obj_to_target = 0;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double aim[3] = {obs[4] - 0.04, obs[5], obs[6] - 0.01};
    double xy = std::hypot(hand[0] - aim[0], hand[1] - aim[1]);
    double dz = std::fabs(hand[2] - aim[2]);
    double to[3];
    if (xy > 0.04) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.1;  // over the handle
    } else if ((dz > 0.05 || obs[3] > 0.6) && aim[2] < 0.03) {
      // down to it while it is still on the table, and stay down until the fingers have closed
      // on the handle (openness below 0.6; our lighter hand reverses faster than the genuine
      // arm and, lifting early, closed above the handle's middle and lost it)
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.03;
    } else if (std::hypot(hand[0] - kHit[0], hand[2] - kHit[2]) > 0.02) {
      to[0] = kHit[0], to[1] = hand[1], to[2] = kHit[2];  // lift and line up in x and z
    } else {
      to[0] = kHit[0], to[1] = kHit[1], to[2] = kHit[2];  // swing +y into the nail
    }
    for (int k = 0; k < 3; ++k) act[k] = 10.0 * (to[k] - hand[k]);
    act[3] = (xy > 0.04 || dz > 0.1) ? 0.0 : 0.8;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  static void body_obs(const Sim& sim, int body, double pos[3], double quat[4]) {
    const double* p = sim.body_pos(body);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    const double* q = sim.d->xquat + 4 * body;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  struct Episode {
    double obj_init[3];  // obj_init_pos = hammer_init_pos = v (z 0)
  } ep_{};
  int hammer_body_ = -1, hammer_joint_ = -1, box_body_ = -1, nail_body_ = -1;
  int nail_joint_ = -1, goal_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_hammer_task() { return std::make_unique<HammerTask>(); }

}  // namespace env
