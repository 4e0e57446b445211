// soccer-v2 (MT50 spec P4.3): shove the ball with the closed fingers into a goal on the table.
#include <algorithm>
#include <cmath>

#include "env/mat_quat.h"
#include "env/registry.h"
#include "env/reward_soft_caging.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kSoccerSpec = {
    "soccer", "soccer.xml", "sawyer_soccer.xml", {0, 0.6, 0.2},
    6, {-0.1f, 0.6f, 0.03f, -0.1f, 0.8f, 0.0f}, {0.1f, 0.7f, 0.03f, 0.1f, 0.9f, 0.0f},
    0.15, {-0.1, 0.8, 0.0}, {0.1, 0.9, 0.0}};
// clang-format on

// the class constant V2's caging reward uses: half the ball's real radius (0.026)
constexpr double kObjRadius = 0.013;
// the expert pushes from the side only while the ball is farther than this from the goal's x.
// V2's 5 cm sits on a cliff: a ball 4.8-5.2 cm off is knocked sideways and rolls past the goal
// (0.96 over 200 episodes on our scenes); 200 episodes, seeds 0/1, ours / genuine scenes:
// 0.04: 0.60/0.40, 0.06: 1.00/0.92, 0.08: 1.00/0.98, 0.10: 0.97/0.94
constexpr double kSidePushX = 0.08;

class SoccerTask : public Task {
 public:
  const TaskSpec& spec() const override { return kSoccerSpec; }

  void bind(const Sim& sim) override {
    ball_body_ = sim.body("soccer_ball");
    goal_body_ = sim.body("goal_whole");
    ball_joint_ = sim.m->body_jntadr[ball_body_];
    if (ball_joint_ < 0) util::fail("%s: body soccer_ball has no joint", sim.scene.c_str());
  }

  void reset(Sim& sim, const double* vec) override {
    // the goal at v[3:6]; the ball at (v0, v1, 0.03): V2 keeps the previous obj_init_pos z,
    // always init_config's 0.03, so the ball drops 4 mm onto the table (reproduced on purpose)
    for (int k = 0; k < 3; ++k) {
      target_[k] = vec[3 + k];
      sim.m->body_pos[3 * goal_body_ + k] = target_[k];
    }
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1], ep_.obj_init[2] = 0.03;
    sim.set_free_joint_pos(ball_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the ball's centre and its orientation (x, y, z, w), which rolls with it
    const double* p = sim.body_pos(ball_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    mat_to_quat_xyzw(sim.d->xmat + 9 * ball_body_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    const double* p = obs + 4;
    const double* g = target_;
    const double* o0 = ep_.obj_init;
    double tcp[3];
    sim.tcp_center(tcp);
    // x-weighted distances; V2's margin is the ball's displacement from its start (in effect a
    // bug: in_place stays near 0 until the ball has travelled; reproduced on purpose)
    auto scaled = [](const double* a, const double* b) {
      double dx = 3 * (a[0] - b[0]), dy = a[1] - b[1], dz = a[2] - b[2];
      return std::sqrt(dx * dx + dy * dy + dz * dz);
    };
    double d = scaled(p, g);
    double in_place = tolerance(d, 0, 0.07, scaled(p, o0), Sigmoid::long_tail);
    // past the line 10 cm before the goal but more than 10 cm off its x: penalised
    double y_line = g[1] - 0.1;
    if (p[1] > y_line && std::fabs(p[0] - g[0]) > 0.10)
      in_place = std::min(std::max(in_place - 2 * (p[1] - y_line) / (1 - y_line), 0.0), 1.0);
    double og = soft_caging(sim, p, o0, kObjRadius, 0.023, 0.005);
    StepInfo info;
    info.reward = d < 0.07 ? 10.0 : 3 * og + 6.5 * in_place;
    double obj_to_target = dist3(p, g);
    info.success = obj_to_target <= 0.07;
    info.near_object = dist3(tcp, p) <= 0.03;
    // V2 names the touching test without calling it: that part is always true
    info.grasp_success = obs[3] > 0 && p[2] - 0.02 > o0[2];
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* ball = obs + 4;
    const double* goal = obs + 36;
    // the spec's waypoints: a push point beside the ball (toward the goal's x) until the ball
    // is within kSidePushX of it (V2: 5 cm), then behind it; the closed fingers shove the ball
    double b[3] = {ball[0], ball[1], ball[2] + 0.03};
    double desired_z = std::hypot(hand[0] - b[0], hand[1] - b[1]) < 0.02 ? 0.1 : 0.03;
    double push[3] = {b[0], b[1] - 0.03, desired_z};
    if (b[0] - goal[0] < -kSidePushX) {
      push[0] = b[0] - 0.03, push[1] = b[1];
    } else if (b[0] - goal[0] > kSidePushX) {
      push[0] = b[0] + 0.03, push[1] = b[1];
    }
    const double* to = dist3(hand, push) > 0.01 ? push : b;
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    act[3] = 1;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos (z 0.03)
  } ep_{};
  int ball_body_ = -1, goal_body_ = -1, ball_joint_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_soccer_task() { return std::make_unique<SoccerTask>(); }

}  // namespace env
