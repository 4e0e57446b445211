// The handle family of MT50 part 3 on the shared handle press (models/objects/handle_press.xml):
// handle-press-v2 (P3.1: press the grip down 7.7 cm), handle-pull-v2 (P3.3: lift it from its
// lowest point) and handle-pull-side-v2 (P3.2: the same on the sideways press).
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

const TaskSpec kHandlePressSpec = {
    "handle-press", "handle_press.xml", "sawyer_handle_press.xml",
    {0, 0.6, 0.2}, 3, {-0.1f, 0.8f, -0.001f}, {0.1f, 0.9f, 0.001f},
    0.0, {-0.1, 0.55, 0.04}, {0.1, 0.70, 0.08}};

const TaskSpec kHandlePullSpec = {
    "handle-pull", "handle_press.xml", "sawyer_handle_press.xml",
    {0, 0.6, 0.2}, 3, {-0.1f, 0.8f, -0.001f}, {0.1f, 0.9f, 0.001f},
    0.0, {-0.1, 0.55, 0.04}, {0.1, 0.70, 0.18}};

// goal_space is the hand bounds here
const TaskSpec kHandlePullSideSpec = {
    "handle-pull-side", "handle_press_side.xml", "sawyer_handle_press_sideways.xml",
    {0, 0.6, 0.2}, 3, {-0.35f, 0.65f, 0.0f}, {-0.25f, 0.75f, 0.0f},
    0.0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};

// the handle slide is unnamed in the genuine scene: the handle body's joint
int handle_slide(const Sim& sim) { return sim.m->body_jntadr[sim.body("handle_link")]; }

// the press body to B (a layout edit that mj_resetData keeps), the slide to q, then forward
void place_press(Sim& sim, int box_body, int slide, const double* vec, double q) {
  for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * box_body + k] = vec[k];
  sim.set_joint_qpos(slide, q);
  sim.forward();
}

//---- handle-press (P3.1) ----

class HandlePressTask : public Task {
 public:
  const TaskSpec& spec() const override { return kHandlePressSpec; }

  void bind(const Sim& sim) override {
    box_body_ = sim.body("box");
    slide_ = handle_slide(sim);
    handle_site_ = sim.site("handleStart");
    press_site_ = sim.site("goalPress");
  }

  void reset(Sim& sim, const double* vec) override {
    // the press at B, the handle 1 mm down; the target is goalPress. The base's hand hold ran
    // with the press still at the previous layout, as in V2 (spec P3.0.1)
    place_press(sim, box_body_, slide_, vec, -0.001);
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
    const double radius = 0.02;
    double dz = std::fabs(k[2] - target_[2]);
    double tcp_to_obj = dist3(k, tcp);
    double in_place_margin = std::fabs(std::fabs(ep_.handle_init[2] - target_[2]) - radius);
    double in_place = tolerance(dz, 0, radius, in_place_margin, Sigmoid::long_tail);
    double reach_margin = std::fabs(dist3(ep_.handle_init, sim.init_tcp) - radius);
    double reach = tolerance(tcp_to_obj, 0, radius, reach_margin, Sigmoid::long_tail);

    StepInfo info;
    info.success = dz <= radius;
    info.reward = info.success ? 10.0 : 10.0 * hamacher(reach, in_place);
    info.near_object = tcp_to_obj <= 0.05;
    info.grasp_success = 1;
    info.grasp_reward = reach;
    info.in_place_reward = in_place;
    info.obj_to_target = dz;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* h = obs + 4;
    // above a point 2 cm in front of the grip top, then straight down with the fingers open:
    // the left finger lands on the arm and drags it down (the mocap floor stops the hand)
    double aim[3] = {h[0], h[1] - 0.02, h[2]};
    double to[3] = {aim[0], aim[1], aim[2] + 0.2};
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) <= 0.02) to[2] = aim[2] - 0.5;
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = -1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double handle_init[3];  // _handle_init_pos: handleStart after the reset
  } ep_{};
  int box_body_ = -1, slide_ = -1, handle_site_ = -1, press_site_ = -1;
};

//---- handle-pull (P3.3) ----

class HandlePullTask : public Task {
 public:
  const TaskSpec& spec() const override { return kHandlePullSpec; }

  void bind(const Sim& sim) override {
    box_body_ = sim.body("box");
    slide_ = handle_slide(sim);
    handle_site_ = sim.site("handleRight");
    pull_site_ = sim.site("goalPull");
  }

  void reset(Sim& sim, const double* vec) override {
    // obj_init_pos is the box position B and stays so (V2 never replaces it by the handle point;
    // the reward margins use it on purpose); the handle starts at its lowest point
    for (int k = 0; k < 3; ++k) ep_.obj_init[k] = vec[k];
    place_press(sim, box_body_, slide_, vec, -0.1);
    for (int k = 0; k < 3; ++k) target_[k] = sim.site_pos(pull_site_)[k];
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the right end of the grip; no quaternion (zeros)
    const double* s = sim.site_pos(handle_site_);
    pos[0] = s[0], pos[1] = s[1], pos[2] = s[2];
    for (int k = 0; k < 4; ++k) quat[k] = 0;
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double dz = std::fabs(target_[2] - p[2]);
    double tcp_to_obj = dist3(p, tcp);
    double in_place = tolerance(dz, 0, 0.05, std::fabs(target_[2] - ep_.obj_init[2]),
                                Sigmoid::long_tail);
    CagingParams cp{0.022, 0.05, 0.01, 0.01, true, false};
    double og = gripper_caging(sim, act, p, ep_.obj_init, cp);

    // combined reward, a bonus while holding the handle up, 10 at the goal height
    double r = hamacher(og, in_place);
    if (tcp_to_obj < 0.035 && obs[3] > 0 && p[2] - 0.01 > ep_.obj_init[2]) r += 1 + 5 * in_place;
    if (dz < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = dz <= 0.05;
    info.near_object = tcp_to_obj <= 0.05;
    info.grasp_success = obs[3] > 0 && p[2] - 0.03 > ep_.obj_init[2];
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = dz;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* h = obs + 4;
    // V2's waypoints, its quirk kept: 4 cm in front of the grip's right end; there, if the
    // height is off, V2 returns the scalar aim.z as the target, so every coordinate is driven
    // toward aim.z (the hand backs off in y and the first branch takes over again); else up
    double aim[3] = {h[0], h[1] - 0.04, h[2]};
    double to[3] = {aim[0], aim[1], aim[2]};
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) <= 0.02) {
      if (std::fabs(hand[2] - aim[2]) > 0.02) {
        to[0] = to[1] = to[2] = aim[2];
      } else {
        to[2] = aim[2] + 0.1;
      }
    }
    act[3] = 1.0;
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos = B
  } ep_{};
  int box_body_ = -1, slide_ = -1, handle_site_ = -1, pull_site_ = -1;
};

//---- handle-pull-side (P3.2) ----

class HandlePullSideTask : public Task {
 public:
  const TaskSpec& spec() const override { return kHandlePullSideSpec; }

  void bind(const Sim& sim) override {
    box_body_ = sim.body("box");
    slide_ = handle_slide(sim);
    center_site_ = sim.site("handleCenter");
    pull_site_ = sim.site("goalPull");
  }

  void reset(Sim& sim, const double* vec) override {
    // the press at B with the handle fully down; target goalPull, obj_init the arm's middle
    place_press(sim, box_body_, slide_, vec, -0.1);
    for (int k = 0; k < 3; ++k) {
      target_[k] = sim.site_pos(pull_site_)[k];
      ep_.obj_init[k] = sim.site_pos(center_site_)[k];
    }
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the middle of the arm; no quaternion (zeros)
    const double* s = sim.site_pos(center_site_);
    pos[0] = s[0], pos[1] = s[1], pos[2] = s[2];
    for (int k = 0; k < 4; ++k) quat[k] = 0;
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(p, tcp);
    double in_place = tolerance(obj_to_target, 0, 0.05, dist3(ep_.obj_init, target_),
                                Sigmoid::long_tail);
    CagingParams cp{0.032, 0.06, 0.01, 0.01, true, false};
    double og = gripper_caging(sim, act, p, ep_.obj_init, cp);

    // combined reward, a bonus while lifting; "10" needs the handle above its limit (the 4.6 cm
    // x offset of handleCenter from goalPull, as V2)
    double r = hamacher(og, in_place);
    if (tcp_to_obj < 0.035 && obs[3] > 0 && p[2] - 0.01 > ep_.obj_init[2]) r += 1 + 5 * in_place;
    if (obj_to_target < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.08;
    info.near_object = tcp_to_obj <= 0.05;
    info.grasp_success = obs[3] > 0 && p[2] - 0.03 > ep_.obj_init[2];
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* h = obs + 4;
    // above the arm's middle, down to its height, close the fingers across it, then lift it at
    // 2 mm a step once they hold it (V2's policy lifts at full speed and lets go whenever the
    // hand runs 3 cm ahead of the handle; the slide's damping of 30 makes a fast lift slip)
    const double grasp_z = h[2];
    double xy = std::hypot(hand[0] - h[0], hand[1] - h[1]);
    double dz = std::fabs(hand[2] - grasp_z);
    bool held = xy <= 0.04 && dz <= 0.03 && obs[3] < 0.75;
    double to[3] = {h[0], h[1], h[2] + 0.1};
    if (held) {
      to[2] = hand[2] + 0.008;
    } else if (xy <= 0.04) {
      to[2] = grasp_z;
    }
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = held ? 1.0 : (xy > 0.04 || dz > 0.01) ? 0.0 : 1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos: handleCenter after the reset
  } ep_{};
  int box_body_ = -1, slide_ = -1, center_site_ = -1, pull_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_handle_press_task() { return std::make_unique<HandlePressTask>(); }
std::unique_ptr<Task> make_handle_pull_task() { return std::make_unique<HandlePullTask>(); }
std::unique_ptr<Task> make_handle_pull_side_task() {
  return std::make_unique<HandlePullSideTask>();
}

}  // namespace env
