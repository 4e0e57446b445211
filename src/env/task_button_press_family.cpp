// The four button-box tasks: MT10's button-press-topdown (spec §2.7: press the button down from
// above with the closed fingers) and MT50's button-press-topdown-wall (the topdown box behind a
// low wall), button-press and button-press-wall (the unturned box, the button pushed along +y;
// MT50 spec P1.5-P1.7). Success needs a 7.3 cm press on a 6 cm joint range: all four are solved
// only through MuJoCo's soft joint limit (spec §7), which our scenes keep at MuJoCo's default
// softness, as in Meta-World V2.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// the observed point sits this far from the button body origin along the press axis
constexpr double kCapOffset = 0.193;
// button-press-wall's expert: the smallest hand y at which the closed fingers clear the wall
constexpr double kBeyondWallY = 0.632;

// clang-format off
const TaskSpec kTopdownSpec = {
    "button-press-topdown", "button_press_topdown.xml", "sawyer_button_press_topdown.xml",
    {0, 0.4, 0.2}, 3, {-0.1f, 0.8f, 0.115f, 0, 0, 0}, {0.1f, 0.9f, 0.115f, 0, 0, 0},
    0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};
// clang-format on
// hand_init_pos of the three MT50 tasks is float32 (0, 0.4, 0.2) in V2 (spec P1.0.1)
// clang-format off
const TaskSpec kTopdownWallSpec = {
    "button-press-topdown-wall", "button_press_topdown_wall.xml",
    "sawyer_button_press_topdown_wall.xml", {0, 0.4f, 0.2f}, 3,
    {-0.1f, 0.8f, 0.115f, 0, 0, 0}, {0.1f, 0.9f, 0.115f, 0, 0, 0},
    0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};
// clang-format on
// clang-format off
const TaskSpec kPressSpec = {
    "button-press", "button_press.xml", "sawyer_button_press.xml", {0, 0.4f, 0.2f}, 3,
    {-0.1f, 0.85f, 0.115f, 0, 0, 0}, {0.1f, 0.9f, 0.115f, 0, 0, 0},
    0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};
// clang-format on
// clang-format off
const TaskSpec kPressWallSpec = {
    "button-press-wall", "button_press_wall.xml", "sawyer_button_press_wall.xml",
    {0, 0.4f, 0.2f}, 3, {-0.05f, 0.85f, 0.1149f, 0, 0, 0}, {0.05f, 0.9f, 0.1151f, 0, 0, 0},
    0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};
// clang-format on

// what the four share: the box and button names, the observed point, the episode state
class ButtonBoxTask : public Task {
 public:
  void bind(const Sim& sim) override {
    box_body_ = sim.body("box");
    button_body_ = sim.body("button");
    button_joint_ = sim.joint("btnbox_joint");
    hole_site_ = sim.site("hole");
    start_site_ = sim.site("buttonStart");
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // button origin + 0.193 along the outward axis (up for topdown, -y for the unturned box);
    // the body quaternion as MuJoCo stores it (w, x, y, z)
    const double* b = sim.body_pos(button_body_);
    pos[0] = b[0], pos[1] = b[1], pos[2] = b[2];
    pos[axis_] += axis_sign_ * kCapOffset;
    const double* q = sim.d->xquat + 4 * button_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 protected:
  // world axis of the press (2: z for topdown, 1: y) and the sign of "outward" along it
  ButtonBoxTask(int axis, double axis_sign) : axis_(axis), axis_sign_(axis_sign) {}

  // the box to B (a layout edit that mj_resetData keeps); obj_init_pos = B
  void move_box(Sim& sim, const double* vec) {
    for (int k = 0; k < 3; ++k) {
      sim.m->body_pos[3 * box_body_ + k] = vec[k];
      ep_.obj_init[k] = vec[k];
    }
  }

  // box at B, then target = hole site and the initial hole-to-start gap along the axis
  void place_fresh(Sim& sim, const double* vec) {
    move_box(sim, vec);
    // the task's own one-joint helper puts the button out and calls mj_forward (fresh reads)
    sim.set_joint_qpos(button_joint_, 0);
    sim.forward();
    read_target(sim);
  }

  void read_target(const Sim& sim) {
    const double* hole = sim.site_pos(hole_site_);
    for (int k = 0; k < 3; ++k) target_[k] = hole[k];
    ep_.obj_to_target_init = std::fabs(hole[axis_] - sim.site_pos(start_site_)[axis_]);
  }

  struct Episode {
    double obj_init[3];         // obj_init_pos: the box position B
    double obj_to_target_init;  // |hole - buttonStart| along the press axis (0.0935)
  } ep_{};
  int axis_;
  double axis_sign_;
  int box_body_ = -1, button_body_ = -1, button_joint_ = -1, hole_site_ = -1, start_site_ = -1;
};

// the topdown box (its press axis z) and the reward of button-press-topdown (MT10 spec §2.7),
// which its wall variant reuses
class TopdownBoxTask : public ButtonBoxTask {
 public:
  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    // near: margin from the current point to init_tcp; pressed: margin the initial gap
    ButtonReading b = read_button(sim, obs, target_, 2, 0.01, ep_.obj_to_target_init);
    double reward = 5 * hamacher(1 - obs[3], b.near);
    if (b.tcp_to_obj <= 0.03) reward += 5 * b.pressed;
    return button_info(b, reward, 0.02, obs);
  }

 protected:
  TopdownBoxTask() : ButtonBoxTask(2, +1) {}
};

//---- button-press-topdown (MT10 spec §2.7) ----

class ButtonPressTopdownTask : public TopdownBoxTask {
 public:
  const TaskSpec& spec() const override { return kTopdownSpec; }

  void reset(Sim& sim, const double* vec) override {
    // box at the task vector; forward first so the sites are read in the new layout (V2 reads
    // them stale, which made the first target z 0.22 instead of 0.215, spec §1.5)
    move_box(sim, vec);
    sim.forward();
    read_target(sim);
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* button = obs + 4;
    // above the button first, then straight onto it: the point sinks with the button and the
    // fingertips sit 4.5 cm below the hand, so the hand keeps pressing into the soft limit
    double to[3] = {button[0], button[1], button[2]};
    if (std::hypot(hand[0] - button[0], hand[1] - button[1]) > 0.04) to[2] += 0.1;
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    act[3] = 1;  // closed fingers press
  }
};

//---- button-press-topdown-wall (P1.5) ----

class ButtonPressTopdownWallTask : public TopdownBoxTask {
 public:
  const TaskSpec& spec() const override { return kTopdownWallSpec; }

  void reset(Sim& sim, const double* vec) override {
    // V2 quirk kept on purpose (spec P1.5): the box moves to B with no mj_forward, so the target
    // (the hole site) and the first observation come from the previous layout B' (the scene's
    // (0, 0.85, 0.12) on a fresh env: target z 0.22, later 0.215, x/y the last episode's). The
    // model still holds B' here; forward once in it (our reset may start from a cached hold
    // whose positions are the first layout's), read, then move the box and leave d stale.
    sim.forward();
    read_target(sim);
    move_box(sim, vec);
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    // aim 6 cm in front of the button axis: the open +y finger comes down on the cap's near
    // half and keeps pressing as the aim sinks with the button
    double b[3] = {obs[4], obs[5] - 0.06, obs[6]};
    double to[3] = {b[0], b[1], b[2]};
    if (std::hypot(hand[0] - b[0], hand[1] - b[1]) > 0.04) to[2] += 0.1;
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    act[3] = -1;  // open
  }
};

// the unturned box (the button pushed along +y, the observed point on its -y side), placed fresh
class FrontBoxTask : public ButtonBoxTask {
 public:
  void reset(Sim& sim, const double* vec) override { place_fresh(sim, vec); }

 protected:
  FrontBoxTask() : ButtonBoxTask(1, -1) {}
};

//---- button-press (P1.6) ----

class ButtonPressTask : public FrontBoxTask {
 public:
  const TaskSpec& spec() const override { return kPressSpec; }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    ButtonReading b = read_button(sim, obs, target_, 1, 0.05, ep_.obj_to_target_init);
    return button_info(b, button_push_reward(b, obs), 0.02, obs);
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    // the hand 7 cm below the button centre: the gripper base and the +y finger meet the cap
    double b[3] = {obs[4], obs[5], obs[6] - 0.07};
    // numpy isclose(atol 0.02, rtol 1e-5) in x and z
    bool aligned = std::fabs(hand[0] - b[0]) <= 0.02 + 1e-5 * std::fabs(b[0]) &&
                   std::fabs(hand[2] - b[2]) <= 0.02 + 1e-5 * std::fabs(b[2]);
    // line up in x and z while backing off in y, then push; the aim recedes with the button
    double to[3] = {b[0], aligned ? b[1] + 0.02 : hand[1] - 0.1, b[2]};
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    act[3] = 0;
  }
};

//---- button-press-wall (P1.7) ----

class ButtonPressWallTask : public FrontBoxTask {
 public:
  const TaskSpec& spec() const override { return kPressWallSpec; }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    ButtonReading b = read_button(sim, obs, target_, 1, 0.01, ep_.obj_to_target_init);
    // far: a closed gripper is favoured; near: an open one (the reward jumps at 7 cm)
    double reward = b.tcp_to_obj > 0.07 ? 2 * hamacher((1 - obs[3]) / 2, b.near)
                                        : 2 + 2 * (1 + obs[3]) + 4 * b.pressed * b.pressed;
    return button_info(b, reward, 0.03, obs);
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    double b[3] = {obs[4], obs[5], obs[6] + 0.04};
    // line up in x up high, go over the wall, come down in front of the button, push
    double to[3];
    bool approach = true;
    if (std::fabs(hand[0] - b[0]) > 0.02) {
      to[0] = b[0], to[1] = hand[1], to[2] = 0.3;
    } else if (b[1] - hand[1] > 0.09) {
      to[0] = b[0], to[1] = b[1], to[2] = 0.3;
    } else if (std::fabs(hand[2] - b[2]) > 0.02) {
      // Meta-World's policy comes down at b.y - 0.05, which for B.y near 0.85 is over the
      // wall (y 0.59-0.61): the closed fingers land on its top (3 of 50 episodes, spec P1.7).
      // Come down beyond the wall instead; the closed fingers still clear the cap there
      to[0] = b[0], to[1] = std::max(b[1] - 0.05, kBeyondWallY), to[2] = b[2];
    } else {
      to[0] = b[0], to[1] = b[1] - 0.02, to[2] = b[2];
      approach = false;
    }
    for (int k = 0; k < 3; ++k) act[k] = 15 * (to[k] - hand[k]);
    act[3] = approach ? 1 : -1;
  }
};

}  // namespace

std::unique_ptr<Task> make_button_press_topdown_task() {
  return std::make_unique<ButtonPressTopdownTask>();
}
std::unique_ptr<Task> make_button_press_topdown_wall_task() {
  return std::make_unique<ButtonPressTopdownWallTask>();
}
std::unique_ptr<Task> make_button_press_task() { return std::make_unique<ButtonPressTask>(); }
std::unique_ptr<Task> make_button_press_wall_task() {
  return std::make_unique<ButtonPressWallTask>();
}

}  // namespace env
