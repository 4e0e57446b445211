// peg-insert-side-v2 (spec §2.8): pick the peg up and push its head into the side tunnel of the
// block. Decision on V2's quirk (spec §1.5): peg_head_pos_init is read, as in V2, before the peg
// is moved, i.e. the head of the peg resting at its XML position after the hand hold (about
// (-0.1, 0.6, 0.015)); it only sets the in-place margin, and keeping it keeps V2's reward scale.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kPegSpec = {
    "peg-insert-side", "peg_insert_side.xml", "sawyer_peg_insertion_side.xml", {0, 0.6, 0.2},
    6, {0.0f, 0.5f, 0.02f, -0.35f, 0.4f, -0.001f}, {0.2f, 0.7f, 0.02f, -0.25f, 0.7f, 0.001f},
    0.1, {-0.32, 0.4, 0.129}, {-0.22, 0.7, 0.131}};
// clang-format on

constexpr double kTargetRadius = 0.07;
// the target lies this far from the block position Q (6.6 cm inside the entrance)
constexpr double kTargetOffset[3] = {0.03, 0, 0.13};

// |D (a - b)| with D = diag(1, 2, 2): y and z errors count double
double scaled_dist(const double a[3], const double b[3]) {
  double dx = a[0] - b[0], dy = 2 * (a[1] - b[1]), dz = 2 * (a[2] - b[2]);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

class PegInsertSideTask : public Task {
 public:
  const TaskSpec& spec() const override { return kPegSpec; }

  void bind(const Sim& sim) override {
    peg_body_ = sim.body("peg");
    // the genuine scene's peg joint has no name: take the peg body's (free) joint
    peg_joint_ = sim.m->body_jntadr[peg_body_];
    if (sim.m->body_jntnum[peg_body_] != 1 || sim.m->jnt_type[peg_joint_] != mjJNT_FREE)
      util::fail("model file %s: body 'peg' needs exactly one free joint", sim.scene.c_str());
    head_site_ = sim.site("pegHead");
    grasp_site_ = sim.site("pegGrasp");
    box_body_ = sim.body("box");
    prism_zero_[0] = sim.site("bottom_right_corner_collision_box_1");
    prism_one_[0] = sim.site("top_left_corner_collision_box_1");
    prism_zero_[1] = sim.site("bottom_right_corner_collision_box_2");
    prism_one_[1] = sim.site("top_left_corner_collision_box_2");
  }

  void reset(Sim& sim, const double* vec) override {
    // V2 order: the head before the peg moves, then peg at v[0:3], block at Q = v[3:6]
    const double* head = sim.site_pos(head_site_);
    for (int k = 0; k < 3; ++k) {
      ep_.peg_head_init[k] = head[k];
      ep_.obj_init[k] = vec[k];
      sim.m->body_pos[3 * box_body_ + k] = vec[3 + k];
      target_[k] = vec[3 + k] + kTargetOffset[k];
    }
    sim.set_free_joint_pos(peg_joint_, vec);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the grasp site and its orientation as (x, y, z, w)
    const double* p = sim.site_pos(grasp_site_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    double q[4];  // (w, x, y, z)
    mju_mat2Quat(q, sim.d->site_xmat + 9 * grasp_site_);
    double s = q[0] < 0 ? -1.0 : 1.0;
    quat[0] = s * q[1], quat[1] = s * q[2], quat[2] = s * q[3], quat[3] = s * q[0];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    const double* head = sim.site_pos(head_site_);
    double tcp[3];
    sim.tcp_center(tcp);
    double tcp_to_obj = dist3(p, tcp);
    double obj_to_target = scaled_dist(head, target_);

    // in place: head near the target, times the two prisms in front of the face (below and
    // above the hole), which pull the head toward the hole's height
    double in_place = tolerance(obj_to_target, 0, kTargetRadius,
                                scaled_dist(ep_.peg_head_init, target_), Sigmoid::long_tail);
    double box1 = rect_prism_tol(head, sim.site_pos(prism_zero_[0]), sim.site_pos(prism_one_[0]));
    double box2 = rect_prism_tol(head, sim.site_pos(prism_zero_[1]), sim.site_pos(prism_one_[1]));
    in_place = hamacher(in_place, hamacher(box2, box1));

    // grasp: the base caging reward, or 1 once the peg is lifted in the closed fingers
    CagingParams cp{0.0075, 0.03, 0.01, 0.005, true, false};
    double grasp = gripper_caging(sim, act, p, ep_.obj_init, cp);
    bool lifted = tcp_to_obj < 0.08 && obs[3] > 0 && p[2] - 0.01 > ep_.obj_init[2];
    if (lifted) grasp = 1;

    StepInfo info;
    info.reward = hamacher(grasp, in_place);
    if (lifted) info.reward += 1 + 5 * in_place;
    if (obj_to_target <= kTargetRadius) info.reward = 10;
    info.success = obj_to_target <= kTargetRadius;
    info.near_object = tcp_to_obj <= 0.03;
    info.grasp_success = tcp_to_obj < 0.02 && obs[3] > 0 && p[2] - 0.01 > ep_.obj_init[2];
    info.grasp_reward = grasp;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  // Stateless, but not Meta-World's waypoints (those reach 0.82 within 150 steps): it hovers
  // lower, keeps the fingers open until the hand is down, waits for them to close (openness),
  // and then steers the peg itself (not the hand) onto the tunnel axis taken from the goal,
  // pushing in once aligned or once the head is already in the entrance.
  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* grasp = obs + 4;
    const double* goal = obs + 36;
    double openness = obs[3];
    double xy = std::hypot(hand[0] - grasp[0], hand[1] - grasp[1]);
    double dz = hand[2] - grasp[2];
    double to[3];  // hand target, or (last branch) grasp-site target
    bool steer_peg = false;
    if (xy > 0.04) {
      // hover 6 cm above the grasp site, fingers open
      to[0] = grasp[0], to[1] = grasp[1], to[2] = grasp[2] + 0.06;
      act[3] = -1;
    } else if (openness >= 0.4) {
      // not closed yet: go down (fingers open until the last 6 cm), then hold and close
      to[0] = grasp[0], to[1] = grasp[1], to[2] = dz > 0.03 ? grasp[2] : hand[2];
      act[3] = dz > 0.06 ? -1 : 1;
    } else if (dz > 0.05) {
      // closed above the peg (missed it): open again a little higher
      to[0] = grasp[0], to[1] = grasp[1], to[2] = grasp[2] + 0.05;
      act[3] = -1;
    } else {
      // holding it: the peg axis onto the tunnel axis (the goal's y, z; the grasp site is 1 cm
      // above the axis), 4 cm in front of the entrance until aligned, then all the way in
      double axis_y = goal[1], axis_z = goal[2] + 0.01;
      double entrance_x = goal[0] + 0.066;
      double head_x = grasp[0] - 0.13;
      double misalign = std::hypot(grasp[1] - axis_y, grasp[2] - axis_z);
      bool push_in = head_x < entrance_x + 0.005 || misalign <= 0.012;
      to[0] = push_in ? goal[0] - 0.2 : entrance_x + 0.13 + 0.04;
      to[1] = axis_y, to[2] = axis_z;
      steer_peg = true;
      act[3] = 1;
    }
    const double* from = steer_peg ? grasp : hand;
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - from[k]);
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];       // obj_init_pos: the peg body position v[0:3]
    double peg_head_init[3];  // pegHead before the peg is moved (V2)
  } ep_{};
  int peg_body_ = -1, peg_joint_ = -1, head_site_ = -1, grasp_site_ = -1, box_body_ = -1;
  int prism_zero_[2] = {-1, -1}, prism_one_[2] = {-1, -1};
};

}  // namespace

std::unique_ptr<Task> make_peg_insert_side_task() { return std::make_unique<PegInsertSideTask>(); }

}  // namespace env
