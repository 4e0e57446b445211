// door-lock-v2 and door-unlock-v2 (MT50 spec P2.4, P2.5): swing the lock arm on the cabinet door
// down to vertical (lock: the open left finger presses its tip down) or from hanging back up
// toward horizontal (unlock: the gripper base pushes it +x from below). One file, two classes:
// they share the model and the placement and differ in the start angle, target, observed site,
// success and reward.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// the hand may go 15 cm below the table top in both (P2.0.1)
TaskSpec door_lock_spec(const char* name, const double goal_low[3], const double goal_high[3]) {
  TaskSpec s = {name,
                "door_lock.xml",
                "sawyer_door_lock.xml",
                {0, 0.6, 0.2},
                3,
                {-0.1f, 0.8f, 0.15f},
                {0.1f, 0.85f, 0.15f},
                0.0,
                {0, 0, 0},
                {0, 0, 0}};
  for (int k = 0; k < 3; ++k) s.goal_low[k] = goal_low[k], s.goal_high[k] = goal_high[k];
  s.mocap_low[2] = -0.15;
  return s;
}
constexpr double kHandLow[3] = {-0.5, 0.40, -0.15};
constexpr double kHandHigh[3] = {0.5, 1.0, 0.5};
constexpr double kUnlockGoalLow[3] = {0.0, 0.64, 0.2100};
constexpr double kUnlockGoalHigh[3] = {0.2, 0.7, 0.2111};
const TaskSpec kDoorLockSpec = door_lock_spec("door-lock", kHandLow, kHandHigh);
const TaskSpec kDoorUnlockSpec = door_lock_spec("door-unlock", kUnlockGoalLow, kUnlockGoalHigh);

// the reward's distance scaling diag(0.25, 1, 0.5)
double scaled_norm(double dx, double dy, double dz) {
  return std::sqrt(0.0625 * dx * dx + dy * dy + 0.25 * dz * dz);
}

// what both tasks bind and place
class DoorLockBase : public Task {
 public:
  void bind(const Sim& sim) override {
    door_body_ = sim.body("door");
    door_link_ = sim.body("door_link");
    lock_body_ = sim.body("lock_link");
    // the lock's hinge is unnamed in the genuine scene: the lock body's joint
    lock_joint_ = sim.m->body_jntadr[lock_body_];
    lock_site_ = sim.site("lockStartLock");
    unlock_site_ = sim.site("lockStartUnlock");
    goal_lock_site_ = sim.site("goal_lock");
    goal_unlock_site_ = sim.site("goal_unlock");
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the task's tip site; the door_link body quaternion (w, x, y, z), constant (1, 0, 0, 0)
    const double* s = sim.site_pos(observed_site());
    pos[0] = s[0], pos[1] = s[1], pos[2] = s[2];
    const double* q = sim.d->xquat + 4 * door_link_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 protected:
  virtual int observed_site() const = 0;
  // the door at D; the cosmetic goal marker at the target
  void place_door(Sim& sim, const double* vec) {
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * door_body_ + k] = vec[k];
  }
  void place_markers(Sim& sim, int goal_site, int other_site) {
    for (int k = 0; k < 3; ++k) {
      sim.m->site_pos[3 * goal_site + k] = target_[k];
      sim.m->site_pos[3 * other_site + k] = 10.0;
    }
  }

  struct Episode {
    double lock_init[3];  // obj_init_pos: the lock_link origin L
  } ep_{};
  int door_body_ = -1, door_link_ = -1, lock_body_ = -1, lock_joint_ = -1;
  int lock_site_ = -1, unlock_site_ = -1, goal_lock_site_ = -1, goal_unlock_site_ = -1;
};

class DoorLockTask : public DoorLockBase {
 public:
  const TaskSpec& spec() const override { return kDoorLockSpec; }

  void reset(Sim& sim, const double* vec) override {
    // the door at D, then 5 raw physics steps with the hand still held open at hand_init (V2
    // does exactly this; it also brings the positions up to date). The lock stays at 0. For
    // D.y below about 0.814 and D.x in about (-0.10, 0.03) the open left finger overlaps the
    // lock arm when the door appears, and these steps push the hand back a few mm, as in V2.
    // One difference on purpose: V2's hand hold runs with the previous episode's door in place
    // (body_pos survives mj_resetData); ours reuses the hold of the first reset (the scene's
    // door at y 0.85, clear of the hand), so a previous overlapping layout never disturbs it
    place_door(sim, vec);
    for (int s = 0; s < 5; ++s) mj_step(sim.m, sim.d);
    const double* L = sim.body_pos(lock_body_);
    for (int k = 0; k < 3; ++k) ep_.lock_init[k] = L[k];
    target_[0] = L[0], target_[1] = L[1] - 0.04, target_[2] = L[2] - 0.1;
    place_markers(sim, goal_lock_site_, goal_unlock_site_);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    const double* p = obs + 4;
    const double* lp = sim.body_pos(sim.ids.leftpad);
    // the left pad's scaled distance to the tip; V2's "initial" left pad is a live view of the
    // current one (P2.0.3 and the erratum), so the margin is this same distance
    double d = scaled_norm(p[0] - lp[0], p[1] - lp[1], p[2] - lp[2]);
    double near = tolerance(d, 0, 0.01, d, Sigmoid::long_tail);
    double obj_to_target = std::fabs(target_[2] - p[2]);
    double pressed = tolerance(obj_to_target, 0, 0.005, 0.1, Sigmoid::long_tail);

    StepInfo info;
    info.reward = 2.0 * hamacher(std::max(obs[3], 0.0), near) + 8.0 * pressed;
    info.success = obj_to_target <= 0.02;
    info.near_object = d <= 0.05;
    info.grasp_success = obs[3] > 0;
    info.grasp_reward = near;
    info.in_place_reward = pressed;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double aim[3] = {obs[4] - 0.02, obs[5] - 0.02, obs[6]};
    double to[3] = {aim[0], aim[1], aim[2]};
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.02) {
      // low: back off and up first; high: over the tip
      if (hand[2] < 0.25) {
        to[0] = hand[0], to[1] = hand[1] - 0.1, to[2] = hand[2] + 0.1;
      } else {
        to[2] = aim[2] + 0.3;
      }
    } else if (std::fabs(hand[2] - aim[2]) > 0.02) {
      // down to the tip
    } else {
      // press: the open left finger on the arm's top pushes the tip down while moving -x
      to[0] = aim[0] - 0.1, to[2] = aim[2] - 0.1;
    }
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = -1.0;
  }

 protected:
  int observed_site() const override { return lock_site_; }
};

class DoorUnlockTask : public DoorLockBase {
 public:
  const TaskSpec& spec() const override { return kDoorUnlockSpec; }

  void reset(Sim& sim, const double* vec) override {
    // the door at D, the lock hanging at 1.5708 (0.8 mrad past its 1.57 limit, as V2 sets it:
    // the limit pushes it back within a few steps)
    place_door(sim, vec);
    sim.set_joint_qpos(lock_joint_, 1.5708);
    sim.forward();
    const double* L = sim.body_pos(lock_body_);
    for (int k = 0; k < 3; ++k) ep_.lock_init[k] = L[k];
    target_[0] = L[0] + 0.1, target_[1] = L[1] - 0.04, target_[2] = L[2];
    place_markers(sim, goal_unlock_site_, goal_lock_site_);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    const double* h = obs;
    const double* p = obs + 4;
    const double off[3] = {0.0, 0.055, 0.07};
    // the hand body plus a shoulder offset near the tip; the margin (as V2) uses init_tcp and
    // the lock origin L instead
    double d = scaled_norm(h[0] + off[0] - p[0], h[1] + off[1] - p[1], h[2] + off[2] - p[2]);
    const double* t0 = sim.init_tcp;
    const double* L = ep_.lock_init;
    double d0 = scaled_norm(t0[0] + off[0] - L[0], t0[1] + off[1] - L[1], t0[2] + off[2] - L[2]);
    double ready = tolerance(d, 0, 0.02, d0, Sigmoid::long_tail);
    double obj_to_target = std::fabs(target_[0] - p[0]);
    double pushed = tolerance(obj_to_target, 0, 0.005, 0.1, Sigmoid::long_tail);

    StepInfo info;
    info.reward = 2.0 * ready + 8.0 * pushed;
    info.success = obj_to_target <= 0.02;
    info.near_object = d <= 0.05;
    info.grasp_success = obs[3] > 0;
    info.grasp_reward = ready;
    info.in_place_reward = pushed;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double aim[3] = {obs[4] - 0.04, obs[5] - 0.02, obs[6] - 0.03};
    double to[3] = {aim[0], aim[1], aim[2]};
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.02) {
      // high: back off and down first; low: to the aim below the hanging tip
      if (hand[2] > 0.15) to[0] = hand[0], to[1] = hand[1] - 0.1, to[2] = hand[2] - 0.1;
    } else {
      // push +x: the gripper base swings the arm up
      to[0] = aim[0] + 0.1, to[2] = aim[2] + 0.01;
    }
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = 1.0;
  }

 protected:
  int observed_site() const override { return unlock_site_; }
};

}  // namespace

std::unique_ptr<Task> make_door_lock_task() { return std::make_unique<DoorLockTask>(); }
std::unique_ptr<Task> make_door_unlock_task() { return std::make_unique<DoorUnlockTask>(); }

}  // namespace env
