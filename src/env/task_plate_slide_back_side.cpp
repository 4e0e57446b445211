// plate-slide-back-side-v2 (MT50 spec P4.1): drag the plate in +x out of the cage's mouth to a
// goal on the table, the closed fingers pressing on its top. The scene is plate-slide-side's (the
// genuine tasks share one scene too; Meta-World's code calls the cage a cabinet).
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kPlateSlideBackSideSpec = {
    "plate-slide-back-side", "plate_slide_side.xml", "sawyer_plate_slide_sideway.xml",
    {0, 0.6, 0.2}, 6, {-0.25f, 0.6f, 0.0f, -0.05f, 0.6f, 0.015f},
    {-0.25f, 0.6f, 0.0f, 0.15f, 0.6f, 0.015f}, 0, {-0.05, 0.6, 0.015}, {0.15, 0.6, 0.015}};
// clang-format on

class PlateSlideBackSideTask : public Task {
 public:
  const TaskSpec& spec() const override { return kPlateSlideBackSideSpec; }

  void bind(const Sim& sim) override {
    puck_geom_ = sim.geom("puck");
    cabinet_body_ = sim.body("puck_goal");
    slide_x_ = sim.joint("goal_slidex");
    slide_y_ = sim.joint("goal_slidey");
  }

  void reset(Sim& sim, const double* vec) override {
    // obj_init_pos is the cabinet's position v[0:3] (what the reward margins use), not the
    // plate's; the plate starts at (-0.15, 0.6), 2 cm inside the cabinet's mouth
    for (int k = 0; k < 3; ++k) {
      ep_.obj_init[k] = vec[k];
      target_[k] = vec[3 + k];
      sim.m->body_pos[3 * cabinet_body_ + k] = vec[k];
    }
    sim.set_joint_qpos(slide_x_, -0.15);
    sim.set_joint_qpos(slide_y_, 0.0);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the plate geom's position and orientation (x, y, z, w)
    const double* p = sim.geom_pos(puck_geom_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(puck_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(tcp, p);
    double in_place =
        tolerance(obj_to_target, 0, 0.05, dist3(ep_.obj_init, target_) - 0.05, Sigmoid::long_tail);
    double reach = tolerance(tcp_to_obj, 0, 0.05, dist3(sim.init_tcp, ep_.obj_init) - 0.05,
                             Sigmoid::long_tail);
    // reaching; with the fingertips down at the plate: pushing; 10 within 0.05 of the goal
    double r = 1.5 * reach;
    if (tcp[2] <= 0.03 && tcp_to_obj < 0.07) r = 2 + 7 * in_place;
    if (obj_to_target < 0.05) r = 10;
    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.07;
    info.near_object = tcp_to_obj <= 0.03;
    info.grasp_success = 0;
    info.grasp_reward = reach;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* plate = obs + 4;
    double aim[3] = {plate[0] + 0.023, plate[1], plate[2] + 0.025};
    // over the plate's +x half, down onto it (the hand cannot reach the aim's z: 4 cm is near
    // enough), then drag it in +x holding y 0.6; the gripper stays closed
    double to[3];
    if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.01) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.07;
    } else if (std::fabs(hand[2] - aim[2]) > 0.04) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2];
    } else {
      to[0] = hand[0] + 0.1, to[1] = 0.6, to[2] = hand[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 10 * (to[k] - hand[k]);
    act[3] = 1;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos: the cabinet's position
  } ep_{};
  int puck_geom_ = -1, cabinet_body_ = -1, slide_x_ = -1, slide_y_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_plate_slide_back_side_task() {
  return std::make_unique<PlateSlideBackSideTask>();
}

}  // namespace env
