// button-press-topdown-v2 (spec §2.7): press the box's button down from above with the closed
// fingers. Success needs a 7.3 cm press on a 6 cm joint range: it is reached only through
// MuJoCo's soft joint limit (spec §7), which our scene keeps at MuJoCo's default softness.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

const TaskSpec kButtonSpec = {
    "button-press-topdown", "button_press_topdown.xml", "sawyer_button_press_topdown.xml",
    {0, 0.4, 0.2}, 3, {-0.1f, 0.8f, 0.115f, 0, 0, 0}, {0.1f, 0.9f, 0.115f, 0, 0, 0},
    0, {-0.5, 0.40, 0.05}, {0.5, 1.0, 0.5}};

// the observed point sits this far above the button body origin (the top of the cap)
constexpr double kCapOffsetZ = 0.193;

class ButtonPressTopdownTask : public Task {
 public:
  const TaskSpec& spec() const override { return kButtonSpec; }

  void bind(const Sim& sim) override {
    box_body_ = sim.body("box");
    button_body_ = sim.body("button");
    hole_site_ = sim.site("hole");
    start_site_ = sim.site("buttonStart");
  }

  void reset(Sim& sim, const double* vec) override {
    // box at the task vector; forward first so the sites are read in the new layout (V2 reads
    // them stale, which made the first target z 0.22 instead of 0.215, spec §1.5)
    for (int k = 0; k < 3; ++k) {
      sim.m->body_pos[3 * box_body_ + k] = vec[k];
      ep_.obj_init[k] = vec[k];
    }
    sim.forward();
    const double* hole = sim.site_pos(hole_site_);
    for (int k = 0; k < 3; ++k) target_[k] = hole[k];
    ep_.obj_to_target_init = std::fabs(hole[2] - sim.site_pos(start_site_)[2]);
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // button origin + (0, 0, 0.193); the body quaternion as MuJoCo stores it (w, x, y, z)
    const double* b = sim.body_pos(button_body_);
    pos[0] = b[0], pos[1] = b[1], pos[2] = b[2] + kCapOffsetZ;
    const double* q = sim.d->xquat + 4 * button_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double tcp_to_obj = dist3(p, tcp);
    double obj_to_target = std::fabs(target_[2] - p[2]);
    // near: margin from the current point to init_tcp; pressed: margin the initial gap
    double near = tolerance(tcp_to_obj, 0, 0.01, dist3(p, sim.init_tcp), Sigmoid::long_tail);
    double pressed =
        tolerance(obj_to_target, 0, 0.005, ep_.obj_to_target_init, Sigmoid::long_tail);

    StepInfo info;
    info.reward = 5 * hamacher(1 - obs[3], near);
    if (tcp_to_obj <= 0.03) info.reward += 5 * pressed;
    info.success = obj_to_target <= 0.02;
    info.near_object = tcp_to_obj <= 0.05;
    info.grasp_success = obs[3] > 0;
    info.grasp_reward = near;
    info.in_place_reward = pressed;
    info.obj_to_target = obj_to_target;
    return info;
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

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];          // obj_init_pos: the box position
    double obj_to_target_init;   // |hole.z - buttonStart.z| at reset (0.0935)
  } ep_{};
  int box_body_ = -1, button_body_ = -1, hole_site_ = -1, start_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_button_press_topdown_task() {
  return std::make_unique<ButtonPressTopdownTask>();
}

}  // namespace env
