// The plate-slide family of MT50 part 3 on the shared plate and cage (models/objects/puck.xml,
// puck_goal.xml): plate-slide-v2 (P3.8: slide the plate into the cage), plate-slide-side-v2
// (P3.9: into the cage turned toward +x) and plate-slide-back-v2 (P3.10: out of the cage toward
// the robot). Only the placement, the reward's shape and the experts differ.
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"

namespace env {

namespace {

// hand_init_pos is stored as float32 in V2 (0.6000000238, 0.2000000030)
// clang-format off
const TaskSpec kPlateSlideSpec = {
    "plate-slide", "plate_slide.xml", "sawyer_plate_slide.xml", {0, 0.6000000238, 0.2000000030},
    6, {0.0f, 0.6f, 0.0f, -0.1f, 0.85f, 0.0f}, {0.0f, 0.6f, 0.0f, 0.1f, 0.9f, 0.0f},
    0.0, {-0.1, 0.85, 0.0}, {0.1, 0.9, 0.0}};
// clang-format on

// clang-format off
const TaskSpec kPlateSlideSideSpec = {
    "plate-slide-side", "plate_slide_side.xml", "sawyer_plate_slide_sideway.xml",
    {0, 0.6000000238, 0.2000000030},
    6, {0.0f, 0.6f, 0.0f, -0.3f, 0.54f, 0.0f}, {0.0f, 0.6f, 0.0f, -0.25f, 0.66f, 0.0f},
    0.0, {-0.3, 0.54, 0.0}, {-0.25, 0.66, 0.0}};
// clang-format on

// clang-format off
const TaskSpec kPlateSlideBackSpec = {
    "plate-slide-back", "plate_slide.xml", "sawyer_plate_slide.xml",
    {0, 0.6000000238, 0.2000000030},
    6, {0.0f, 0.85f, 0.0f, -0.1f, 0.6f, 0.015f}, {0.0f, 0.85f, 0.0f, 0.1f, 0.6f, 0.015f},
    0.0, {-0.1, 0.6, 0.015}, {0.1, 0.6, 0.015}};
// clang-format on

enum class Variant { slide, side, back };

class PlateSlideTask : public Task {
 public:
  explicit PlateSlideTask(Variant v) : variant_(v) {}

  const TaskSpec& spec() const override {
    return variant_ == Variant::slide  ? kPlateSlideSpec
           : variant_ == Variant::side ? kPlateSlideSideSpec
                                       : kPlateSlideBackSpec;
  }

  void bind(const Sim& sim) override {
    cage_body_ = sim.body("puck_goal");
    slide_x_ = sim.joint("goal_slidex");
    slide_y_ = sim.joint("goal_slidey");
    plate_geom_ = sim.geom("puck");
  }

  void reset(Sim& sim, const double* vec) override {
    // obj_init_pos = v[0:3] with z 0 (not the plate's height, as V2; the margins use it). Slide
    // and side: the target v[3:6], the cage there, the plate at the slides' zero. Back: the cage
    // at v[0:3] (its fixed position), the plate 15 cm into its mouth
    for (int k = 0; k < 3; ++k) ep_.obj_init[k] = vec[k], target_[k] = vec[3 + k];
    const double* cage = variant_ == Variant::back ? ep_.obj_init : target_;
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * cage_body_ + k] = cage[k];
    // V2 leaves the slide velocities as mj_resetData left them (zero); set_joint_qpos zeroes them
    sim.set_joint_qpos(slide_x_, 0.0);
    sim.set_joint_qpos(slide_y_, variant_ == Variant::back ? 0.15 : 0.0);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* p = sim.geom_pos(plate_geom_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    sim.geom_quat_xyzw(plate_geom_, quat);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)act;
    const double* p = obs + 4;
    double tcp[3];
    sim.tcp_center(tcp);
    double obj_to_target = dist3(p, target_);
    double tcp_to_obj = dist3(tcp, p);
    double r, reach, in_place;
    if (variant_ == Variant::slide) {
      // R = 8 H(reach, in_place)
      in_place =
          tolerance(obj_to_target, 0, 0.05, dist3(ep_.obj_init, target_), Sigmoid::long_tail);
      reach = tolerance(tcp_to_obj, 0, 0.05, dist3(sim.init_tcp, ep_.obj_init), Sigmoid::long_tail);
      r = 8.0 * hamacher(reach, in_place);
    } else {
      // margins 5 cm shorter; reaching alone pays 1.5 x, the hand low at the plate 2 + 7 x
      in_place = tolerance(obj_to_target, 0, 0.05, dist3(ep_.obj_init, target_) - 0.05,
                           Sigmoid::long_tail);
      reach = tolerance(tcp_to_obj, 0, 0.05, dist3(sim.init_tcp, ep_.obj_init) - 0.05,
                        Sigmoid::long_tail);
      r = 1.5 * reach;
      if (tcp[2] <= 0.03 && tcp_to_obj < 0.07) r = 2 + 7 * in_place;
    }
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
    const double* p = obs + 4;
    double to[3];
    double gain = 10.0;
    act[3] = -1.0;
    if (variant_ == Variant::slide) {
      // above a point on the plate's near edge, down onto it, then drag it to the goal's x at
      // the cage's back (the open left finger on the plate)
      double aim[3] = {p[0], p[1] - 0.055, p[2] + 0.03};
      if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.03) {
        to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.1;
      } else if (std::fabs(hand[2] - aim[2]) > 0.04) {
        to[0] = aim[0], to[1] = aim[1], to[2] = aim[2];
      } else {
        to[0] = obs[36], to[1] = 0.9, to[2] = aim[2];
      }
    } else if (variant_ == Variant::side) {
      // beside the plate's +x edge, down, then push it -x with the closed fingers (past the
      // slide's soft limit where the goal needs it; the goal is never read)
      gain = 25.0;
      act[3] = 1.0;
      double aim[3] = {p[0] + 0.07, p[1], p[2] - 0.005};
      if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.04) {
        to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.1;
      } else if (std::fabs(hand[2] - aim[2]) > 0.04) {
        to[0] = aim[0], to[1] = aim[1], to[2] = aim[2];
      } else if (hand[0] > -0.2) {
        to[0] = hand[0] - 0.1, to[1] = 0.6, to[2] = hand[2];
      } else {
        to[0] = aim[0] - 0.1, to[1] = aim[1], to[2] = aim[2];
      }
    } else {
      // behind the plate's near edge, down, drag it out of the cage toward the robot, then
      // sweep it in x to the goal
      // (V2's policy re-aims above once 1 cm off; ours allows 2 cm, as our open finger lands
      // on the plate and pushes the hand back a little)
      double aim[3] = {p[0], p[1] - 0.065, p[2] + 0.025};
      if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) > 0.02) {
        to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] + 0.1;
      } else if (std::fabs(hand[2] - aim[2]) > 0.04) {
        to[0] = aim[0], to[1] = aim[1], to[2] = aim[2];
      } else if (hand[1] > 0.7) {
        to[0] = hand[0], to[1] = hand[1] - 0.1, to[2] = hand[2];
      } else if (hand[1] > 0.6) {
        to[0] = 0.15, to[1] = 0.55, to[2] = hand[2];
      } else {
        to[0] = hand[0] - 0.1, to[1] = 0.55, to[2] = hand[2];
      }
    }
    for (int k = 0; k < 3; ++k) act[k] = gain * (to[k] - hand[k]);
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos = v[0:3]
  } ep_{};
  Variant variant_;
  int cage_body_ = -1, slide_x_ = -1, slide_y_ = -1, plate_geom_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_plate_slide_task() {
  return std::make_unique<PlateSlideTask>(Variant::slide);
}
std::unique_ptr<Task> make_plate_slide_side_task() {
  return std::make_unique<PlateSlideTask>(Variant::side);
}
std::unique_ptr<Task> make_plate_slide_back_task() {
  return std::make_unique<PlateSlideTask>(Variant::back);
}

}  // namespace env
