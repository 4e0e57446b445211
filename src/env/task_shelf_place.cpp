// shelf-place-v2 (MT50 spec P4.8): pick the block up, lift it above the shelf's board and carry
// it in +y onto the board.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kShelfPlaceSpec = {
    "shelf-place", "shelf_place.xml", "sawyer_shelf_placing.xml", {0, 0.6, 0.2},
    6, {-0.1f, 0.5f, 0.019f, -0.1f, 0.8f, 0.299f}, {0.1f, 0.6f, 0.021f, 0.1f, 0.9f, 0.301f},
    0.1, {-0.1, 0.8, 0.299}, {0.1, 0.9, 0.301}};
// clang-format on

class ShelfPlaceTask : public Task {
 public:
  const TaskSpec& spec() const override { return kShelfPlaceSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_joint_ = sim.joint("objjoint");
    obj_geom_ = sim.geom("objGeom");
    shelf_body_ = sim.body("shelf");
    goal_site_ = sim.site("goal");
  }

  void reset(Sim& sim, const double* vec) override {
    // the shelf to (v3, v4, v5 - 0.3); the target is the goal site's model offset plus that
    // position; the block at v[0:2] keeps its resting z (v2 unused)
    double z_rest = sim.body_pos(obj_body_)[2];
    const double shelf[3] = {vec[3], vec[4], vec[5] - 0.3};
    for (int k = 0; k < 3; ++k) {
      sim.m->body_pos[3 * shelf_body_ + k] = shelf[k];
      target_[k] = shelf[k] + sim.m->site_pos[3 * goal_site_ + k];
    }
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1], ep_.obj_init[2] = z_rest;
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the block's body position, the objGeom orientation (x, y, z, w)
    const double* p = sim.body_pos(obj_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(obj_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    const double* g = target_;
    const double* o0 = ep_.obj_init;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, g);
    double tcp_to_obj = dist3(tcp, p);
    double in_place = tolerance(obj_to_target, 0, 0.05, dist3(o0, g), Sigmoid::long_tail);
    CagingParams cp{0.02, 0.05, 0.01, 0.01, false, false};
    double og = gripper_caging(sim, act, p, o0, cp);
    double r = hamacher(og, in_place);
    // the penalties on in_place come after R is formed: they change only the bonus below
    bool below_board = p[2] > 0 && p[2] < 0.24 && p[0] > g[0] - 0.15 && p[0] < g[0] + 0.15;
    if (below_board && p[1] > g[1] - 0.15 && p[1] < g[1]) {
      double pen = hamacher((p[1] - (g[1] - 0.15)) / 0.15, (0.24 - p[2]) / 0.24);
      in_place = std::min(std::max(in_place - pen, 0.0), 1.0);
    }
    if (below_board && p[1] > g[1]) in_place = 0;
    if (tcp_to_obj < 0.025 && obs[3] > 0 && p[2] - 0.01 > o0[2]) r += 1 + 5 * in_place;
    if (obj_to_target < 0.05) r = 10;
    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.07;
    info.near_object = tcp_to_obj <= 0.03;
    // V2 names the touching test without calling it: that part is always true
    info.grasp_success = obs[3] > 0 && p[2] - 0.02 > o0[2];
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* block = obs + 4;
    double b[3] = {block[0] - 0.005, block[1], block[2] + 0.015};
    double shelf_x = obs[36];
    double xy = std::hypot(hand[0] - b[0], hand[1] - b[1]);
    // over the block, down to it, grasp; line up with the shelf in x at height 0.3, lift to
    // 0.3, then carry it forward (+y) onto the board
    double to[3];
    if (xy > 0.04) {
      to[0] = b[0], to[1] = b[1], to[2] = b[2] + 0.3;
    } else if (std::fabs(hand[2] - b[2]) > 0.04) {
      to[0] = b[0], to[1] = b[1], to[2] = b[2];
    } else if (std::fabs(hand[0] - shelf_x) > 0.02) {
      to[0] = shelf_x, to[1] = hand[1], to[2] = 0.3;
    } else if (hand[2] < 0.30) {
      to[0] = hand[0], to[1] = hand[1], to[2] = hand[2] + 0.30;
    } else {
      to[0] = hand[0], to[1] = hand[1] + 0.05, to[2] = hand[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    bool away = std::hypot(hand[0] - block[0], hand[1] - block[1]) > 0.04 ||
                std::fabs(hand[2] - block[2]) > 0.15;
    act[3] = away ? -1.0 : 0.7;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos (the resting z)
  } ep_{};
  int obj_body_ = -1, obj_joint_ = -1, obj_geom_ = -1, shelf_body_ = -1, goal_site_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_shelf_place_task() { return std::make_unique<ShelfPlaceTask>(); }

}  // namespace env
