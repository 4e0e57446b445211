// drawer-close-v2 (spec §2.6): push a pulled-out drawer back into its case.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kDrawerCloseSpec = {
    "drawer-close", "drawer.xml", "sawyer_drawer.xml", {0, 0.6, 0.2},
    3, {-0.1f, 0.9f, 0.0f}, {0.1f, 0.9f, 0.0f},
    0.0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};
// clang-format on

// the base TARGET_RADIUS; success adds 0.015 to it (the task's own 0.04 is unused, spec §6.2)
constexpr double kTargetRadius = 0.05;
constexpr double kSuccessRadius = kTargetRadius + 0.015;
// the slide value the drawer starts at (pulled out)
constexpr double kStartSlide = -0.15;
constexpr double kReachRadius = 0.005;

class DrawerCloseTask : public Task {
 public:
  const TaskSpec& spec() const override { return kDrawerCloseSpec; }

  void bind(const Sim& sim) override {
    drawer_body_ = sim.body("drawer");
    link_body_ = sim.body("drawer_link");
    slide_joint_ = sim.joint("goal_slidey");
    goal_site_ = sim.site("goal");
  }

  void reset(Sim& sim, const double* vec) override {
    // the case at P, the target at the closed handle point, the drawer pulled out by 15 cm
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * drawer_body_ + k] = vec[k];
    target_[0] = vec[0];
    target_[1] = vec[1] - 0.16;
    target_[2] = vec[2] + 0.09;
    for (int k = 0; k < 3; ++k) sim.m->site_pos[3 * goal_site_ + k] = target_[k];
    sim.set_joint_qpos(slide_joint_, kStartSlide);
    sim.forward();
    // obj_init_pos: the observed point now
    double quat[4];
    object_obs(sim, ep_.obj_init, quat);
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // drawer_link origin + (0, -0.16, 0.05); this task reports no orientation (zeros)
    const double* p = sim.body_pos(link_body_);
    pos[0] = p[0], pos[1] = p[1] - 0.16, pos[2] = p[2] + 0.05;
    quat[0] = quat[1] = quat[2] = quat[3] = 0.0;
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* obj = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(obj, target_);
    double init_to_target = dist3(ep_.obj_init, target_);
    double in_place = tolerance(obj_to_target, 0.0, kTargetRadius,
                                std::fabs(init_to_target - kTargetRadius), Sigmoid::long_tail);
    double tcp_to_obj = dist3(obj, tcp);
    double init_tcp_to_obj = dist3(ep_.obj_init, sim.init_tcp);
    double reach = tolerance(tcp_to_obj, 0.0, kReachRadius,
                             std::fabs(init_tcp_to_obj - kReachRadius), Sigmoid::gaussian);
    // no reach reward without a closing effort
    reach = hamacher(reach, std::min(std::max(0.0, act[3]), 1.0));

    StepInfo info;
    info.success = obj_to_target <= kSuccessRadius;
    info.reward = info.success ? 10.0 : 10.0 * hamacher(reach, in_place);
    info.near_object = tcp_to_obj <= 0.01 ? 1.0 : 0.0;
    info.grasp_success = 1.0;
    info.grasp_reward = reach;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    double aim[3] = {obs[4], obs[5], obs[6] - 0.02};
    double to[3];
    if (hand[1] > aim[1]) {
      // behind the handle: rise first, then move over to its front
      if (hand[2] < aim[2] + 0.23) {
        to[0] = hand[0], to[1] = hand[1], to[2] = aim[2] + 0.5;
      } else {
        to[0] = aim[0], to[1] = aim[1] - 0.075, to[2] = aim[2] + 0.23;
      }
    } else if (std::fabs(hand[2] - aim[2]) > 0.04) {
      // in front: down to the handle's height
      to[0] = aim[0], to[1] = aim[1] - 0.075, to[2] = aim[2];
    } else {
      // push toward the handle point, which recedes as the drawer closes
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = 1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos: the observed point right after the reset
  } ep_{};
  int drawer_body_ = -1, link_body_ = -1, slide_joint_ = -1, goal_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_drawer_close_task() { return std::make_unique<DrawerCloseTask>(); }

}  // namespace env
