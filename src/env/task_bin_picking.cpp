// bin-picking-v2 (MT50 spec P1.3): carry the cube from bin A into bin B. Its mocap floor is
// z 0.07, 2 cm above everyone else's.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

TaskSpec make_spec() {
  TaskSpec s = {"bin-picking",
                "bin_picking.xml",
                "sawyer_bin_picking.xml",
                {0, 0.6, 0.2},
                6,
                {-0.21f, 0.65f, 0.02f, 0.1199f, 0.699f, -0.001f},
                {-0.03f, 0.75f, 0.02f, 0.1201f, 0.701f, 0.001f},
                0,
                {0.1199, 0.699, -0.001},
                {0.1201, 0.701, 0.001}};
  s.mocap_low[2] = 0.07;
  return s;
}
const TaskSpec kBinPickingSpec = make_spec();

// bin B's aim of the expert (a constant, not read from the observation)
constexpr double kBinAim[3] = {0.12, 0.7, 0.02};

// the two funnels of the "above the floor" term: 0.02 ln(r - 0.03) + 0.2 beyond 3 cm
double funnel(double r) { return r > 0.03 ? 0.02 * std::log(r - 0.03) + 0.2 : 0.0; }

class BinPickingTask : public Task {
 public:
  const TaskSpec& spec() const override { return kBinPickingSpec; }

  void bind(const Sim& sim) override {
    obj_body_ = sim.body("obj");
    obj_joint_ = sim.m->body_jntadr[obj_body_];
    if (obj_joint_ < 0 || sim.m->jnt_type[obj_joint_] != mjJNT_FREE)
      util::fail("model file %s: body 'obj' has no free joint", sim.scene.c_str());
    goal_body_ = sim.body("bin_goal");
  }

  void reset(Sim& sim, const double* vec) override {
    // the cube keeps the height it dropped to during the hand reset; only v0, v1 are used
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1];
    ep_.obj_init[2] = sim.body_pos(obj_body_)[2];
    sim.set_free_joint_pos(obj_joint_, ep_.obj_init);
    sim.forward();
    // the target is bin B's origin, on the table plane (V2 holds a live view of a static body)
    for (int k = 0; k < 3; ++k) target_[k] = sim.body_pos(goal_body_)[k];
    // the in-place margin is taken at the first reward evaluation (V2 clears it at reset)
    ep_.in_place_margin = -1;
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* p = sim.body_pos(obj_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    const double* q = sim.d->xquat + 4 * obj_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* hand = obs;
    const double* p = obs + 4;
    const double* o0 = ep_.obj_init;
    double obj_to_target = dist3(p, target_);
    if (ep_.in_place_margin < 0) ep_.in_place_margin = obj_to_target;
    double in_place = tolerance(obj_to_target, 0, 0.05, ep_.in_place_margin, Sigmoid::long_tail);

    // the hand should stay above two funnels, around the start and around the goal
    double floor = std::min(funnel(dist_xy(hand, o0)), funnel(dist_xy(hand, target_)));
    double above = hand[2] >= floor ? 1.0
                                    : tolerance(std::max(floor - hand[2], 0.0), 0, 0.01, 0.05,
                                                Sigmoid::long_tail);
    CagingParams cp{0.015, 0.05, 0.01, 0.01, true, false, 0.7};
    double og = gripper_caging(sim, act, p, o0, cp);
    double r = hamacher(og, in_place);

    // near uses the hand body, not the tcp
    bool near = dist3(p, hand) < 0.04;
    bool pinched = obs[3] < 0.43;
    bool lifted = p[2] - 0.02 > o0[2];
    bool grasped = near && lifted && !pinched;
    if (grasped) r += 1 + 5 * hamacher(above, in_place);
    if (obj_to_target < 0.05) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = obj_to_target <= 0.05;
    info.near_object = near;
    info.grasp_success = grasped;
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = obj_to_target;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    // the grip point 3 cm above the cube centre, y kept 2.5 cm off bin A's walls (closing the
    // fingers then drags the cube away from a wall)
    double c[3] = {obs[4], std::min(std::max(obs[5], 0.675), 0.725), obs[6] + 0.03};
    double xy = std::hypot(hand[0] - c[0], hand[1] - c[1]);
    double to_bin = std::hypot(hand[0] - kBinAim[0], hand[1] - kBinAim[1]);
    // held: the fingers closed on the cube (open 0.47 around it), the cube in the hand's span;
    // Meta-World's policy waits to be within 1 cm of the grip height instead, which the hand
    // (stopped by the 0.07 mocap floor, 1-1.5 cm above it) reaches only by chance
    bool held = xy <= 0.02 && obs[3] < 0.55 && std::fabs(hand[2] - c[2]) < 0.03;
    double to[3];
    if (held && to_bin <= 0.02) {
      // over bin B: straight down (the mocap floor stops the hand with the cube low enough)
      to[0] = kBinAim[0], to[1] = kBinAim[1], to[2] = kBinAim[2];
    } else if (xy > 0.02) {
      to[0] = c[0], to[1] = c[1], to[2] = c[2] + 0.15;
    } else if (!held) {
      to[0] = c[0], to[1] = c[1], to[2] = c[2];  // down to it, closing from 2 cm above
    } else if (hand[2] < 0.11) {
      // lift clear of the walls (the held cube hangs about 4 cm below the hand)
      to[0] = hand[0], to[1] = hand[1], to[2] = hand[2] + 0.1;
    } else {
      to[0] = kBinAim[0], to[1] = kBinAim[1], to[2] = 0.15;
    }
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    act[3] = (xy > 0.02 || (!held && std::fabs(hand[2] - c[2]) > 0.02)) ? -1 : 0.6;
  }

  EpisodeState episode_state() override {
    return {reinterpret_cast<double*>(&ep_), (int)(sizeof(ep_) / sizeof(double))};
  }

 private:
  struct Episode {
    double obj_init[3];      // obj_init_pos: (v0, v1, the cube's height after the hand reset)
    double in_place_margin;  // |p - g| at the first evaluation (-1 until then)
  } ep_{};
  int obj_body_ = -1, obj_joint_ = -1, goal_body_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_bin_picking_task() { return std::make_unique<BinPickingTask>(); }

}  // namespace env
