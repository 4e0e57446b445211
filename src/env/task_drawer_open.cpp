// drawer-open-v2 (spec §2.5): pull a drawer out of its case by the bar handle.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kDrawerOpenSpec = {
    "drawer-open", "drawer.xml", "sawyer_drawer.xml", {0, 0.6, 0.2},
    3, {-0.1f, 0.9f, 0.0f}, {0.1f, 0.9f, 0.0f},
    0.0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};
// clang-format on

// how far the handle point must travel (maxDist) and the success radius around the target
constexpr double kMaxDist = 0.2;
constexpr double kSuccessRadius = 0.03;

class DrawerOpenTask : public Task {
 public:
  const TaskSpec& spec() const override { return kDrawerOpenSpec; }

  void bind(const Sim& sim) override {
    drawer_body_ = sim.body("drawer");
    link_body_ = sim.body("drawer_link");
    goal_site_ = sim.site("goal");
  }

  void reset(Sim& sim, const double* vec) override {
    // the case at P (the slide keeps its reset value 0, closed); the target 16 + 20 cm in front
    for (int k = 0; k < 3; ++k) {
      ep_.drawer_pos[k] = vec[k];
      sim.m->body_pos[3 * drawer_body_ + k] = vec[k];
    }
    target_[0] = vec[0];
    target_[1] = vec[1] - 0.16 - kMaxDist;
    target_[2] = vec[2] + 0.09;
    for (int k = 0; k < 3; ++k) sim.m->site_pos[3 * goal_site_ + k] = target_[k];
    // Meta-World V2 skips this (its first observation shows the previous layout); we place first
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // drawer_link origin + (0, -0.16, 0), 1 cm in front of the bar; its body quaternion (w,x,y,z)
    const double* p = sim.body_pos(link_body_);
    pos[0] = p[0], pos[1] = p[1] - 0.16, pos[2] = p[2];
    const double* q = sim.d->xquat + 4 * link_body_;
    quat[0] = q[0], quat[1] = q[1], quat[2] = q[2], quat[3] = q[3];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* hand = obs;
    const double* handle = obs + 4;
    double handle_error = dist3(handle, target_);
    double opening = tolerance(handle_error, 0.0, 0.02, kMaxDist, Sigmoid::long_tail);
    // caging: the xy error weighs 3x so the hand drops down around the bar without hitting it
    double handle_init[3] = {target_[0], target_[1] + kMaxDist, target_[2]};
    double err[3], err_init[3];
    for (int k = 0; k < 3; ++k) {
      double s = k < 2 ? 3.0 : 1.0;
      err[k] = s * (handle[k] - hand[k]);
      err_init[k] = s * (handle_init[k] - sim.init_tcp[k]);
    }
    double caging = tolerance(norm3(err), 0.0, 0.01, norm3(err_init), Sigmoid::long_tail);

    StepInfo info;
    info.reward = 5.0 * (caging + opening);
    info.success = handle_error <= kSuccessRadius;
    info.near_object = dist3(handle, hand) <= 0.03 ? 1.0 : 0.0;
    info.grasp_success = obs[3] > 0 ? 1.0 : 0.0;
    info.grasp_reward = caging;
    info.in_place_reward = opening;
    info.obj_to_target = handle_error;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    double aim[3] = {obs[4], obs[5], obs[6] - 0.02};
    double to[3];
    double p;
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.06) {
      // above the handle
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.3, p = 4.0;
    } else if (std::fabs(hand[2] - aim[2]) > 0.04) {
      // down, the open fingers straddling the bar
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2], p = 4.0;
    } else {
      // a hard pull toward the robot
      to[0] = aim[0], to[1] = aim[1] - 0.06, to[2] = aim[2], p = 50.0;
    }
    for (int k = 0; k < 3; ++k) act[k] = p * (to[k] - hand[k]);
    act[3] = -1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double drawer_pos[3];  // obj_init_pos: the sampled drawer body position P
  } ep_{};
  int drawer_body_ = -1, link_body_ = -1, goal_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_drawer_open_task() { return std::make_unique<DrawerOpenTask>(); }

}  // namespace env
