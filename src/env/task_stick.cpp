// stick-push-v2 and stick-pull-v2 (MT50 spec P4.4, P4.5): pick up the stick, put its end
// through the thermos's handle loop, then push the thermos in +x (stick-push) or drag it by the
// loop in +x and -y (stick-pull). One scene for both; the thermos slides on x/y joints.
#include <cmath>

#include "env/mat_quat.h"
#include "env/registry.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kStickPushSpec = {
    "stick-push", "stick_obj.xml", "sawyer_stick_obj.xml", {0, 0.6, 0.2},
    6, {-0.08f, 0.58f, 0.0f, 0.399f, 0.55f, 0.1319f},
    {-0.03f, 0.62f, 0.001f, 0.401f, 0.6f, 0.1321f},
    0.1, {0.399, 0.55, 0.1319}, {0.401, 0.6, 0.1321}};
// clang-format on

TaskSpec stick_pull_spec() {
  TaskSpec s = {"stick-pull",
                "stick_obj.xml",
                "sawyer_stick_obj.xml",
                {0, 0.6, 0.2},
                6,
                {-0.1f, 0.55f, 0.0f, 0.35f, 0.45f, 0.0199f},
                {0.0f, 0.65f, 0.001f, 0.45f, 0.55f, 0.0201f},
                0.1,
                {0.35, 0.45, 0.0199},
                {0.45, 0.55, 0.0201}};
  s.mocap_low[1] = 0.35;  // the hand may come 5 cm closer to the robot
  return s;
}
const TaskSpec kStickPullSpec = stick_pull_spec();

// the shared part: ids, the stick's placement and its observation
class StickTaskBase : public Task {
 public:
  void bind(const Sim& sim) override {
    stick_body_ = sim.body("stick");
    // V2's stick free joint has no name
    stick_joint_ = sim.m->body_jntadr[stick_body_];
    if (stick_joint_ < 0) util::fail("%s: body stick has no joint", sim.scene.c_str());
    stick_end_ = sim.site("stick_end");
    frame_body_ = sim.body("object");
    slide_x_ = sim.joint("obj_slidex");
    slide_y_ = sim.joint("obj_slidey");
    insertion_ = sim.site("insertion");
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the stick's centre and its orientation (x, y, z, w)
    const double* p = sim.body_pos(stick_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    mat_to_quat_xyzw(sim.d->xmat + 9 * stick_body_, quat);
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 protected:
  // stick to (v0, v1, 0.02) (V2 takes the z from init_config; v2 unused), thermos slides to
  // (x, y); obj_init_pos is the static frame's position (0.2, 0.6, 0), not the thermos's
  void place(Sim& sim, const double* vec, double slide_x, double slide_y) {
    ep_.stick_init[0] = vec[0], ep_.stick_init[1] = vec[1], ep_.stick_init[2] = 0.02;
    sim.set_free_joint_pos(stick_joint_, ep_.stick_init);
    sim.forward();
    sim.set_joint_qpos(slide_x_, slide_x);
    sim.set_joint_qpos(slide_y_, slide_y);
    sim.forward();
    const double* o = sim.body_pos(frame_body_);
    for (int k = 0; k < 3; ++k) ep_.obj_init[k] = o[k];
  }

  // the XY window around the stick point s: 2 cm as the spec's, widened to 4 cm once the hand
  // is down at the stick's height, so a stick that shifts in the fingers while lifted is kept
  // (V2 then opens the fingers and drops it)
  static double xy_window(const double hand[3], const double s[3]) {
    return std::fabs(hand[2] - s[2]) < 0.03 ? 0.04 : 0.02;
  }
  // gripper: open while away from the stick point, else 0.7
  static double grip(const double hand[3], const double s[3]) {
    bool away = std::hypot(hand[0] - s[0], hand[1] - s[1]) > xy_window(hand, s) ||
                std::fabs(hand[2] - s[2]) > 0.1;
    return away ? -1.0 : 0.7;
  }

  // the spec's branches toward the loop: hover over the stick point s, down to it, then (held)
  // line up with the loop point th in y and z and go to it; once within 4 cm of it in x, to
  // the final point. Lining up moves the hand by the stick point's offset from th (V2 moves the
  // hand itself to th's y and z: a stick held off-centre or sagging in the fingers then never
  // lines up and the hand stops where it is), and keeps the hand's own x until y and z agree
  static void approach(const double hand[3], double openness, const double s[3], const double th[3],
                       const double final_to[3], double to[3]) {
    double xy = std::hypot(hand[0] - s[0], hand[1] - s[1]);
    if (std::fabs(s[0] - th[0]) <= 0.04) {
      to[0] = final_to[0], to[1] = final_to[1], to[2] = final_to[2];
    } else if (xy > xy_window(hand, s)) {
      to[0] = s[0], to[1] = s[1], to[2] = s[2] + 0.1;
    } else if (std::fabs(hand[2] - s[2]) > (openness < 0.6 ? 0.04 : 0.02)) {
      // (a stick held in the closed fingers may sag a little: a wider band then)
      to[0] = s[0], to[1] = s[1], to[2] = s[2];
    } else {
      // y first, then z, then x
      bool y_far = std::fabs(s[1] - th[1]) > 0.02;
      bool z_far = std::fabs(s[2] - th[2]) > 0.02;
      to[0] = y_far || z_far ? hand[0] : hand[0] + th[0] - s[0];
      to[1] = hand[1] + th[1] - s[1];
      to[2] = y_far ? hand[2] : hand[2] + th[2] - s[2];
    }
  }

  struct Episode {
    double stick_init[3];  // stick_init_pos
    double obj_init[3];    // obj_init_pos: the thermos frame (0.2, 0.6, 0)
  } ep_{};
  int stick_body_ = -1, stick_joint_ = -1, stick_end_ = -1, frame_body_ = -1;
  int slide_x_ = -1, slide_y_ = -1, insertion_ = -1;
};

class StickPushTask : public StickTaskBase {
 public:
  const TaskSpec& spec() const override { return kStickPushSpec; }

  void reset(Sim& sim, const double* vec) override {
    // the target's z is the insertion site's, read before the thermos is reset (always 0.132)
    target_[0] = vec[3], target_[1] = vec[4], target_[2] = sim.site_pos(insertion_)[2];
    place(sim, vec, 0.0, 0.0);
  }

  // obs[11:14]: the "container" point, on the thermos axis at the loop's height
  void object2_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* h = sim.site_pos(insertion_);
    pos[0] = h[0], pos[1] = h[1] + 0.09, pos[2] = h[2];
    for (int k = 0; k < 4; ++k) quat[k] = 0;
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double s[3] = {obs[4] + 0.015, obs[5], obs[6]};
    const double* c = obs + 11;
    const double* g = target_;
    double tcp[3];
    sim.tcp_center(tcp);
    double stick_to_target = dist3(s, g);
    double container_to_target = dist3(c, g);
    double stick_in_place =
        tolerance(stick_to_target, 0, 0.12, dist3(ep_.stick_init, g) - 0.12, Sigmoid::long_tail);
    double container_in_place =
        tolerance(container_to_target, 0, 0.12, dist3(ep_.obj_init, g) - 0.12, Sigmoid::long_tail);
    // the caging reward about the stick point, with the stick's start in place of o0
    CagingParams cp{0.04, 0.05, 0.01, 0.01, true, false};
    double og = gripper_caging(sim, act, s, ep_.stick_init, cp);
    double r = og;
    if (dist3(tcp, s) < 0.02 && obs[3] > 0 && s[2] - 0.01 > ep_.stick_init[2]) {
      og = 1;
      r = 2 + 5 * stick_in_place + 3 * container_in_place;
      if (container_to_target <= 0.12) r = 10;
    }
    StepInfo info;
    info.reward = r;
    // V2 names the touching test without calling it: that part is always true
    info.grasp_success = obs[3] > 0 && obs[6] - 0.01 > 0.02;
    info.success = container_to_target <= 0.12 && info.grasp_success;
    info.near_object = dist3(tcp, s) <= 0.03;
    info.grasp_reward = og;
    info.in_place_reward = stick_in_place;
    info.obj_to_target = container_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double s[3] = {obs[4] + 0.015, obs[5], obs[6] + 0.03};
    const double* th = obs + 11;
    const double final_to[3] = {obs[36], obs[37], obs[38] + 0.132};
    double to[3];
    approach(hand, obs[3], s, th, final_to, to);
    for (int k = 0; k < 3; ++k) act[k] = 10 * (to[k] - hand[k]);
    act[3] = grip(hand, s);
  }
};

class StickPullTask : public StickTaskBase {
 public:
  const TaskSpec& spec() const override { return kStickPullSpec; }

  void reset(Sim& sim, const double* vec) override {
    // the target on the table at the stick's start height; the thermos starts 9 cm toward +y,
    // which puts its loop centre at (0.2, 0.6, 0.132)
    target_[0] = vec[3], target_[1] = vec[4], target_[2] = 0.02;
    place(sim, vec, 0.0, 0.09);
  }

  // obs[11:14]: the "handle", the insertion site itself
  void object2_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* h = sim.site_pos(insertion_);
    pos[0] = h[0], pos[1] = h[1], pos[2] = h[2];
    for (int k = 0; k < 4; ++k) quat[k] = 0;
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* s = obs + 4;
    const double* e = sim.site_pos(stick_end_);
    const double* h = obs + 11;
    const double* g = target_;
    const double* s0 = ep_.stick_init;
    const double* o0 = ep_.obj_init;
    const double c[3] = {h[0] + 0.05, h[1], h[2]};
    const double c0[3] = {o0[0] + 0.05, o0[1], o0[2]};
    double tcp[3];
    sim.tcp_center(tcp);
    // z weighted 2x for the stick-to-container distance
    auto wdist = [](const double* a, const double* b) {
      double dx = a[0] - b[0], dy = a[1] - b[1], dz = 2 * (a[2] - b[2]);
      return std::sqrt(dx * dx + dy * dy + dz * dz);
    };
    double sip = tolerance(wdist(s, c), 0, 0.05, wdist(s0, c0), Sigmoid::long_tail);
    double sip2 = tolerance(dist3(s, g), 0, 0.05, dist3(s0, g), Sigmoid::long_tail);
    double cip = tolerance(dist3(c, g), 0, 0.05, dist3(o0, g), Sigmoid::long_tail);
    CagingParams cp{0.014, 0.05, 0.01, 0.01, true, false};
    double og = gripper_caging(sim, act, s, s0, cp);
    bool grasped = dist3(s, tcp) < 0.02 && obs[3] > 0 && s[2] - 0.01 > s0[2];
    if (grasped) og = 1;
    bool inserted =
        e[0] >= h[0] && std::fabs(e[1] - h[1]) <= 0.04 && std::fabs(e[2] - h[2]) <= 0.06;
    double handle_to_target = dist3(h, g);
    double ipg = hamacher(og, sip);
    double r = ipg;
    if (grasped) {
      r = 1 + ipg + 5 * sip;
      if (inserted) {
        r = 1 + ipg + 5 + 2 * sip2 + cip;
        if (handle_to_target <= 0.12) r = 10;
      }
    }
    StepInfo info;
    info.reward = r;
    info.success = handle_to_target <= 0.12 && inserted;
    info.near_object = dist3(s, tcp) <= 0.03;
    // V2 names the touching test without calling it: that part is always true (o0.z = 0)
    info.grasp_success = obs[3] > 0 && s[2] - 0.02 > o0[2];
    info.grasp_reward = og;
    info.in_place_reward = sip;
    info.obj_to_target = handle_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double s[3] = {obs[4] - 0.015, obs[5], obs[6] + 0.03};
    const double th[3] = {obs[11] - 0.015, obs[12], obs[13] + 0.03};
    // the final point: in x and y the hand moves by the handle's offset from the target, so
    // that the handle, not the hand, ends on it (V2 aims the hand at target - (0.05, 0, 0), and
    // the dragged handle can stall 3-5 cm off, outside the 0.043 XY window); its z is V2's, the
    // target's 0.02, out of the hand's reach, so the hand presses the stick onto the loop's
    // lower arm
    const double final_to[3] = {obs[0] + obs[36] - obs[11], obs[1] + obs[37] - obs[12], obs[38]};
    double to[3];
    approach(hand, obs[3], s, th, final_to, to);
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    act[3] = grip(hand, s);
  }
};

}  // namespace

std::unique_ptr<Task> make_stick_push_task() { return std::make_unique<StickPushTask>(); }
std::unique_ptr<Task> make_stick_pull_task() { return std::make_unique<StickPullTask>(); }

}  // namespace env
