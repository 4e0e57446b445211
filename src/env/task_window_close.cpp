// window-close-v2 (spec §2.10): slide the open window pane closed (-x) by pushing its handle.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kWindowCloseSpec = {
    "window-close", "window.xml", "sawyer_window_horizontal.xml", {0, 0.4, 0.2},
    3, {0.0f, 0.75f, 0.2f, 0, 0, 0}, {0.0f, 0.9f, 0.2f, 0, 0, 0},
    0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};
// clang-format on

constexpr double kTargetRadius = 0.05;
constexpr double kHandleRadius = 0.02;
constexpr double kOpenSlide = 0.2;  // the pane starts fully open

class WindowCloseTask : public Task {
 public:
  const TaskSpec& spec() const override { return kWindowCloseSpec; }

  void bind(const Sim& sim) override {
    window_body_ = sim.body("window");
    slide_joint_ = sim.joint("window_slide");
    handle_site_ = sim.site("handleCloseStart");
  }

  void reset(Sim& sim, const double* vec) override {
    // window at W (also the goal), pane first closed to read the handle, then fully open
    for (int k = 0; k < 3; ++k) {
      sim.m->body_pos[3 * window_body_ + k] = vec[k];
      target_[k] = vec[k];
    }
    sim.set_joint_qpos(slide_joint_, 0.0);
    // forward before reading the handle: V2 reads it stale (the previous layout, spec §1.5)
    sim.forward();
    const double* h = sim.site_pos(handle_site_);
    for (int k = 0; k < 3; ++k) ep_.handle_init[k] = h[k];
    ep_.handle_init[0] += kOpenSlide;
    sim.set_joint_qpos(slide_joint_, kOpenSlide);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* h = sim.site_pos(handle_site_);
    pos[0] = h[0], pos[1] = h[1], pos[2] = h[2];
    quat[0] = quat[1] = quat[2] = quat[3] = 0;
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    // the handle point is read from the site, not from obs
    const double* p = sim.site_pos(handle_site_);
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = std::fabs(p[0] - target_[0]);
    double init_to_target = std::fabs(ep_.handle_init[0] - target_[0]);
    double in_place = tolerance(obj_to_target, 0, kTargetRadius,
                                std::fabs(init_to_target - kTargetRadius), Sigmoid::long_tail);
    double tcp_to_obj = dist3(p, tcp);
    double reach_margin = std::fabs(dist3(ep_.handle_init, sim.init_tcp) - kHandleRadius);
    double reach = tolerance(tcp_to_obj, 0, kHandleRadius, reach_margin, Sigmoid::gaussian);

    StepInfo info;
    info.reward = 10 * hamacher(reach, in_place);
    info.success = obj_to_target <= kTargetRadius;
    info.near_object = tcp_to_obj <= 0.05;
    info.grasp_success = 1;
    info.grasp_reward = reach;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* handle = obs + 4;
    const double* goal = obs + 36;
    // aim below, in front of and right of the bar; come from above, then push -x until the
    // handle is 4 cm from the goal (success is 5 cm), then hold there (as window-open)
    double aim[3] = {handle[0] + 0.03, handle[1] - 0.03, handle[2] - 0.08};
    double to[3] = {aim[0], aim[1], aim[2]};
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.04) {
      to[2] += 0.25;
    } else if (std::fabs(hand[2] - aim[2]) <= 0.02 && handle[0] > goal[0] + 0.04) {
      to[0] -= 0.1;
    }
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    act[3] = 1;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double handle_init[3];  // handleCloseStart at q = 0 (after forward), + (0.2, 0, 0)
  } ep_{};
  int window_body_ = -1, slide_joint_ = -1, handle_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_window_close_task() { return std::make_unique<WindowCloseTask>(); }

}  // namespace env
