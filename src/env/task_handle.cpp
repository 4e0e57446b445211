// The handle family of MT50 part 3 on the shared handle press (models/objects/handle_press.xml):
// handle-press-v2 (P3.1: press the grip down 7.7 cm), handle-pull-v2 (P3.3: lift it from its
// lowest point) and handle-pull-side-v2 (P3.2: the same on the sideways press).
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kHandlePressSpec = {
    "handle-press", "handle_press.xml", "sawyer_handle_press.xml",
    {0, 0.6, 0.2}, 3, {-0.1f, 0.8f, -0.001f}, {0.1f, 0.9f, 0.001f},
    0.0, {-0.1, 0.55, 0.04}, {0.1, 0.70, 0.08}};
// clang-format on

// clang-format off
const TaskSpec kHandlePullSpec = {
    "handle-pull", "handle_press.xml", "sawyer_handle_press.xml",
    {0, 0.6, 0.2}, 3, {-0.1f, 0.8f, -0.001f}, {0.1f, 0.9f, 0.001f},
    0.0, {-0.1, 0.55, 0.04}, {0.1, 0.70, 0.18}};
// clang-format on

// goal_space is the hand bounds here
// clang-format off
const TaskSpec kHandlePullSideSpec = {
    "handle-pull-side", "handle_press_side.xml", "sawyer_handle_press_sideways.xml",
    {0, 0.6, 0.2}, 3, {-0.35f, 0.65f, 0.0f}, {-0.25f, 0.75f, 0.0f},
    0.0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};
// clang-format on

// the handle slide is unnamed in the genuine scene: the handle body's joint
int handle_slide(const Sim& sim) { return sim.m->body_jntadr[sim.body("handle_link")]; }

// what the three share: the press body and the handle's slide, an observed site (its position, no
// quaternion), a target site, and one point of episode state
class HandleTask : public Task {
 public:
  void bind(const Sim& sim) override {
    box_body_ = sim.body("box");
    slide_ = handle_slide(sim);
    point_site_ = sim.site(point_site_name_);
    goal_site_ = sim.site(goal_site_name_);
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* s = sim.site_pos(point_site_);
    pos[0] = s[0], pos[1] = s[1], pos[2] = s[2];
    for (int k = 0; k < 4; ++k) quat[k] = 0;
  }

  EpisodeState episode_state() override { return {init_, 3}; }

 protected:
  HandleTask(const char* point_site, const char* goal_site)
      : point_site_name_(point_site), goal_site_name_(goal_site) {}

  // the press body to B (a layout edit that mj_resetData keeps), the slide to q, then forward;
  // the target is the goal site
  void place_press(Sim& sim, const double* vec, double q) {
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * box_body_ + k] = vec[k];
    sim.set_joint_qpos(slide_, q);
    sim.forward();
    for (int k = 0; k < 3; ++k) target_[k] = sim.site_pos(goal_site_)[k];
  }

  // the pull tasks' V2 reward: the caging of the observed point p and its in-place tolerance
  // combined, a bonus while the closed fingers hold p lifted, 10 within 5 cm of the goal
  StepInfo pull_info(const Sim& sim, const double act[4], const double obs[39],
                     double obj_to_target, double in_place_margin, const CagingParams& cp,
                     double success_radius) const {
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double tcp_to_obj = dist3(p, tcp);
    double in_place = tolerance(obj_to_target, 0, 0.05, in_place_margin, Sigmoid::long_tail);
    double og = gripper_caging(sim, act, p, init_, cp);

    double r = hamacher(og, in_place);
    if (tcp_to_obj < 0.035 && obs[3] > 0 && p[2] - 0.01 > init_[2]) r += 1 + 5 * in_place;
    if (obj_to_target < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= success_radius;
    info.near_object = tcp_to_obj <= 0.05;
    info.grasp_success = obs[3] > 0 && p[2] - 0.03 > init_[2];
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  // the episode's point: handle-press's _handle_init_pos, the pull tasks' obj_init_pos
  double init_[3] = {0, 0, 0};
  int box_body_ = -1, slide_ = -1, point_site_ = -1, goal_site_ = -1;

 private:
  const char* point_site_name_;
  const char* goal_site_name_;
};

//---- handle-press (P3.1) ----

class HandlePressTask : public HandleTask {
 public:
  // the top of the grip, observed; the target goalPress
  HandlePressTask() : HandleTask("handleStart", "goalPress") {}
  const TaskSpec& spec() const override { return kHandlePressSpec; }

  void reset(Sim& sim, const double* vec) override {
    // the press at B, the handle 1 mm down; the target is goalPress. The base's hand hold ran
    // with the press still at the previous layout, as in V2 (spec P3.0.1)
    place_press(sim, vec, -0.001);
    for (int k = 0; k < 3; ++k) init_[k] = sim.site_pos(point_site_)[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act, (void)obs;
    const double* k = sim.site_pos(point_site_);
    double tcp[3];
    sim.tcp_center(tcp);
    const double radius = 0.02;
    double dz = std::fabs(k[2] - target_[2]);
    double tcp_to_obj = dist3(k, tcp);
    double in_place_margin = std::fabs(std::fabs(init_[2] - target_[2]) - radius);
    double in_place = tolerance(dz, 0, radius, in_place_margin, Sigmoid::long_tail);
    double reach_margin = std::fabs(dist3(init_, sim.init_tcp) - radius);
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
};

//---- handle-pull (P3.3) ----

class HandlePullTask : public HandleTask {
 public:
  // the right end of the grip, observed; the target goalPull
  HandlePullTask() : HandleTask("handleRight", "goalPull") {}
  const TaskSpec& spec() const override { return kHandlePullSpec; }

  void reset(Sim& sim, const double* vec) override {
    // obj_init_pos is the box position B and stays so (V2 never replaces it by the handle point;
    // the reward margins use it on purpose); the handle starts at its lowest point
    for (int k = 0; k < 3; ++k) init_[k] = vec[k];
    place_press(sim, vec, -0.1);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    // the height to the goal counts
    const double* p = obs + 4;
    CagingParams cp{0.022, 0.05, 0.01, 0.01, true, false};
    return pull_info(sim, act, obs, std::fabs(target_[2] - p[2]), std::fabs(target_[2] - init_[2]),
                     cp, 0.05);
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
};

//---- handle-pull-side (P3.2) ----

// the expert descends onto the arm once its hand is this close to the arm's middle in XY
constexpr double kDescendXY = 0.012;

class HandlePullSideTask : public HandleTask {
 public:
  // the middle of the arm, observed; the target goalPull
  HandlePullSideTask() : HandleTask("handleCenter", "goalPull") {}
  const TaskSpec& spec() const override { return kHandlePullSideSpec; }

  void reset(Sim& sim, const double* vec) override {
    // the press at B with the handle fully down; target goalPull, obj_init the arm's middle
    place_press(sim, vec, -0.1);
    for (int k = 0; k < 3; ++k) init_[k] = sim.site_pos(point_site_)[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    // the distance to the goal counts; "10" needs the handle above its limit (the 4.6 cm x
    // offset of handleCenter from goalPull, as V2), success within 8 cm
    const double* p = obs + 4;
    CagingParams cp{0.032, 0.06, 0.01, 0.01, true, false};
    return pull_info(sim, act, obs, dist3(p, target_), dist3(init_, target_), cp, 0.08);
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
    // down only once centred over the arm within kDescendXY: an earlier descent, still 1-2 cm
    // off in y, lands a finger on the arm, presses it below its limit and grasps its edge
    if (held) {
      to[2] = hand[2] + 0.008;
    } else if (xy <= kDescendXY) {
      to[2] = grasp_z;
    }
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    // fingers wide open until the grasp (at 0, half closed, the genuine fingers read as
    // "held" on the arm's top edge and the lift stalls there)
    act[3] = held ? 1.0 : (xy > 0.04 || dz > 0.01) ? -1.0 : 1.0;
  }
};

}  // namespace

std::unique_ptr<Task> make_handle_press_task() { return std::make_unique<HandlePressTask>(); }
std::unique_ptr<Task> make_handle_pull_task() { return std::make_unique<HandlePullTask>(); }
std::unique_ptr<Task> make_handle_pull_side_task() {
  return std::make_unique<HandlePullSideTask>();
}

}  // namespace env
