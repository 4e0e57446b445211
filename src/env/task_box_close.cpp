// box-close-v2 (MT50 spec P1.4): carry the lid by its grip bar onto the box. The lid starts
// 8 cm up and drops to the table at each reset; for start y beyond about 0.54 it is created
// inside the open fingers and kicked away (a V2 quirk our scene keeps; how often and how hard
// depends on the finger geometry).
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kBoxCloseSpec = {
    "box-close", "box_close.xml", "sawyer_box.xml", {0, 0.6f, 0.2f}, 6,
    {-0.05f, 0.5f, 0.02f, -0.1f, 0.7f, 0.133f}, {0.05f, 0.55f, 0.02f, 0.1f, 0.8f, 0.133f},
    0.25, {-0.1, 0.7, 0.133}, {0.1, 0.8, 0.133}};
// clang-format on

// the lid's flat quaternion (w, x, y, z) the reward compares against, unnormalised as V2
constexpr double kFlat[4] = {0.707, 0, 0, 0.707};

class BoxCloseTask : public Task {
 public:
  const TaskSpec& spec() const override { return kBoxCloseSpec; }

  void bind(const Sim& sim) override {
    box_body_ = sim.body("boxbody");
    lid_body_ = sim.body("boxbodytop");
    lid_joint_ = sim.m->body_jntadr[lid_body_];
    if (lid_joint_ < 0 || sim.m->jnt_type[lid_joint_] != mjJNT_FREE)
      util::fail("model file %s: body 'boxbodytop' has no free joint", sim.scene.c_str());
    top_body_ = sim.body("top_link");
  }

  void reset(Sim& sim, const double* vec) override {
    // the box at the goal's (x, y) on its own height; the lid at (v0, v1, init_config's float32
    // 0.02) with its orientation kept, so top_link starts at 0.095 and drops
    double box_z = sim.body_pos(box_body_)[2];
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1], ep_.obj_init[2] = (double)0.02f;
    for (int k = 0; k < 3; ++k) target_[k] = vec[3 + k];
    sim.m->body_pos[3 * box_body_ + 0] = target_[0];
    sim.m->body_pos[3 * box_body_ + 1] = target_[1];
    sim.m->body_pos[3 * box_body_ + 2] = box_z;
    sim.set_free_joint_pos(lid_joint_, ep_.obj_init);
    sim.forward();
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* p = sim.body_pos(top_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    const double* q = sim.d->xquat + 4 * top_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    (void)sim;
    const double* hand = obs;
    double lid[3] = {obs[4], obs[5], obs[6] + 0.02};
    double grab = (std::min(std::max(act[3], -1.0), 1.0) + 1) / 2;
    double qd[4];
    for (int k = 0; k < 4; ++k) qd[k] = obs[7 + k] - kFlat[k];
    double qn = std::sqrt(qd[0] * qd[0] + qd[1] * qd[1] + qd[2] * qd[2] + qd[3] * qd[3]);
    double quat = std::max(1 - qn / 0.2, 0.0);

    // the hand above a funnel around the lid, then near it
    double rho = dist_xy(hand, lid);
    double floor = rho <= 0.02 ? 0.0 : 0.04 * std::log(rho - 0.02) + 0.4;
    double above =
        hand[2] >= floor ? 1.0 : tolerance(floor - hand[2], 0, 0.01, floor / 2, Sigmoid::long_tail);
    double near = tolerance(dist3(hand, lid), 0, 0.02, 0.5, Sigmoid::long_tail);
    double ready = hamacher(above, near);
    // placed: lifted a little, and near the goal with height counting 3x
    double e[3] = {target_[0] - lid[0], target_[1] - lid[1], 3 * (target_[2] - lid[2])};
    double placed = 0.2 * (lid[2] > 0.04 ? 1.0 : 0.0) +
                    0.8 * tolerance(norm3(e), 0, 0.05, 0.25, Sigmoid::long_tail);

    bool success = dist3(obs + 4, target_) < 0.08;
    double r = 2 * hamacher(grab, ready) + 8 * placed;
    if (success) r = 10;
    // the quaternion term scales everything, the success value included
    r *= quat;

    StepInfo info;
    info.reward = r;
    info.success = success;
    info.near_object = ready;
    info.grasp_success = grab >= 0.5;
    info.grasp_reward = grab;
    info.in_place_reward = placed;
    info.obj_to_target = 0;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    double lid[3] = {obs[4], obs[5], obs[6] + 0.02};
    double xy = std::hypot(hand[0] - lid[0], hand[1] - lid[1]);
    bool down = std::fabs(hand[2] - lid[2]) <= 0.05;
    // once down at the handle, closing fingers may shove the hand sideways: allow 3 cm there
    // (with 1 cm the genuine hand kept reopening and starting over)
    const double xy_tol = down ? 0.03 : 0.01;
    // over the lid, down with the fingers open around the handle, close, lift, carry. Meta-World's
    // policy closes from the start and wedges the closed fingers down the handle plate, which
    // takes about 40 steps (0.70 success within 150 steps on the genuine scene)
    double to[3];
    if (xy > xy_tol) {
      to[0] = lid[0], to[1] = lid[1], to[2] = 0.2;
    } else if (!down) {
      to[0] = lid[0], to[1] = lid[1], to[2] = lid[2];  // the mocap floor stops the hand
    } else if (obs[3] > 0.5 && hand[2] < 0.1) {
      to[0] = hand[0], to[1] = hand[1], to[2] = hand[2];  // wait for the fingers to close
    } else if (std::fabs(hand[2] - 0.15) > 0.04) {
      to[0] = hand[0], to[1] = hand[1], to[2] = 0.15;
    } else {
      to[0] = obs[36], to[1] = obs[37], to[2] = 0.15;
    }
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    act[3] = (xy > xy_tol || !down) ? -1.0 : 1.0;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos: (v0, v1, 0.02)
  } ep_{};
  int box_body_ = -1, lid_body_ = -1, lid_joint_ = -1, top_body_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_box_close_task() { return std::make_unique<BoxCloseTask>(); }

}  // namespace env
