// handle-press-side-v2 (MT50 spec P2.10): press the handle of the sideways press (its grip
// pointing +x) down by 7.7 cm or more from above with the closed fingers.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kHandlePressSideSpec = {
    "handle-press-side", "handle_press_side.xml", "sawyer_handle_press_sideways.xml",
    {0, 0.6, 0.2}, 3, {-0.35f, 0.65f, -0.001f}, {-0.25f, 0.75f, 0.001f},
    0.0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};
// clang-format on

constexpr double kTargetRadius = 0.02;

class HandlePressSideTask : public Task {
 public:
  const TaskSpec& spec() const override { return kHandlePressSideSpec; }

  void bind(const Sim& sim) override {
    box_body_ = sim.body("box");
    // the slide is unnamed in the genuine scene: the handle body's joint
    int link = sim.body("handle_link");
    slide_joint_ = sim.m->body_jntadr[link];
    handle_site_ = sim.site("handleStart");
    press_site_ = sim.site("goalPress");
  }

  void reset(Sim& sim, const double* vec) override {
    // the press at B, the handle 1 mm down; the target is the pressed grip top
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * box_body_ + k] = vec[k];
    sim.set_joint_qpos(slide_joint_, -0.001);
    sim.forward();
    for (int k = 0; k < 3; ++k) {
      target_[k] = sim.site_pos(press_site_)[k];
      ep_.handle_init[k] = sim.site_pos(handle_site_)[k];
    }
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the top of the grip; no quaternion (zeros)
    const double* s = sim.site_pos(handle_site_);
    pos[0] = s[0], pos[1] = s[1], pos[2] = s[2];
    for (int k = 0; k < 4; ++k) quat[k] = 0;
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act, (void)obs;
    const double* k = sim.site_pos(handle_site_);
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = std::fabs(k[2] - target_[2]);
    double tcp_to_obj = dist3(k, tcp);
    double in_place_margin = std::fabs(std::fabs(ep_.handle_init[2] - target_[2]) - kTargetRadius);
    double in_place =
        tolerance(obj_to_target, 0, kTargetRadius, in_place_margin, Sigmoid::long_tail);
    double reach_margin = std::fabs(dist3(ep_.handle_init, sim.init_tcp) - kTargetRadius);
    double reach = tolerance(tcp_to_obj, 0, kTargetRadius, reach_margin, Sigmoid::long_tail);

    StepInfo info;
    info.success = obj_to_target <= kTargetRadius;
    info.reward = info.success ? 10.0 : 10.0 * hamacher(reach, in_place);
    info.near_object = tcp_to_obj <= 0.05;
    info.grasp_success = 1;
    info.grasp_reward = reach;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* h = obs + 4;
    double to[3] = {h[0], h[1], h[2] + 0.2};  // above the grip first
    // then straight down onto it (the mocap floor stops the hand)
    if (std::hypot(hand[0] - h[0], hand[1] - h[1]) <= 0.02) to[2] = h[2] - 0.5;
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = 1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double handle_init[3];  // _handle_init_pos: handleStart after the reset
  } ep_{};
  int box_body_ = -1, slide_joint_ = -1, handle_site_ = -1, press_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_handle_press_side_task() {
  return std::make_unique<HandlePressSideTask>();
}

}  // namespace env
