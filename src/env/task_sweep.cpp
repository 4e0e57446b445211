// sweep-v2 and sweep-into-v2 (MT50 spec P4.10, P4.9): push a block across the table with the
// fingers, scored with the tolerance caging C' (P4.0.2). sweep: 0.4-0.6 m in +x on the standard
// table; sweep-into: over the pocket of the raised table (XY distance only).
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_soft_caging.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kSweepSpec = {
    "sweep", "sweep.xml", "sawyer_sweep_v2.xml", {0, 0.6, 0.2},
    3, {-0.1f, 0.6f, 0.02f}, {0.1f, 0.7f, 0.02f},
    0, {0.49, 0.6, 0.0}, {0.51, 0.7, 0.02}};
// clang-format on

// clang-format off
const TaskSpec kSweepIntoSpec = {
    "sweep-into", "sweep_into.xml", "sawyer_table_with_hole.xml", {0, 0.6, 0.2},
    6, {-0.1f, 0.6f, 0.02f, -0.001f, 0.8399f, 0.0199f},
    {0.1f, 0.7f, 0.02f, 0.001f, 0.8401f, 0.0201f},
    0.15, {-0.001, 0.8399, 0.0199}, {0.001, 0.8401, 0.0201}};
// clang-format on

class SweepTask : public Task {
 public:
  const TaskSpec& spec() const override { return kSweepSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_geom_ = sim.geom("objGeom");
    // V2's free joint here has no name
    obj_joint_ = sim.m->body_jntadr[obj_body_];
    if (obj_joint_ < 0) util::fail("%s: body obj has no joint", sim.scene.c_str());
  }

  void reset(Sim& sim, const double* vec) override {
    // goal (0.5, v1, 0.01); the body origin (the cube's bottom) to z 0.02: the cube drops 2 cm
    // after every reset, as in V2
    target_[0] = 0.5, target_[1] = vec[1], target_[2] = 0.01;
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1], ep_.obj_init[2] = 0.02;
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the body origin (bottom-face centre) and body quaternion (w, x, y, z)
    const double* p = sim.body_pos(obj_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    const double* q = sim.d->xquat + 4 * obj_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double in_place =
        tolerance(obj_to_target, 0, 0.05, dist3(ep_.obj_init, target_), Sigmoid::long_tail);
    double og = soft_caging(sim, p, ep_.obj_init, 0.02, 0.03, 0.005);
    StepInfo info;
    info.reward = obj_to_target < 0.05 ? 10.0 : 2 * og + 6 * hamacher(og, in_place);
    info.success = obj_to_target <= 0.05;
    info.near_object = dist3(p, tcp) <= 0.03;
    info.grasp_success = obs[3] > 0 && touching_both_pads(sim, obj_geom_);
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* block = obs + 4;
    const double* goal = obs + 36;
    double c[3] = {block[0], block[1], block[2] + 0.015};
    double xy = std::hypot(hand[0] - c[0], hand[1] - c[1]);
    // over the block, down around it, then carry it toward the goal at hand height ~0.11
    double to[3] = {goal[0], goal[1], goal[2] + 0.1};
    if (hand[0] < 0.2 && xy > 0.04) {
      to[0] = c[0], to[1] = c[1], to[2] = c[2] + 0.3;
    } else if (hand[0] < 0.2 && std::fabs(hand[2] - c[2]) > 0.04) {
      to[0] = c[0], to[1] = c[1], to[2] = c[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    // hold while carrying; let go past x 0.4 so the block slides the rest of the way
    bool away = std::hypot(hand[0] - block[0], hand[1] - block[1]) > 0.04 ||
                std::fabs(hand[2] - block[2]) > 0.15;
    act[3] = away ? -1.0 : (block[0] < 0.4 ? 0.7 : -1.0);
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos (z 0.02)
  } ep_{};
  int obj_body_ = -1, obj_joint_ = -1, obj_geom_ = -1;
};

class SweepIntoTask : public Task {
 public:
  const TaskSpec& spec() const override { return kSweepIntoSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_joint_ = sim.joint("objjoint");
    obj_geom_ = sim.geom("objGeom");
  }

  void reset(Sim& sim, const double* vec) override {
    // the fixed goal (the pocket centre, 2 cm above its floor); the goal half of the vector is
    // drawn but unused, as in V2; the block at v[0:2] keeps its resting z
    target_[0] = 0, target_[1] = 0.84, target_[2] = 0.02;
    double z_rest = sim.body_pos(obj_body_)[2];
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
    (void)act;
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    // the goal at the block's own height: an XY distance
    const double g[3] = {target_[0], target_[1], p[2]};
    double obj_to_target = dist3(p, g);
    double in_place = tolerance(obj_to_target, 0, 0.05, dist3(ep_.obj_init, g), Sigmoid::long_tail);
    double og = soft_caging(sim, p, ep_.obj_init, 0.02, 0.025, 0.01);
    StepInfo info;
    info.reward = obj_to_target < 0.05 ? 10.0 : 2 * og + 6 * hamacher(og, in_place);
    info.success = obj_to_target <= 0.05;
    info.near_object = dist3(p, tcp) <= 0.03;
    info.grasp_success = obs[3] > 0 && touching_both_pads(sim, obj_geom_);
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* block = obs + 4;
    const double* goal = obs + 36;
    // the hand's spot: the fingertips at the block's centre height, just clear of the table
    // top (lower, they drag on it and the hand drifts off the block)
    double c[3] = {block[0] - 0.005, block[1], block[2] + 0.03};
    double xy = std::hypot(hand[0] - c[0], hand[1] - c[1]);
    double dz = std::fabs(hand[2] - c[2]);
    // over the block (centred within 1.5 cm before going down), down around it, then push
    // it: the hand moves by the block's error to the pocket centre, which corrects for the
    // block's offset in the fingers; a block lost from the fingers is approached again
    bool down = dz <= 0.015;
    double to[3];
    double gain = 25;
    if (down && xy <= 0.025 && obs[3] > 0.6) {
      to[0] = c[0], to[1] = c[1], to[2] = c[2];  // wait for the fingers to close on it
    } else if (down && xy <= 0.025) {
      gain = 10;
      to[0] = hand[0] + goal[0] - block[0], to[1] = hand[1] + goal[1] - block[1], to[2] = c[2];
    } else if (down || xy > 0.015) {
      to[0] = c[0], to[1] = c[1], to[2] = std::max(hand[2], c[2] + 0.1);
    } else {
      to[0] = c[0], to[1] = c[1], to[2] = c[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = gain * (to[k] - hand[k]);
    // close only once down around the block (V2's policy closes already within 0.15 of its
    // height, so with a block right under the start the fingers land on top of it)
    bool away = xy > 0.025 || std::fabs(hand[2] - block[2]) > 0.05;
    act[3] = away ? -1.0 : 0.7;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos (the resting z)
  } ep_{};
  int obj_body_ = -1, obj_joint_ = -1, obj_geom_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_sweep_task() { return std::make_unique<SweepTask>(); }
std::unique_ptr<Task> make_sweep_into_task() { return std::make_unique<SweepIntoTask>(); }

}  // namespace env
