// faucet-open-v2 and faucet-close-v2 (MT50 spec P2.7, P2.8): swing the faucet's lever from its
// start (pointing -y) to +x (open, counter-clockwise) or -x (close, clockwise) by pushing on the
// side of its end with the closed fingers. One class; the two differ in the observed site, the
// goal offset, a shift of the observed point (open only) and the x range.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// the hand may go 15 cm below the table top in both (P2.0.1)
TaskSpec faucet_spec(const char* name, float x_range) {
  TaskSpec s = {name,
                "faucet.xml",
                "sawyer_faucet.xml",
                {0, 0.4, 0.2},
                3,
                {-x_range, 0.8f, 0.0f},
                {x_range, 0.85f, 0.0f},
                0.0,
                {-0.5, 0.40, -0.15},
                {0.5, 1.0, 0.5}};
  s.mocap_low[2] = -0.15;
  return s;
}
const TaskSpec kFaucetOpenSpec = faucet_spec("faucet-open", 0.05f);
const TaskSpec kFaucetCloseSpec = faucet_spec("faucet-close", 0.1f);

constexpr double kTargetRadius = 0.07;

class FaucetTask : public Task {
 public:
  explicit FaucetTask(bool open) : open_(open) {}
  const TaskSpec& spec() const override { return open_ ? kFaucetOpenSpec : kFaucetCloseSpec; }

  void bind(const Sim& sim) override {
    base_body_ = sim.body("faucetBase");
    handle_site_ = sim.site(open_ ? "handleStartOpen" : "handleStartClose");
    goal_site_ = sim.site(open_ ? "goal_open" : "goal_close");
    other_goal_site_ = sim.site(open_ ? "goal_close" : "goal_open");
  }

  void reset(Sim& sim, const double* vec) override {
    // base at F (obj_init_pos, z = 0), the target at the lever end's place once swung to +-x;
    // the lever starts at 0 from mj_resetData. V2 moves the base without mj_forward, so its
    // first observation shows the previous layout; we forward (the base's v3 convention)
    const double dx = open_ ? 0.175 : -0.175;
    const double off[3] = {dx, 0.0, 0.125};
    for (int k = 0; k < 3; ++k) {
      ep_.base[k] = vec[k];
      sim.m->body_pos[3 * base_body_ + k] = vec[k];
      target_[k] = vec[k] + off[k];
      // cosmetic markers: this task's goal at the target, the other out of the way
      sim.m->site_pos[3 * goal_site_ + k] = target_[k];
      sim.m->site_pos[3 * other_goal_site_ + k] = 10.0;
    }
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the site 1 cm lower; the base's body quaternion (w, x, y, z), constant (1, 0, 0, 0)
    const double* s = sim.site_pos(handle_site_);
    pos[0] = s[0], pos[1] = s[1], pos[2] = s[2] - 0.01;
    const double* q = sim.d->xquat + 4 * base_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    // faucet-open shifts the observed point by (-0.04, 0, 0.03); faucet-close does not
    double p[3] = {obs[4], obs[5], obs[6]};
    if (open_) p[0] -= 0.04, p[2] += 0.03;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(p, tcp);
    // both margins use the base position F, not the lever
    double in_place_margin = std::fabs(dist3(ep_.base, target_) - kTargetRadius);
    double in_place =
        tolerance(obj_to_target, 0, kTargetRadius, in_place_margin, Sigmoid::long_tail);
    double reach_margin = std::fabs(dist3(ep_.base, sim.init_tcp) - 0.01);
    double reach = tolerance(tcp_to_obj, 0, 0.01, reach_margin, Sigmoid::gaussian);

    StepInfo info;
    info.success = obj_to_target <= kTargetRadius;
    info.reward = info.success ? 10.0 : 2.0 * (2.0 * reach + 3.0 * in_place);
    info.near_object = tcp_to_obj <= 0.01;
    info.grasp_success = 1;
    info.grasp_reward = reach;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    // beside the lever's end (-x side to open, +x side to close), 3 cm up
    const double side = open_ ? -0.04 : 0.04;
    double aim[3] = {obs[4] + side, obs[5], obs[6] + 0.03};
    double to[3] = {aim[0], aim[1], aim[2]};
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.04) {
      to[2] = aim[2] + 0.1;  // above it first
    } else if (std::fabs(hand[2] - aim[2]) > 0.04) {
      // down to it
    } else {
      // push across (+x to open, -x to close) and a little +y; the aim turns with the lever
      to[0] = aim[0] - 2.5 * side, to[1] = aim[1] + 0.05;
    }
    for (int k = 0; k < 3; ++k) act[k] = 25.0 * (to[k] - hand[k]);
    act[3] = 1.0;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  bool open_;
  struct Episode {
    double base[3];  // obj_init_pos: the sampled base position F
  } ep_{};
  int base_body_ = -1, handle_site_ = -1, goal_site_ = -1, other_goal_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_faucet_open_task() { return std::make_unique<FaucetTask>(true); }
std::unique_ptr<Task> make_faucet_close_task() { return std::make_unique<FaucetTask>(false); }

}  // namespace env
