// dial-turn-v2 (MT50 spec P2.1): turn the dial's knob by 78.5 degrees or more (either way) by
// pushing the +x face of its grip bar with the closed fingers. The observed point is a virtual
// rim point that turns with the knob, at table height.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kDialTurnSpec = {
    "dial-turn", "dial.xml", "sawyer_dial.xml", {0, 0.6, 0.2},
    3, {-0.1f, 0.7f, 0.0f}, {0.1f, 0.8f, 0.0f},
    0.0, {-0.1, 0.73, 0.0299}, {0.1, 0.83, 0.0301}};
// clang-format on

constexpr double kTargetRadius = 0.07;
constexpr double kRimRadius = 0.05;
// the push point relative to the rim point
constexpr double kPush[3] = {0.05, 0.02, 0.09};

class DialTurnTask : public Task {
 public:
  const TaskSpec& spec() const override { return kDialTurnSpec; }

  void bind(const Sim& sim) override {
    dial_body_ = sim.body("dial");
    knob_joint_ = sim.joint("knob_Joint_1");
    goal_site_ = sim.site("goal");
  }

  void reset(Sim& sim, const double* vec) override {
    // V2 reads dial_push_position before the new layout reaches the simulation: it is the push
    // point of the PREVIOUS layout's dial at angle 0 (the scene's dial position on a fresh
    // instance). The model's body_pos still holds that layout here, so we reproduce the quirk
    // on purpose from it; it enters both reward margins (P2.1 Quirks)
    const double* prev = sim.m->body_pos + 3 * dial_body_;
    for (int k = 0; k < 3; ++k) ep_.push_init[k] = prev[k] + kPush[k];
    ep_.push_init[1] -= kRimRadius;
    // the dial at D, the target 3 cm behind and above the rim point's start
    const double off[3] = {0.0, 0.03, 0.03};
    for (int k = 0; k < 3; ++k) {
      sim.m->body_pos[3 * dial_body_ + k] = vec[k];
      target_[k] = vec[k] + off[k];
      sim.m->site_pos[3 * goal_site_ + k] = target_[k];
    }
    // (V2's first observation is stale too; we forward, the base's v3 convention)
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the rim point D + 0.05 (sin q, -cos q, 0); the dial body quaternion (w, x, y, z)
    const double* o = sim.body_pos(dial_body_);
    double q = sim.joint_qpos(knob_joint_);
    pos[0] = o[0] + kRimRadius * std::sin(q);
    pos[1] = o[1] - kRimRadius * std::cos(q);
    pos[2] = o[2];
    const double* bq = sim.d->xquat + 4 * dial_body_;
    for (int k = 0; k < 4; ++k) quat[k] = bq[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    const double push[3] = {p[0] + kPush[0], p[1] + kPush[1], p[2] + kPush[2]};
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_push = dist3(push, tcp);
    // margins from the (stale) initial push point
    double in_place_margin = std::fabs(dist3(ep_.push_init, target_) - kTargetRadius);
    double in_place =
        tolerance(obj_to_target, 0, kTargetRadius, in_place_margin, Sigmoid::long_tail);
    double reach_margin = std::fabs(dist3(ep_.push_init, sim.init_tcp) - 0.005);
    double reach = tolerance(tcp_to_push, 0, 0.005, reach_margin, Sigmoid::gaussian);
    // no reach reward without a closing effort
    reach = hamacher(reach, std::min(std::max(0.0, act[3]), 1.0));

    StepInfo info;
    info.reward = 10.0 * hamacher(reach, in_place);  // no success override in V2
    info.success = obj_to_target <= kTargetRadius;
    info.near_object = tcp_to_push <= 0.01;
    info.grasp_success = 1;
    info.grasp_reward = reach;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double q[3] = {obs[4] + kPush[0], obs[5] + kPush[1], obs[6] + kPush[2]};
    double to[3] = {q[0], q[1], q[2]};
    if (std::hypot(hand[0] - q[0], hand[1] - q[1]) > 0.02) {
      to[2] = 0.2;  // over the push point at a safe height
    } else if (std::fabs(hand[2] - q[2]) > 0.02) {
      // down to it
    } else {
      // push the grip bar toward -x: the knob turns clockwise and the push point follows
      to[0] = q[0] - 0.05, to[1] = q[1] + 0.005;
    }
    for (int k = 0; k < 3; ++k) act[k] = 10.0 * (to[k] - hand[k]);
    act[3] = 1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double push_init[3];  // dial_push_position (of the previous layout, as V2)
  } ep_{};
  int dial_body_ = -1, knob_joint_ = -1, goal_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_dial_turn_task() { return std::make_unique<DialTurnTask>(); }

}  // namespace env
