// basketball-v2 (MT50 spec P1.2): pick the ball up and bring it over the hoop.
//
// V2's placement bug, reproduced on purpose: the scene declares the ball before the robot, so
// the base's set-object helper, which writes qpos[9:12] and zeroes qvel[9:15], hits arm joints
// instead of the ball. The ball is never moved (it stays at its XML place (0, 0.6, 0.03)), the
// reward margins use o0 = (v0, v1, 0.03), and the hand starts displaced: the arm pose the write
// leaves, from which the weld pulls the hand back to (0, 0.6, 0.2) within about 40 steps.
// On the genuine scene we do the same write (on Meta-World 3's packaged scene, which declares the
// ball after the arm, that same write moves the ball). Our gripper is a free hand, not an arm, so
// there we move the hand to the place the genuine arm's hand lands (a fit measured on the genuine
// scene, below) and leave the mocap where it is.
#include <algorithm>
#include <cmath>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "util/error.h"

namespace env {

namespace {

// clang-format off
const TaskSpec kBasketballSpec = {
    "basketball", "basketball.xml", "sawyer_basketball.xml", {0, 0.6f, 0.2f}, 6,
    {-0.1f, 0.6f, 0.0299f, -0.1f, 0.85f, 0}, {0.1f, 0.7f, 0.0301f, 0.1f, 0.9f + 1e-7f, 0},
    0.15, {-0.1, 0.767, 0.2499}, {0.1, 0.8170001, 0.2501}};
// clang-format on

// the ball's rest height z0: V2 takes obj_init_pos.z from the previous obj_init_pos, which is
// always init_config's float32 0.03
constexpr double kBallZ0 = (double)0.03f;

// where the genuine arm's hand lands after V2's write of (v0, v1, 0.03) into right_j2..j4, as a
// linear fit hand = c + A (v0, v1), measured on the genuine scene (MuJoCo 2.2.2) over the 50
// MT50(seed=0) vectors (largest residual 1.6 mm); the first observation's hand
constexpr double kDisplacedC[3] = {-0.4940, 0.9849, 0.6356};
constexpr double kDisplacedA[3][2] = {{-0.4725, 0.0765}, {-0.1373, -0.2313}, {-0.0217, -0.5189}};

class BasketballTask : public Task {
 public:
  const TaskSpec& spec() const override { return kBasketballSpec; }

  void bind(const Sim& sim) override {
    ball_body_ = sim.body("bsktball");
    basket_body_ = sim.body("basket_goal");
    goal_site_ = sim.site("goal");
    // a scene with Meta-World's arm (no free hand): V2's write goes to qpos[9:12] whatever it
    // holds there; in the genuine V2 scene a hinge of the arm (right_j2), in Meta-World 3's
    // packaged scene (the ball declared after the arm) the ball's own free joint
    arm_layout_ = mj_name2id(sim.m, mjOBJ_JOINT, "hand_free") < 0;
    hand_joint_ = arm_layout_ ? -1 : sim.joint("hand_free");
  }

  void reset(Sim& sim, const double* vec) override {
    ep_.obj_init[0] = vec[0], ep_.obj_init[1] = vec[1], ep_.obj_init[2] = kBallZ0;
    // the basket at v[3:6]
    for (int k = 0; k < 3; ++k) sim.m->body_pos[3 * basket_body_ + k] = vec[3 + k];
    if (arm_layout_) {
      // V2's write into the arm joints right_j2..j4 and the velocities of j3..j6 and fingers
      for (int k = 0; k < 3; ++k) sim.d->qpos[9 + k] = ep_.obj_init[k];
      for (int k = 9; k < 15; ++k) sim.d->qvel[k] = 0;
    } else {
      // our free hand: put it where the genuine arm's hand lands, at rest
      double* q = sim.d->qpos + sim.m->jnt_qposadr[hand_joint_];
      for (int k = 0; k < 3; ++k)
        q[k] = kDisplacedC[k] + kDisplacedA[k][0] * vec[0] + kDisplacedA[k][1] * vec[1];
      for (int k = 0; k < 6; ++k) sim.d->qvel[sim.m->jnt_dofadr[hand_joint_] + k] = 0;
    }
    sim.forward();
    // the target: the goal site over the ring (V2 keeps a live view of it; it is static)
    for (int k = 0; k < 3; ++k) target_[k] = sim.site_pos(goal_site_)[k];
  }

  void object_obs(const Sim& sim, double pos[3], double quat[4]) const override {
    const double* p = sim.body_pos(ball_body_);
    pos[0] = p[0], pos[1] = p[1], pos[2] = p[2];
    const double* q = sim.d->xquat + 4 * ball_body_;
    for (int k = 0; k < 4; ++k) quat[k] = q[k];
  }

  // |diag(1, 1, 2) (a - (g.x, g.y, 0.3))|: the success ellipsoid sits 5 cm above the ring
  double scaled_to_target(const double* a) const {
    double dx = a[0] - target_[0], dy = a[1] - target_[1], dz = 2 * (a[2] - 0.3);
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  }

  StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) override {
    const double* p = obs + 4;
    const double* o0 = ep_.obj_init;
    double tcp[3];
    sim.tcp_center(tcp);
    double d = scaled_to_target(p);
    double in_place = tolerance(d, 0, 0.08, scaled_to_target(o0), Sigmoid::long_tail);
    CagingParams cp{0.025, 0.06, 0.01, 0.005, true, false};
    double og = gripper_caging(sim, act, p, o0, cp);
    double tcp_to_obj = dist3(p, tcp);
    bool lifted = tcp_to_obj < 0.035 && obs[3] > 0 && p[2] - 0.01 > o0[2];
    if (lifted) og = 1;
    double r = hamacher(og, in_place);
    if (lifted) r += 1 + 5 * in_place;
    if (d < 0.08) r = 10;

    StepInfo info;
    info.reward = r;
    info.success = d <= 0.08;
    info.near_object = tcp_to_obj <= 0.05;
    info.grasp_success = obs[3] > 0 && p[2] - 0.03 > o0[2];
    info.grasp_reward = og;
    info.in_place_reward = in_place;
    info.obj_to_target = d;
    return info;
  }

  void expert(const double obs[39], double act[4]) const override {
    const double* hand = obs;
    const double* ball = obs + 4;
    double b[3] = {ball[0], ball[1], ball[2] + 0.01};
    // the hoop aim: y a constant 0.875 (the basket body's range), 6-11 cm behind the ring
    double aim[3] = {obs[36], 0.875, 0.35};
    double xy = std::hypot(hand[0] - b[0], hand[1] - b[1]);
    // held: closed fingers, the ball lifted off the table and within the hand's span. Meta-World's
    // policy instead re-checks |hand.z - b.z| <= 0.025 during the carry; our held ball hangs
    // 3.5-3.6 cm below the hand (genuine 3.3), right at that edge, and the hand went back down
    // for it in 10 of 50 episodes
    bool held =
        xy <= 0.04 && obs[3] < 0.8 && ball[2] > 0.045 && std::fabs(hand[2] - ball[2]) < 0.06;
    bool at_ball = xy <= 0.04 && std::fabs(hand[2] - b[2]) <= 0.025;
    double to[3];
    if (xy > 0.04) {
      to[0] = b[0], to[1] = b[1], to[2] = b[2] + 0.3;
    } else if (!held && !at_ball) {
      to[0] = b[0], to[1] = b[1], to[2] = b[2];  // the mocap floor stops the hand
    } else if (ball[2] < aim[2] - 0.055) {
      to[0] = hand[0], to[1] = hand[1], to[2] = aim[2];  // straight up
    } else {
      to[0] = aim[0], to[1] = aim[1], to[2] = aim[2];
    }
    for (int k = 0; k < 3; ++k) act[k] = 25 * (to[k] - hand[k]);
    bool away = std::hypot(hand[0] - ball[0], hand[1] - ball[1]) > 0.04 ||
                std::fabs(hand[2] - ball[2]) > 0.15;
    act[3] = away ? -1 : 0.6;
  }

  EpisodeState episode_state() override { return {ep_.obj_init, 3}; }

 private:
  struct Episode {
    double obj_init[3];  // obj_init_pos = (v0, v1, 0.03): never the ball's place (see above)
  } ep_{};
  int ball_body_ = -1, basket_body_ = -1, goal_site_ = -1, hand_joint_ = -1;
  bool arm_layout_ = false;
};

}  // namespace

std::unique_ptr<Task> make_basketball_task() { return std::make_unique<BasketballTask>(); }

}  // namespace env
