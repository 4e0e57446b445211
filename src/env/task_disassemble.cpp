// disassemble-v2 (MT50 spec P2.2): grip the wrench by its handle and lift its ring off the peg,
// until the handle is 15 cm above the ring's start.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// V2's x bounds are reversed (low 0.1 > high 0.0): the draw low + (high - low) u then gives
// x in (0, 0.1], reproduced as written. The second half only feeds the rejection test
// clang-format off
const TaskSpec kDisassembleSpec = {
    "disassemble", "assembly_peg.xml", "sawyer_assembly_peg.xml", {0, 0.4, 0.2},
    6, {0.1f, 0.6f, 0.025f, -0.1f, 0.6f, 0.1699f}, {0.0f, 0.75f, 0.02501f, 0.1f, 0.75f, 0.1701f},
    0.1, {-0.1, 0.6, 0.1749}, {0.1, 0.75, 0.1751}};
// clang-format on

constexpr double kHalfHandle = 0.01;  // half of WRENCH_HANDLE_LENGTH (0.02)
// the wrench at rest: turned +90 deg about z, (w, x, y, z) as V2 compares it (no sign handling)
constexpr double kRestQuat[4] = {0.707, 0, 0, 0.707};

class DisassembleTask : public Task {
 public:
  const TaskSpec& spec() const override { return kDisassembleSpec; }

  void bind(const Sim& sim) override {
    wrench_body_ = sim.body("RoundNut");
    wrench_joint_ = sim.m->body_jntadr[wrench_body_];
    ring_site_ = sim.site("RoundNut");
    handle_site_ = sim.site("RoundNut-8");
    peg_body_ = sim.body("peg");
  }

  void reset(Sim& sim, const double* vec) override {
    // the ring centre at o (obj_init_pos), the target 15 cm above it, the peg through the ring
    for (int k = 0; k < 3; ++k) {
      ep_.obj_init[k] = vec[k];
      target_[k] = vec[k];
      sim.m->body_pos[3 * peg_body_ + k] = vec[k];
    }
    target_[2] += 0.15;
    sim.m->body_pos[3 * peg_body_ + 2] += 0.03;
    // the wrench keeps the orientation it has after the hand hold; placed 6 mm above its rest
    // height, it drops onto the table (as V2)
    sim.set_free_joint_pos(wrench_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the handle's centre; the wrench body quaternion (w, x, y, z)
    const double* s = sim.site_pos(handle_site_);
    pos[0] = s[0], pos[1] = s[1], pos[2] = s[2];
    const double* q = sim.d->xquat + 4 * wrench_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* h = obs;
    const double* w = obs + 4;
    const double* c = sim.site_pos(ring_site_);
    // a grip anywhere near the handle's middle counts as centred in x
    double grip[3] = {w[0], w[1], w[2]};
    if (std::fabs(w[0] - h[0]) < kHalfHandle) grip[0] = h[0];
    double dq = 0;
    for (int k = 0; k < 4; ++k) dq += (obs[7 + k] - kRestQuat[k]) * (obs[7 + k] - kRestQuat[k]);
    double quat = std::max(1.0 - std::sqrt(dq) / 0.4, 0.0);
    // o0 is the initial ring centre, 13 cm from the handle (as V2)
    CagingParams cp{0.015, 0.02, 0.01, 0.01, true, false};
    double grab = gripper_caging(sim, act, grip, ep_.obj_init, cp);
    // lifted off the table, and the ring centre toward o + (0, 0, 0.25)
    const double ring_goal[3] = {target_[0], target_[1], target_[2] + 0.1};
    double in_place = 0.1 * (c[2] > 0.02 ? 1.0 : 0.0) +
                      0.9 * tolerance(dist3(ring_goal, c), 0, 0.02, 0.2, Sigmoid::long_tail);

    StepInfo info;
    info.success = obs[6] > target_[2];
    info.reward = info.success ? 10.0 : (2.0 * grab + 6.0 * in_place) * quat;
    info.near_object = quat;  // V2 reports the upright term under this key
    info.grasp_success = grab >= 0.5;
    info.grasp_reward = grab;
    info.in_place_reward = in_place;
    info.obj_to_target = 0;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    // the spec's waypoints (over the handle, down to it, then up), except that the lift starts
    // once the fingers have closed on the handle (openness below 0.6) instead of when the hand
    // is within 3 cm of it in height: with the handle held 4 cm below the hand that test sits
    // near its switching value, and the spec's policy chatters between descending and lifting
    // (Meta-World's own succeeds in 0.56 of the episodes within 150 steps, P2.0.4)
    const double* hand = obs;
    const double aim[3] = {obs[4] - 0.02, obs[5], obs[6] + 0.01};
    double xy = std::hypot(hand[0] - aim[0], hand[1] - aim[1]);
    double dz = std::fabs(hand[2] - aim[2]);
    double to[3] = {aim[0], aim[1], aim[2]};
    if (xy > 0.02) {
      to[2] = aim[2] + 0.1;  // over the handle
    } else if (obs[3] > 0.6) {
      // down to it (the fingers close from 7 cm above it)
    } else {
      to[0] = hand[0], to[1] = hand[1], to[2] = hand[2] + 0.1;  // held: straight up
    }
    for (int k = 0; k < 3; ++k) act[k] = 10.0 * (to[k] - hand[k]);
    act[3] = (xy > 0.02 || dz > 0.07) ? 0.0 : 0.8;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos: the ring centre's start o
  } ep_{};
  int wrench_body_ = -1, wrench_joint_ = -1, ring_site_ = -1, handle_site_ = -1, peg_body_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_disassemble_task() { return std::make_unique<DisassembleTask>(); }

}  // namespace env
