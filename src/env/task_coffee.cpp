// The three coffee-machine tasks (MT50 spec P1.8-P1.10) on one scene (coffee.xml):
// coffee-button (push the machine's button in), coffee-pull (drag the mug from under the spout
// toward the robot) and coffee-push (push the mug under the spout).
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kCoffeeButtonSpec = {
    "coffee-button", "coffee.xml", "sawyer_coffee.xml", {0, 0.4, 0.2}, 3,
    {-0.1f, 0.8f, -0.001f, 0, 0, 0}, {0.1f, 0.9f, 0.001f, 0, 0, 0},
    0, {-0.101, 0.61, 0.298}, {0.101, 0.71, 0.302}};
// clang-format on
// clang-format off
const TaskSpec kCoffeePullSpec = {
    "coffee-pull", "coffee.xml", "sawyer_coffee.xml", {0, 0.4, 0.2}, 6,
    {-0.05f, 0.7f, -0.001f, -0.1f, 0.55f, -0.001f}, {0.05f, 0.75f, 0.001f, 0.1f, 0.65f, 0.001f},
    0.15, {-0.1, 0.55, -0.001}, {0.1, 0.65, 0.001}};
// clang-format on
// clang-format off
const TaskSpec kCoffeePushSpec = {
    "coffee-push", "coffee.xml", "sawyer_coffee.xml", {0, 0.4, 0.2}, 6,
    {-0.1f, 0.55f, -0.001f, -0.05f, 0.7f, -0.001f}, {0.1f, 0.65f, 0.001f, 0.05f, 0.75f, 0.001f},
    0.15, {-0.05, 0.7, -0.001}, {0.05, 0.75, 0.001}};
// clang-format on

// the mug spot under the spout, in the machine frame (site coffee_goal)
constexpr double kSpoutY = -0.22;

// names all three read: the machine body and the mug's free joint
class CoffeeTask : public Task {
 public:
  void bind(const Sim& sim) override {
    machine_body_ = sim.body("coffee_machine");
    mug_body_ = sim.body("obj");
    mug_joint_ = sim.m->body_jntadr[mug_body_];
    if (mug_joint_ < 0 || sim.m->jnt_type[mug_joint_] != mjJNT_FREE)
      util::fail("model file %s: body 'obj' has no free joint", sim.scene.c_str());
    mug_geom_ = sim.geom("mug");
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

  // V2's mug starts 10 cm up at (0, 0.6) and falls during the hand hold, which leaves it yawed
  // and rocking (spec P1.8, P1.9); our scene keeps that start, so that the mug's state after the
  // hold is the genuine one. Our free hand starts at (0, 0.6, 0.2) (gripper.xml), its open
  // fingers around the falling mug, and on its way to hand_init one finger would knock the mug
  // over; so it starts the hold at hand_init, 20 cm clear of the mug. A hand without a free
  // joint of its own (the genuine arm's) stays where its scene puts it.
  void before_hold(Sim& sim) override {
    const int j = sim.m->body_jntadr[sim.ids.hand];
    if (j < 0 || sim.m->jnt_type[j] != mjJNT_FREE) return;
    double* q = sim.d->qpos + sim.m->jnt_qposadr[j];
    for (int k = 0; k < 3; ++k) q[k] = sim.hand_init[k];
  }

 protected:
  // V2's set-object helper: the mug's position only. Meta-World zeroes qvel[9:15] there, which
  // in this layout are arm dofs, not the mug's (spec P1.8); we do not copy that write, and like
  // V2 leave the mug's own velocity and orientation as its fall during the hand reset left them
  void place_mug(Sim& sim, const double pos[3]) {
    double* q = sim.d->qpos + sim.m->jnt_qposadr[mug_joint_];
    for (int k = 0; k < 3; ++k) q[k] = pos[k];
  }

  void move_machine(Sim& sim, const double pos[3]) {
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * machine_body_ + k] = pos[k];
  }

  struct Episode {
    double obj_init[3];  // obj_init_pos
  } ep_{};
  int machine_body_ = -1, mug_body_ = -1, mug_joint_ = -1, mug_geom_ = -1;
};

//---- coffee-button (P1.8) ----

class CoffeeButtonTask : public CoffeeTask {
 public:
  const TaskSpec& spec() const override { return kCoffeeButtonSpec; }

  void bind(const Sim& sim) override {
    CoffeeTask::bind(sim);
    start_site_ = sim.site("buttonStart");
  }

  void reset(Sim& sim, const double* vec) override {
    // machine at M, the mug under its spout, then forward; the target is the button face
    // pushed in by max_dist 0.03
    for (int k = 0; k < 3; ++k) ep_.obj_init[k] = vec[k];
    move_machine(sim, vec);
    double mug[3] = {vec[0], vec[1] + kSpoutY, vec[2]};
    place_mug(sim, mug);
    sim.forward();
    const double* face = sim.site_pos(start_site_);
    target_[0] = face[0], target_[1] = face[1] + 0.03, target_[2] = face[2];
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* b = sim.site_pos(start_site_);
    pos[0] = b[0], pos[1] = b[1], pos[2] = b[2];
    quat[0] = 1, quat[1] = 0, quat[2] = 0, quat[3] = 0;  // a constant in V2
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    // button-press's reward, the press's margin max_dist 0.03
    ButtonReading b = read_button(sim, obs, target_, 1, 0.05, 0.03);
    return button_info(b, button_push_reward(b, obs), 0.02, obs);
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    // the hand 7 cm below the button centre: the gripper base and the +y finger meet it; line
    // up in x and z, then push 20 cm past the face
    double b[3] = {obs[4], obs[5], obs[6] - 0.07};
    double to[3] = {b[0], hand[1], b[2]};
    if (std::hypot(hand[0] - b[0], hand[2] - b[2]) <= 0.02) to[1] = b[1] + 0.2;
    for (int k = 0; k < 3; ++k) act[k] = 10 * (to[k] - hand[k]);
    act[3] = -1;
  }

 private:
  int start_site_ = -1;
};

//---- coffee-pull and coffee-push (P1.9, P1.10): the same reward and success ----

class CoffeeMugTask : public CoffeeTask {
 public:
  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the mug's bottom centre; the orientation of its `mug` geom as (x, y, z, w)
    const double* p = sim.body_pos(mug_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(mug_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    // x and y count double in the in-place distance (success uses the plain one)
    auto scaled = [](const double* a, const double* b) {
      double dx = 2 * (a[0] - b[0]), dy = 2 * (a[1] - b[1]), dz = a[2] - b[2];
      return std::sqrt(dx * dx + dy * dy + dz * dz);
    };
    double d = scaled(p, target_);
    double in_place = tolerance(d, 0, 0.05, scaled(ep_.obj_init, target_), Sigmoid::long_tail);
    CagingParams cp{0.02, 0.05, 0.04, 0.05, false, true, 0.7};
    double og = gripper_caging(sim, act, p, ep_.obj_init, cp);
    double tcp_to_obj = dist3(p, tcp);
    double obj_to_target = dist3(p, target_);

    double r = hamacher(og, in_place);
    if (tcp_to_obj < 0.04 && obs[3] > 0) r += 1 + 5 * in_place;
    if (d < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.07;
    info.near_object = tcp_to_obj <= 0.03;
    // V2 ands obs[3] > 0 with the contact method's name (never called), which is always true
    info.grasp_success = obs[3] > 0;
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

 protected:
  // the mug at v[0:3] (forward), then the machine at `machine` after that forward (V2 moves it
  // unobserved; physics sees it from the next step); the target is v[3:6]
  void place(Sim& sim, const double* vec, const double machine[3]) {
    for (int k = 0; k < 3; ++k) ep_.obj_init[k] = vec[k];
    place_mug(sim, vec);
    sim.forward();
    move_machine(sim, machine);
    for (int k = 0; k < 3; ++k) target_[k] = vec[3 + k];
  }
};

class CoffeePullTask : public CoffeeMugTask {
 public:
  const TaskSpec& spec() const override { return kCoffeePullSpec; }

  void reset(Sim& sim, const double* vec) override {
    // the mug starts under the spout
    double machine[3] = {vec[0], vec[1] - kSpoutY, vec[2]};
    place(sim, vec, machine);
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    // aim 2.5 mm to the +x side of the mug's axis (Meta-World's policy: 5 mm to -x). With our
    // box fingers the -x aim left the mug pushed out +x by the closing fingers and lost on a
    // long drag toward -x (4 of 50 episodes on ours, 0 on the genuine scene); the aim is
    // measured to work from 0 to +5 mm (50 of 50 on both scenes)
    double m[3] = {obs[4] + 0.0025, obs[5], obs[6] + 0.05};
    // above the mug, down into it (the mocap floor stops the hand), then drag it to the goal
    double to[3] = {m[0], m[1], m[2]};
    if (std::hypot(hand[0] - m[0], hand[1] - m[1]) > 0.06) {
      to[2] += 0.15;
    } else if (std::fabs(hand[2] - m[2]) <= 0.02) {
      to[0] = obs[36], to[1] = obs[37], to[2] = obs[38];
    }
    for (int k = 0; k < 3; ++k) act[k] = 10 * (to[k] - hand[k]);
    double g[3] = {obs[4] + 0.01, obs[5], obs[6] + 0.05};
    bool away =
        std::hypot(hand[0] - g[0], hand[1] - g[1]) > 0.06 || std::fabs(hand[2] - g[2]) > 0.1;
    act[3] = away ? -1 : 0.7;
  }
};

class CoffeePushTask : public CoffeeMugTask {
 public:
  const TaskSpec& spec() const override { return kCoffeePushSpec; }

  void reset(Sim& sim, const double* vec) override {
    // the goal is the spot under the spout
    double machine[3] = {vec[3], vec[4] - kSpoutY, vec[5]};
    place(sim, vec, machine);
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    double m[3] = {obs[4] + 0.01, obs[5], obs[6] + 0.05};
    // above the mug, down into it, then carry it to the goal at 0.1 (the hand's height)
    double to[3] = {m[0], m[1], m[2]};
    bool far = std::hypot(hand[0] - m[0], hand[1] - m[1]) > 0.06;
    bool high = std::fabs(hand[2] - m[2]) > 0.02;
    if (far) {
      to[2] += 0.2;
    } else if (!high) {
      to[0] = obs[36], to[1] = obs[37], to[2] = 0.1;
    }
    for (int k = 0; k < 3; ++k) act[k] = 10 * (to[k] - hand[k]);
    act[3] = (far || std::fabs(hand[2] - m[2]) > 0.1) ? -1 : 0.5;
  }
};

}  // namespace

std::unique_ptr<Task> make_coffee_button_task() { return std::make_unique<CoffeeButtonTask>(); }
std::unique_ptr<Task> make_coffee_pull_task() { return std::make_unique<CoffeePullTask>(); }
std::unique_ptr<Task> make_coffee_push_task() { return std::make_unique<CoffeePushTask>(); }

}  // namespace env
