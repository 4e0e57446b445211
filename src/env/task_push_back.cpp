// push-back-v2 (MT50 spec P3.7): drag a block from the far side of the table toward the robot.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// hand_init_pos is stored as float32 in V2 (0.6000000238, 0.2000000030)
// clang-format off
const TaskSpec kPushBackSpec = {
    "push-back", "push_back.xml", "sawyer_push_back_v2.xml", {0, 0.6000000238, 0.2000000030},
    6, {-0.1f, 0.8f, 0.02f, -0.1f, 0.6f, 0.0199f}, {0.1f, 0.85f, 0.02f, 0.1f, 0.7f, 0.0201f},
    0.15, {-0.1, 0.6, 0.0199}, {0.1, 0.7, 0.0201}};
// clang-format on

constexpr double kObjRadius = 0.007;

class PushBackTask : public Task {
 public:
  const TaskSpec& spec() const override { return kPushBackSpec; }

  void bind(const Sim& sim) override {
    obj_geom_ = sim.geom("objGeom");
    obj_joint_ = sim.joint("objjoint");
  }

  void reset(Sim& sim, const double* vec) override {
    // z0: the block's rest height after the hand hold; target and start share it
    double z0 = sim.geom_pos(obj_geom_)[2];
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1], ep_.obj_init[2] = z0;
    target_[0] = vec[3], target_[1] = vec[4], target_[2] = z0;
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* p = sim.geom_pos(obj_geom_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(obj_geom_, quat);
  }

  // the task's own caging reward (spec P3.7 steps 1-7). V2's "initial" pads alias the current
  // pads (spec P3.0.3), so the pad margins use the current pads
  double grasp_reward(const Sim& sim, const double p[3], const double tcp[3]) const {
    const double* lp = sim.body_pos(sim.ids.leftpad);
    const double* rp = sim.body_pos(sim.ids.rightpad);
    double dl = lp[1] - p[1], dr = p[1] - rp[1];
    double ml = std::fabs(std::fabs(p[1] - lp[1]) - 0.05);
    double mr = std::fabs(std::fabs(p[1] - rp[1]) - 0.05);
    double y_cage = hamacher(tolerance(dr, kObjRadius, 0.05, mr, Sigmoid::long_tail),
                             tolerance(dl, kObjRadius, 0.05, ml, Sigmoid::long_tail));
    double y_grip = hamacher(tolerance(dr, kObjRadius, 0.010, mr, Sigmoid::long_tail),
                             tolerance(dl, kObjRadius, 0.010, ml, Sigmoid::long_tail));
    double xz_margin = dist_xz(ep_.obj_init, sim.init_tcp) - 0.01;
    double xz = tolerance(dist_xz(tcp, p), 0, 0.01, xz_margin, Sigmoid::long_tail);
    double caging = hamacher(y_cage, xz);
    double gripping = caging > 0.95 ? y_grip : 0.0;
    return (caging + gripping) / 2;
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(p, tcp);
    double init_to_target = dist3(ep_.obj_init, target_);
    double in_place = tolerance(obj_to_target, 0, 0.05, init_to_target, Sigmoid::long_tail);
    double og = grasp_reward(sim, p, tcp);

    // combined reward, a bonus while held lightly and moving toward the goal, 10 at the goal
    double r = hamacher(og, in_place);
    if (tcp_to_obj < 0.01 && obs[3] > 0 && obs[3] < 0.55 && init_to_target - obj_to_target > 0.01)
      r += 1 + 5 * in_place;
    if (obj_to_target < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.07;
    info.near_object = tcp_to_obj <= 0.03;
    // V2 names its touching test without calling it (always true, spec P3.0.3)
    info.grasp_success = obs[3] > 0 && p[2] - 0.02 > ep_.obj_init[2];
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* b = obs + 4;
    const double* g = obs + 36;
    double xy = std::hypot(hand[0] - b[0], hand[1] - b[1]);
    double dz = std::fabs(hand[2] - b[2]);
    // above the block, down onto it (the mocap floor stops the hand), then drag it to the goal
    // with the fingers half closed around it, the z target 2 cm above the hand
    double to[3];
    if (xy > 0.04) {
      to[0] = b[0], to[1] = b[1], to[2] = b[2] + 0.3;
    } else if (dz > 0.055) {
      to[0] = b[0], to[1] = b[1], to[2] = b[2];
    } else {
      to[0] = g[0], to[1] = g[1], to[2] = g[2] + hand[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 10.0 * (to[k] - hand[k]);
    act[3] = (xy > 0.04 || dz > 0.085) ? 0.0 : 0.9;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos (v0, v1, z0)
  } ep_{};
  int obj_geom_ = -1, obj_joint_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_push_back_task() { return std::make_unique<PushBackTask>(); }

}  // namespace env
