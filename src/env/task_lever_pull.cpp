// lever-pull-v2 (MT50 spec P3.4): swing the lever's knob up until the arm stands vertical.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// hand_init_pos (0, 0.4, 0.2) as float32; the mocap may go 15 cm below the table top
// clang-format off
const TaskSpec kLeverPullSpec = {
    "lever-pull", "lever_pull.xml", "sawyer_lever_pull.xml", {0, 0.4000000060, 0.2000000030},
    3, {-0.1f, 0.7f, 0.0f}, {0.1f, 0.8f, 0.0f},
    0.0, {-0.5, 0.40, -0.15}, {0.5, 1.0, 0.5}, {-0.5, 0.40, -0.15}, {0.5, 1.0, 0.5}};
// clang-format on

constexpr double kPi = 3.14159265358979323846;
constexpr double kLeverRadius = 0.2;

class LeverPullTask : public Task {
 public:
  const TaskSpec& spec() const override { return kLeverPullSpec; }

  void bind(const Sim& sim) override {
    lever_body_ = sim.body("lever");
    axis_ = sim.joint("LeverAxis");
    knob_site_ = sim.site("leverStart");
    obj_geom_ = sim.geom("objGeom");
  }

  void reset(Sim& sim, const double* vec) override {
    // the lever to L; no forward as in V2, so the first observation shows the lever where the
    // held state had it (V2: the previous layout; ours: the layout of the held hand reset)
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * lever_body_ + k] = vec[k];
    const double knob[3] = {0.12, -kLeverRadius, 0.25};
    const double top[3] = {0.12, 0.0, 0.25 + kLeverRadius};
    for (int k = 0; k < 3; ++k) {
      ep_.lever_init[k] = vec[k] + knob[k];
      target_[k] = vec[k] + top[k];
    }
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* s = sim.site_pos(knob_site_);
    pos[0] = s[0], pos[1] = s[1], pos[2] = s[2];
    sim.geom_quat_xyzw(obj_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    const double* h = obs;  // the hand body, not the tcp (V2)
    const double* p = obs + 4;
    // the hand's offset from the knob, x and z weighted 4x; the margin uses init_tcp (as V2)
    const double off[3] = {0, 0.055, 0.07}, w[3] = {4, 1, 4};
    double s[3], s0[3];
    for (int k = 0; k < 3; ++k) {
      s[k] = w[k] * (h[k] + off[k] - p[k]);
      s0[k] = w[k] * (sim.init_tcp[k] + off[k] - ep_.lever_init[k]);
    }
    double ready = tolerance(norm3(s), 0, 0.02, norm3(s0), Sigmoid::long_tail);
    // the task's lever angle is -q; up is pi/2
    double lever_error = std::fabs(-sim.joint_qpos(axis_) - kPi / 2);
    double engagement = tolerance(lever_error, 0, kPi / 48, kPi / 2 - kPi / 12, Sigmoid::long_tail);
    double in_place =
        tolerance(dist3(p, target_), 0, 0.04, dist3(ep_.lever_init, target_), Sigmoid::long_tail);

    StepInfo info;
    // no success override (V2): 10 only with the hand at the raised knob
    info.reward = 10.0 * hamacher(ready, in_place);
    info.success = lever_error <= kPi / 24;
    info.near_object = norm3(s) < 0.03;
    info.grasp_success = ready > 0.9;
    info.grasp_reward = ready;
    info.in_place_reward = engagement;
    info.obj_to_target = norm3(s);
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* knob = obs + 4;
    double aim[3] = {knob[0], knob[1] - 0.055, knob[2]};
    // under the knob's near side, up to it, then up and away from the robot (following the
    // knob as it rises)
    double to[3] = {aim[0], aim[1], aim[2] - 0.1};
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) <= 0.02) {
      if (std::fabs(hand[2] - aim[2]) > 0.02) {
        to[2] = aim[2];
      } else {
        to[1] = aim[1] + 0.08, to[2] = aim[2] + 0.02;
      }
    }
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = 1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double lever_init[3];  // _lever_pos_init: the knob at q = 0
  } ep_{};
  int lever_body_ = -1, axis_ = -1, knob_site_ = -1, obj_geom_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_lever_pull_task() { return std::make_unique<LeverPullTask>(); }

}  // namespace env
