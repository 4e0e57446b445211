// pick-place-v2 (spec §2.3): pick the puck up and carry it to a goal in the air.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kPickPlaceSpec = {
    "pick-place", "pick_place.xml", "sawyer_pick_place_v2.xml", {0, 0.6, 0.2},
    6, {-0.1f, 0.6f, 0.02f, -0.1f, 0.8f, 0.05f}, {0.1f, 0.7f, 0.02f, 0.1f, 0.9f, 0.3f},
    0.15, {-0.1, 0.8, 0.05}, {0.1, 0.9, 0.3}};
// clang-format on

class PickPlaceTask : public Task {
 public:
  const TaskSpec& spec() const override { return kPickPlaceSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_geom_ = sim.geom("objGeom");
    obj_joint_ = sim.joint("objjoint");
  }

  void reset(Sim& sim, const double* vec) override {
    // the puck at v[0:3] (init_tcp is recorded by the base hold); Meta-World also records the
    // "initial" pads here, but as live views of the pads (the erratum below), so nothing is kept
    for (int k = 0; k < 3; ++k) {
      ep_.obj_init[k] = vec[k];
      target_[k] = vec[3 + k];
    }
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* p = sim.body_pos(obj_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(obj_geom_, quat);
  }

  // the task's own caging reward (spec §2.3 steps 1-6). Erratum (2026-12-21): the "initial" pad
  // positions L0, R0 of the margins are the current pads at every step (under mujoco-py the
  // stored getter result is a live view into the simulation), so mL and mR use lp and rp
  double grasp_reward(const Sim& sim, const double act[4], const double p[3],
                      const double tcp[3]) const {
    const double* lp = sim.body_pos(sim.ids.leftpad);
    const double* rp = sim.body_pos(sim.ids.rightpad);
    double dl = lp[1] - p[1], dr = p[1] - rp[1];
    double ml = std::fabs(std::fabs(p[1] - lp[1]) - 0.05);
    double mr = std::fabs(std::fabs(p[1] - rp[1]) - 0.05);
    double y_cage = hamacher(tolerance(dl, 0.015, 0.05, ml, Sigmoid::long_tail),
                             tolerance(dr, 0.015, 0.05, mr, Sigmoid::long_tail));
    double xz_margin = dist_xz(ep_.obj_init, sim.init_tcp) - 0.005;
    double xz_cage = tolerance(dist_xz(tcp, p), 0, 0.005, xz_margin, Sigmoid::long_tail);
    double caging = hamacher(y_cage, xz_cage);
    double closed = std::min(std::max(0.0, act[3]), 1.0);
    double gripping = caging > 0.97 ? closed : 0.0;
    return (hamacher(caging, gripping) + caging) / 2;
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(p, tcp);
    double in_place =
        tolerance(obj_to_target, 0, 0.05, dist3(ep_.obj_init, target_), Sigmoid::long_tail);
    double og = grasp_reward(sim, act, p, tcp);

    // combined reward, a bonus while lifted in the fingers, 10 at the goal
    double r = hamacher(og, in_place);
    if (tcp_to_obj < 0.02 && obs[3] > 0 && p[2] - 0.01 > ep_.obj_init[2]) r += 1 + 5 * in_place;
    if (obj_to_target < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.07;
    info.near_object = tcp_to_obj <= 0.03;
    // cheap conditions first: the contact scan runs only when they hold
    info.grasp_success =
        obs[3] > 0 && p[2] - 0.02 > ep_.obj_init[2] && touching_both_pads(sim, obj_geom_);
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* puck = obs + 4;
    double aim[3] = {puck[0] - 0.005, puck[1], puck[2]};
    double xy = std::hypot(hand[0] - aim[0], hand[1] - aim[1]);
    double dz = std::fabs(hand[2] - aim[2]);
    // above the puck, down around it, wait for the fingers to close, then carry it to the goal
    double to[3];
    if (xy > 0.02) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.1;
    } else if (dz > 0.05 && puck[2] < 0.04) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.03;
    } else if (obs[3] > 0.73) {
      to[0] = hand[0], to[1] = hand[1], to[2] = hand[2];
    } else {
      to[0] = obs[36], to[1] = obs[37], to[2] = obs[38];
    }
    for (int k = 0; k < 3; ++k) act[k] = 10 * (to[k] - hand[k]);
    act[3] = dist3(hand, puck) < 0.07 ? 1.0 : 0.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos
  } ep_{};
  int obj_body_ = -1, obj_geom_ = -1, obj_joint_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_pick_place_task() { return std::make_unique<PickPlaceTask>(); }

}  // namespace env
