// assembly-v2 (MT50 spec P1.1): pick the wrench up by its handle and thread its ring onto the
// peg. Success and in-place track the ring centre; the observation and the grab term the handle.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kAssemblySpec = {
    "assembly", "assembly_peg.xml", "sawyer_assembly_peg.xml", {0, 0.6f, 0.2f}, 6,
    {0, 0.6f, 0.02f, -0.1f, 0.75f, 0.1f}, {0, 0.6f, 0.02f, 0.1f, 0.85f, 0.1f},
    0.1, {-0.1, 0.75, 0.1}, {0.1, 0.85, 0.1}};
// clang-format on

// the wrench's resting quaternion (w, x, y, z) the reward compares against, unnormalised as V2
constexpr double kUpright[4] = {0.707, 0, 0, 0.707};

class AssemblyTask : public Task {
 public:
  const TaskSpec& spec() const override { return kAssemblySpec; }

  void bind(const Sim& sim) override {
    nut_body_ = sim.body("RoundNut");
    nut_joint_ = sim.m->body_jntadr[nut_body_];
    if (nut_joint_ < 0 || sim.m->jnt_type[nut_joint_] != mjJNT_FREE)
      util::fail("model file %s: body 'RoundNut' has no free joint", sim.scene.c_str());
    ring_site_ = sim.site("RoundNut");
    handle_site_ = sim.site("RoundNut-8");
    peg_body_ = sim.body("peg");
  }

  void reset(Sim& sim, const double* vec) override {
    // the ring centre at v[0:3] (orientation kept), then forward; the goal is v[3:6]
    for (int k = 0; k < 3; ++k) {
      ep_.obj_init[k] = vec[k];
      target_[k] = vec[3 + k];
    }
    sim.set_free_joint_pos(nut_joint_, ep_.obj_init);
    sim.forward();
    // the peg's top at the target, moved after that forward as V2 does (unobserved; physics
    // sees it from the next step). V2 also writes the target into the pegTop site's local
    // offset, a cosmetic double offset we leave out
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * peg_body_ + k] = target_[k];
    sim.m->body_pos[3 * peg_body_ + 2] -= 0.05;
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    // the handle centre; the wrench body's quaternion (w, x, y, z)
    const double* p = sim.site_pos(handle_site_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    const double* q = sim.d->xquat + 4 * nut_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* hand = obs;
    const double* c = sim.site_pos(ring_site_);
    double e[3] = {target_[0] - c[0], target_[1] - c[1], target_[2] - c[2]};
    double rho = std::hypot(e[0], e[1]);
    bool ok = rho < 0.02 && e[2] > 0;

    // the handle point, its x snapped to the hand's within half the handle length
    double w[3] = {obs[4], obs[5], obs[6]};
    if (std::fabs(w[0] - hand[0]) < 0.01) w[0] = hand[0];
    // stored (w, x, y, z) numbers against (0.707, 0, 0, 0.707), no sign handling
    double qd[4];
    for (int k = 0; k < 4; ++k) qd[k] = obs[7 + k] - kUpright[k];
    double qn = std::sqrt(qd[0] * qd[0] + qd[1] * qd[1] + qd[2] * qd[2] + qd[3] * qd[3]);
    double quat = std::max(1 - qn / 0.4, 0.0);
    // o0 is the initial ring centre, 13 cm from the handle point the grab term reads
    CagingParams cp{0.015, 0.02, 0.01, 0.01, false, true};
    double grab = gripper_caging(sim, act, w, ep_.obj_init, cp);

    // in place: a funnel over the peg, 3x weight on height
    double tau = ok ? 0.02 : 0.01;
    double zstar = rho <= tau ? 0.0 : 0.02 * std::log(rho - tau) + 0.2;
    double dz = 3 * (zstar - c[2]);
    double d = std::sqrt(e[0] * e[0] + e[1] * e[1] + dz * dz);
    bool lifted = c[2] > 0.02 || rho < tau;
    double in_place =
        0.1 * (lifted ? 1.0 : 0.0) + 0.9 * tolerance(d, 0, 0.02, 0.4, Sigmoid::long_tail);

    StepInfo info;
    // the success value is not scaled by the quaternion term, everything else is
    info.reward = ok ? 10.0 : (2 * grab + 6 * in_place) * quat;
    info.success = ok;
    info.near_object = quat;  // V2's tuple slot "ready" holds the quaternion term
    info.grasp_success = grab >= 0.5;
    info.grasp_reward = grab;
    info.in_place_reward = in_place;
    info.obj_to_target = 0;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    // the grip point 2 cm from the handle centre toward the ring; the peg aim puts the ring
    // about 1 cm off the peg axis, 10 cm above its top
    double w[3] = {obs[4] - 0.02, obs[5], obs[6]};
    double aim[3] = {obs[36] + 0.12, obs[37], obs[38] + 0.14};
    double xy_w = std::hypot(hand[0] - w[0], hand[1] - w[1]);
    double to[3];
    if (xy_w > 0.02) {
      to[0] = w[0], to[1] = w[1], to[2] = w[2] + 0.1;
    } else if (std::hypot(hand[0] - aim[0], hand[1] - aim[1]) <= 0.02) {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2] - 0.2;  // drop it over the peg
    } else if (std::fabs(hand[2] - w[2]) > 0.05) {
      to[0] = w[0], to[1] = w[1], to[2] = w[2] + 0.03;
    } else if (std::fabs(hand[2] - aim[2]) > 0.04) {
      to[0] = hand[0], to[1] = hand[1], to[2] = aim[2];  // lift straight up
    } else {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 10 * (to[k] - hand[k]);
    act[3] = (xy_w > 0.02 || std::fabs(hand[2] - w[2]) > 0.12) ? 0.0 : 0.6;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos: the ring centre at reset
  } ep_{};
  int nut_body_ = -1, nut_joint_ = -1, ring_site_ = -1, handle_site_ = -1, peg_body_ = -1;
};

}  // namespace

std::unique_ptr<Task> make_assembly_task() { return std::make_unique<AssemblyTask>(); }

}  // namespace env
