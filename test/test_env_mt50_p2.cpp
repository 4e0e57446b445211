// Tests of the MT50 part-2 tasks (MT50 spec P2.1-P2.10): scene facts, the observed points, reset
// placement from a task vector, success thresholds, V2 reward values at hand-set states (the
// formulas written out again here from the spec, independently of reward_utils), and the scripted
// experts on our scenes and on the genuine Meta-World scenes (skipped when those are absent).
// The experts run on the MT50(seed=0) vectors of ../shared/spec/mt50_seed0_task_vectors.csv
// (fresh draws in the task's bounds when it is absent). PACO_P2_EPISODES=N runs N expert episodes
// per task instead of 10 (the report's 50-episode numbers) and prints the rates.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "env/sawyer.h"
#include "env/task_vectors.h"
#include "mt50_test_util.h"

using namespace env;
using namespace mt50_test;

namespace {

// this suite's switches: PACO_P2_EPISODES=N runs N expert episodes per task and prints the
// rates; the genuine checks skip without this part's genuine scene
const Part kPart = {"PACO_P2_EPISODES", "sawyer_xyz/sawyer_dial.xml"};

}  // namespace

//---- door-close (P2.3) ----

TEST_CASE("door-close: reset opens the door to -1.5708, target D + (0.2, -0.2, 0)") {
  auto e = make_env("door-close");
  const double D[3] = {0.04, 0.9, 0.15};
  double obs[39];
  e->reset(D, obs);
  CHECK(e->task().spec().hand_init[0] == -0.5);
  CHECK(e->sim().joint_qpos(e->sim().joint("doorjoint")) == doctest::Approx(-1.5708));
  // the handle point at 90 degrees open: D + (-0.2921, -0.4757, 0)
  CHECK(obs[4] == doctest::Approx(D[0] - 0.2921).epsilon(2e-3));
  CHECK(obs[5] == doctest::Approx(D[1] - 0.4757).epsilon(2e-3));
  CHECK(obs[6] == doctest::Approx(D[2]).epsilon(1e-3));
  // (x, y, z, w) about (0.3819, -0.5950, 0.3816, 0.5954), up to sign
  double s = obs[10] < 0 ? -1 : 1;
  CHECK(std::fabs(s * obs[7] - 0.3819) < 3e-3);
  CHECK(std::fabs(s * obs[8] + 0.5950) < 3e-3);
  CHECK(std::fabs(s * obs[9] - 0.3816) < 3e-3);
  CHECK(std::fabs(s * obs[10] - 0.5954) < 3e-3);
  CHECK(obs[36] == doctest::Approx(D[0] + 0.2));
  CHECK(obs[37] == doctest::Approx(D[1] - 0.2));
  CHECK(obs[38] == doctest::Approx(D[2]));
  // the hand held at the mocap's x lower bound
  CHECK(obs[0] == doctest::Approx(-0.5).epsilon(0.01));
}

TEST_CASE("door-close: success band of the hinge angle and the V2 reward at set states") {
  auto e = make_env("door-close");
  const double D[3] = {0.04, 0.9, 0.15};
  double obs[39], act[4] = {0.3, 0, 0, 1};
  e->reset(D, obs);
  Sim& sim = e->sim();
  int j = sim.joint("doorjoint");
  const double g[3] = {D[0] + 0.2, D[1] - 0.2, D[2]};
  // success for theta >= -0.1785 (measured band), reward 10 for theta >= -0.1015
  struct Case {
    double theta;
    bool success;
  } cases[] = {{0.0, true}, {-0.09, true}, {-0.15, true}, {-0.21, false}, {-0.8, false}};
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.theta);
    const double hand[3] = {0.1, 0.65, 0.2};
    place_hand(*e, hand);
    StepInfo info = eval_now(*e, act, obs);
    double tcp[3];
    sim.tcp_center(tcp);
    const double* p = obs + 4;
    double d = dist(p, g);
    double in_place = tol_gaussian(d, 0, 0.05, std::sqrt(0.08));
    const double hi[3] = {-0.5, 0.6, 0.2};
    double handr = tol_gaussian(dist(tcp, g), 0, 0.0125, dist(hi, p) + 0.1);
    double want = d < 0.05 ? 10.0 : 3 * handr + 6 * in_place;
    CAPTURE(c.theta);
    CHECK(info.success == c.success);
    CHECK(info.reward == doctest::Approx(want).epsilon(1e-9));
    CHECK(info.in_place_reward == doctest::Approx(handr).epsilon(1e-9));
    CHECK(info.obj_to_target == doctest::Approx(d));
  }
}

//---- faucet-open / faucet-close (P2.7, P2.8) ----

TEST_CASE("faucet scene: the lever's hinge, mass and the sites beside its end") {
  auto e = make_env("faucet-open");
  const mjModel* m = e->sim().m;
  int j = e->sim().joint("knob_Joint_1");
  int link2 = m->jnt_bodyid[j];
  CHECK(m->jnt_type[j] == mjJNT_HINGE);
  CHECK(m->jnt_range[2 * j] == doctest::Approx(-1.57));
  CHECK(m->jnt_range[2 * j + 1] == doctest::Approx(1.57));
  CHECK(m->dof_damping[m->jnt_dofadr[j]] == 2.0);
  // hub, neck and lever from density 1000: 0.2681 kg
  CHECK(m->body_mass[link2] == doctest::Approx(0.2681).epsilon(2e-3));
  CHECK(e->task().spec().mocap_low[2] == -0.15);
  CHECK(make_task("faucet-close")->spec().vec_low[0] == -0.1f);
  CHECK(make_task("faucet-open")->spec().vec_low[0] == -0.05f);
}

TEST_CASE("faucet-open/close: observed points, targets, success bands and V2 rewards") {
  const double F[3] = {0.03, 0.82, 0.0};
  for (bool open : {true, false}) {
    auto e = make_env(open ? "faucet-open" : "faucet-close");
    double obs[39];
    e->reset(F, obs);
    INFO((open ? "open" : "close"));
    const double sx = open ? -0.015 : 0.015;  // the observed site's x beside the lever end
    const double g[3] = {F[0] + (open ? 0.175 : -0.175), F[1], F[2] + 0.125};
    for (int k = 0; k < 3; ++k) CHECK(obs[36 + k] == doctest::Approx(g[k]));
    CHECK(obs[7] == 1.0);
    Sim& sim = e->sim();
    int j = sim.joint("knob_Joint_1");
    // open: success for theta >= 1.374; close: theta <= -1.2595
    struct Case {
      double theta;
      bool open_ok, close_ok;
    } cases[] = {{0.0, false, false},   {1.35, false, false}, {1.40, true, false},
                 {-1.24, false, false}, {-1.28, false, true}, {-1.5, false, true}};
    for (const Case& c : cases) {
      sim.set_joint_qpos(j, c.theta);
      const double hand[3] = {F[0] - 0.06, F[1] - 0.15, 0.18};
      place_hand(*e, hand);
      double act[4] = {0, 0, 0, 1};
      StepInfo info = eval_now(*e, act, obs);
      // F + R_z(theta)(sx, -0.175) + (0, 0, 0.114)
      double cs = std::cos(c.theta), sn = std::sin(c.theta);
      CHECK(obs[4] == doctest::Approx(F[0] + sx * cs + 0.175 * sn).epsilon(1e-6));
      CHECK(obs[5] == doctest::Approx(F[1] + sx * sn - 0.175 * cs).epsilon(1e-6));
      CHECK(obs[6] == doctest::Approx(0.114).epsilon(1e-6));
      double p[3] = {obs[4], obs[5], obs[6]};
      if (open) p[0] -= 0.04, p[2] += 0.03;
      double tcp[3];
      sim.tcp_center(tcp);
      double d = dist(p, g);
      double in_place = tol_long_tail(d, 0, 0.07, std::fabs(dist(F, g) - 0.07));
      double reach = tol_gaussian(dist(p, tcp), 0, 0.01, std::fabs(dist(F, sim.init_tcp) - 0.01));
      CAPTURE(c.theta);
      CHECK(info.success == (open ? c.open_ok : c.close_ok));
      CHECK(info.reward == doctest::Approx(d <= 0.07 ? 10.0 : 4 * reach + 6 * in_place));
      CHECK(info.grasp_reward == doctest::Approx(reach));
    }
  }
}

//---- dial-turn (P2.1) ----

TEST_CASE("dial scene: knob hinge, mass and the contype-0 geoms") {
  auto e = make_env("dial-turn");
  const mjModel* m = e->sim().m;
  int j = e->sim().joint("knob_Joint_1");
  CHECK(m->jnt_range[2 * j] == doctest::Approx(-3.14));
  CHECK(m->dof_damping[m->jnt_dofadr[j]] == 1.0);
  CHECK(m->body_mass[m->jnt_bodyid[j]] == doctest::Approx(0.3655).epsilon(2e-3));
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == m->jnt_bodyid[j] && m->geom_group[g] == 4) {
      CHECK(m->geom_contype[g] == 0);
      CHECK(m->geom_conaffinity[g] == 1);
    }
}

TEST_CASE(
    "dial-turn: rim point, target, success either way and the reward with the stale push "
    "point") {
  auto e = make_env("dial-turn");
  double obs[39];
  const double D1[3] = {0.05, 0.75, 0.0}, D2[3] = {-0.07, 0.72, 0.0};
  // first reset: the push point of the scene's dial (0, 0.7, 0); second: of D1, not D2
  e->reset(D1, obs);
  e->reset(D2, obs);
  const double q0[3] = {D1[0] + 0.05, D1[1] - 0.03, 0.09};
  const double g[3] = {D2[0], D2[1] + 0.03, 0.03};
  for (int k = 0; k < 3; ++k) CHECK(obs[36 + k] == doctest::Approx(g[k]));
  Sim& sim = e->sim();
  int j = sim.joint("knob_Joint_1");
  // success: |theta| >= 1.3694
  struct Case {
    double theta;
    bool ok;
  } cases[] = {{0.0, false}, {1.33, false}, {1.40, true}, {-1.40, true}, {-2.5, true}};
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.theta);
    const double hand[3] = {D2[0] + 0.06, D2[1] - 0.04, 0.14};
    place_hand(*e, hand);
    double act[4] = {0, 0, 0, 0.7};
    StepInfo info = eval_now(*e, act, obs);
    const double p[3] = {D2[0] + 0.05 * std::sin(c.theta), D2[1] - 0.05 * std::cos(c.theta), 0};
    for (int k = 0; k < 3; ++k) CHECK(obs[4 + k] == doctest::Approx(p[k]).epsilon(1e-9));
    const double q[3] = {p[0] + 0.05, p[1] + 0.02, p[2] + 0.09};
    double tcp[3];
    sim.tcp_center(tcp);
    double in_place = tol_long_tail(dist(p, g), 0, 0.07, std::fabs(dist(q0, g) - 0.07));
    double reach = tol_gaussian(dist(q, tcp), 0, 0.005, std::fabs(dist(q0, sim.init_tcp) - 0.005));
    reach = ham(reach, 0.7);
    CAPTURE(c.theta);
    CHECK(info.success == c.ok);
    CHECK(info.reward == doctest::Approx(10 * ham(reach, in_place)).epsilon(1e-9));
    CHECK(info.grasp_reward == doctest::Approx(reach).epsilon(1e-9));
  }
}

//---- handle-press-side (P2.10) ----

TEST_CASE("handle-press-side: the turned press, handle slide, target and the V2 reward") {
  auto e = make_env("handle-press-side");
  const mjModel* m = e->sim().m;
  int link = e->sim().body("handle_link");
  int j = m->body_jntadr[link];
  CHECK(m->jnt_type[j] == mjJNT_SLIDE);
  CHECK(m->jnt_range[2 * j] == doctest::Approx(-0.1));
  CHECK(m->dof_damping[m->jnt_dofadr[j]] == 30.0);
  CHECK(m->body_mass[link] == doctest::Approx(0.002));
  const double B[3] = {-0.3, 0.7, 0.0005};
  double obs[39];
  e->reset(B, obs);
  Sim& sim = e->sim();
  CHECK(sim.joint_qpos(j) == doctest::Approx(-0.001));
  // handleStart about B + (0.216, -0.00017, 0.171); goalPress B + (0.216, -0.00017, 0.075)
  CHECK(obs[4] == doctest::Approx(B[0] + 0.216).epsilon(1e-3));
  CHECK(std::fabs(obs[5] - (B[1] - 0.00017)) < 2e-4);
  CHECK(obs[6] == doctest::Approx(B[2] + 0.171).epsilon(1e-3));
  CHECK(obs[36] == doctest::Approx(B[0] + 0.216).epsilon(1e-3));
  CHECK(obs[38] == doctest::Approx(B[2] + 0.075).epsilon(1e-3));
  for (int k = 7; k < 11; ++k) CHECK(obs[k] == 0.0);
  const double k0[3] = {obs[4], obs[5], obs[6]};
  const double g[3] = {obs[36], obs[37], obs[38]};
  // success once pressed to q <= -0.077
  struct Case {
    double q;
    bool ok;
  } cases[] = {{-0.001, false}, {-0.07, false}, {-0.08, true}, {-0.1, true}};
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.q);
    const double hand[3] = {B[0] + 0.2, B[1] + 0.01, 0.25};
    place_hand(*e, hand);
    double act[4] = {0, 0, 0, 1};
    StepInfo info = eval_now(*e, act, obs);
    double tcp[3];
    sim.tcp_center(tcp);
    double dz = std::fabs(obs[6] - g[2]);
    double in_place = tol_long_tail(dz, 0, 0.02, std::fabs(std::fabs(k0[2] - g[2]) - 0.02));
    double reach =
        tol_long_tail(dist(obs + 4, tcp), 0, 0.02, std::fabs(dist(k0, sim.init_tcp) - 0.02));
    CAPTURE(c.q);
    CHECK(info.success == c.ok);
    CHECK(info.reward == doctest::Approx(dz <= 0.02 ? 10.0 : 10 * ham(reach, in_place)));
    CHECK(info.obj_to_target == doctest::Approx(dz));
  }
}

//---- door-lock / door-unlock (P2.4, P2.5) ----

TEST_CASE("door-lock: lock hinge, placement, success band and the live-pad reward") {
  auto e = make_env("door-lock");
  const mjModel* m = e->sim().m;
  int lock = e->sim().body("lock_link");
  int j = m->body_jntadr[lock];
  CHECK(m->jnt_range[2 * j + 1] == doctest::Approx(1.57));
  CHECK(m->body_mass[lock] == doctest::Approx(0.001));
  CHECK(m->jnt_axis[3 * j + 1] == 1.0);
  const double D[3] = {0.05, 0.83, 0.15};
  double obs[39];
  e->reset(D, obs);
  Sim& sim = e->sim();
  // L = D + (0, -0.118, 0.061); target L + (0, -0.04, -0.1)
  const double L[3] = {D[0], D[1] - 0.118, D[2] + 0.061};
  for (int k = 0; k < 3; ++k) CHECK(sim.body_pos(lock)[k] == doctest::Approx(L[k]).epsilon(1e-6));
  CHECK(obs[36] == doctest::Approx(L[0]));
  CHECK(obs[37] == doctest::Approx(L[1] - 0.04));
  CHECK(obs[38] == doctest::Approx(L[2] - 0.1));
  CHECK(e->task().spec().mocap_low[2] == -0.15);
  // success for theta >= 1.1938
  struct Case {
    double theta;
    bool ok;
  } cases[] = {{0.0, false}, {1.15, false}, {1.22, true}, {1.57, true}};
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.theta);
    const double hand[3] = {D[0] + 0.05, D[1] - 0.2, 0.25};
    place_hand(*e, hand);
    double act[4] = {0, 0, 0, -1};
    StepInfo info = eval_now(*e, act, obs);
    double cs = std::cos(c.theta), sn = std::sin(c.theta);
    CHECK(obs[4] == doctest::Approx(L[0] + 0.09 * cs + 0.01 * sn).epsilon(1e-6));
    CHECK(obs[6] == doctest::Approx(L[2] - 0.09 * sn + 0.01 * cs).epsilon(1e-6));
    const double* lp = sim.body_pos(sim.body("leftpad"));
    double dx = obs[4] - lp[0], dy = obs[5] - lp[1], dz = obs[6] - lp[2];
    double d = std::sqrt(0.0625 * dx * dx + dy * dy + 0.25 * dz * dz);
    double near = tol_long_tail(d, 0, 0.01, d);  // the margin is the same live distance
    double gap = std::fabs(obs[38] - obs[6]);
    double pressed = tol_long_tail(gap, 0, 0.005, 0.1);
    CAPTURE(c.theta);
    CHECK(info.success == c.ok);
    CHECK(info.reward == doctest::Approx(2 * ham(obs[3], near) + 8 * pressed).epsilon(1e-9));
  }
}

TEST_CASE("door-unlock: the lock starts hanging; success band and the V2 reward") {
  auto e = make_env("door-unlock");
  const double D[3] = {-0.04, 0.81, 0.15};
  double obs[39];
  e->reset(D, obs);
  Sim& sim = e->sim();
  int lock = sim.body("lock_link");
  int j = sim.m->body_jntadr[lock];
  CHECK(sim.joint_qpos(j) == doctest::Approx(1.5708));
  const double L[3] = {D[0], D[1] - 0.118, D[2] + 0.061};
  CHECK(obs[36] == doctest::Approx(L[0] + 0.1));
  CHECK(obs[37] == doctest::Approx(L[1] - 0.04));
  CHECK(obs[38] == doctest::Approx(L[2]));
  // lockStartUnlock at 1.5708: L + (-0.01, -0.04, -0.09)
  CHECK(obs[4] == doctest::Approx(L[0] - 0.01).epsilon(1e-4));
  CHECK(obs[6] == doctest::Approx(L[2] - 0.09).epsilon(1e-4));
  // success for theta <= 0.3770
  struct Case {
    double theta;
    bool ok;
  } cases[] = {{1.57, false}, {0.42, false}, {0.35, true}, {0.0, true}};
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.theta);
    const double hand[3] = {D[0] - 0.05, D[1] - 0.25, 0.1};
    place_hand(*e, hand);
    double act[4] = {0, 0, 0, 1};
    StepInfo info = eval_now(*e, act, obs);
    const double off[3] = {0, 0.055, 0.07};
    auto sn = [](double x, double y, double z) {
      return std::sqrt(0.0625 * x * x + y * y + 0.25 * z * z);
    };
    double d = sn(obs[0] + off[0] - obs[4], obs[1] + off[1] - obs[5], obs[2] + off[2] - obs[6]);
    const double* t0 = sim.init_tcp;
    double d0 = sn(t0[0] + off[0] - L[0], t0[1] + off[1] - L[1], t0[2] + off[2] - L[2]);
    double ready = tol_long_tail(d, 0, 0.02, d0);
    double pushed = tol_long_tail(std::fabs(obs[36] - obs[4]), 0, 0.005, 0.1);
    CAPTURE(c.theta);
    CHECK(info.success == c.ok);
    CHECK(info.reward == doctest::Approx(2 * ready + 8 * pushed).epsilon(1e-9));
  }
}

//---- hand-insert (P2.6) ----

TEST_CASE("hand-insert: the table with a hole, block placement inside the top, V2 reward") {
  auto e = make_env("hand-insert");
  const mjModel* m = e->sim().m;
  int obj = e->sim().body("obj");
  CHECK(m->body_mass[obj] == doctest::Approx(0.01));
  CHECK(m->body_inertia[3 * obj] == doctest::Approx(1e5));
  CHECK(e->task().spec().reject_min_xy == 0.15);
  const double v[6] = {0.05, 0.62, 0.05, -0.02, 0.85, -0.02};
  double obs[39];
  e->reset(v, obs);
  // placed with its centre at z 0.05, the table top: 2 cm inside it
  CHECK(obs[4] == doctest::Approx(0.05));
  CHECK(obs[6] == doctest::Approx(0.05));
  for (int k = 0; k < 3; ++k) CHECK(obs[36 + k] == doctest::Approx(v[3 + k]));
  // it rests on the raised top at 0.0699 after a few steps
  double act[4] = {0, 0, 0, -1};
  StepInfo info;
  for (int t = 0; t < 20; ++t) e->step(act, obs, &info);
  CHECK(obs[6] == doctest::Approx(0.07).epsilon(0.01));
  // the block down in the hole near the goal: success (its centre can get 0.0399 above it)
  Sim& sim = e->sim();
  const double in_hole[3] = {-0.02, 0.86, 0.02};
  sim.set_free_joint_pos(sim.joint("objjoint"), in_hole);
  const double hand[3] = {-0.02, 0.86, 0.15};
  place_hand(*e, hand);
  const double act2[4] = {0, 0, 0, 0.5};
  info = eval_now(*e, act2, obs);
  const double g[3] = {v[3], v[4], v[5]};
  const double o0[3] = {v[0], v[1], 0.05};
  double d = dist(obs + 4, g);
  CHECK(d < 0.05);
  CHECK(info.success);
  CHECK(info.reward == 10.0);
  // on the top, away from the hand: the Hamacher product of caging and in-place terms
  const double on_top[3] = {0.05, 0.65, 0.07};
  sim.set_free_joint_pos(sim.joint("objjoint"), on_top);
  info = eval_now(*e, act2, obs);
  double in_place = tol_long_tail(dist(obs + 4, g), 0, 0.05, dist(o0, g));
  CHECK_FALSE(info.success);
  CHECK(info.in_place_reward == doctest::Approx(in_place));
  CHECK(info.reward == doctest::Approx(ham(info.grasp_reward, in_place)));
}

//---- hammer (P2.9) ----

TEST_CASE("hammer: hammer and nail models, two observed objects, success and the V2 reward") {
  auto e = make_env("hammer");
  const mjModel* m = e->sim().m;
  int hb = e->sim().body("hammer");
  CHECK(m->body_subtreemass[e->sim().body("hammerbody")] == doctest::Approx(1.1));
  CHECK(m->body_mass[hb] == doctest::Approx(1.1));
  int nj = e->sim().joint("NailSlideJoint");
  CHECK(m->jnt_range[2 * nj + 1] == doctest::Approx(0.1));
  CHECK(m->body_mass[m->jnt_bodyid[nj]] == doctest::Approx(0.0886).epsilon(2e-3));
  const double v[3] = {0.04, 0.45, 0.0};
  double obs[39];
  e->reset(v, obs);
  // placed at table level (inside the table); the nail at (0.24, 0.64, 0.11)
  CHECK(obs[4] == doctest::Approx(v[0]));
  CHECK(obs[6] == doctest::Approx(0.0));
  CHECK(obs[11] == doctest::Approx(0.24));
  CHECK(obs[12] == doctest::Approx(0.64));
  CHECK(obs[13] == doctest::Approx(0.11));
  CHECK(obs[14] == 1.0);
  CHECK(obs[36] == doctest::Approx(0.24));
  CHECK(obs[37] == doctest::Approx(0.74));
  CHECK(obs[38] == doctest::Approx(0.11));
  double act[4] = {0, 0, 0, -1};
  StepInfo info;
  for (int t = 0; t < 30; ++t) e->step(act, obs, &info);
  // it popped up to rest on its head and handle end, tilted about 3.4 degrees
  CHECK(obs[6] == doctest::Approx(0.0284).epsilon(0.05));
  CHECK(obs[9] == doctest::Approx(-0.0297).epsilon(0.15));
  Sim& sim = e->sim();
  for (double q : {0.0, 0.085, 0.095}) {
    sim.set_joint_qpos(nj, q);
    const double hand[3] = {obs[4] + 0.03, obs[5], 0.1};
    place_hand(*e, hand);
    const double a[4] = {0, 0, 0, 0.5};
    info = eval_now(*e, a, obs);
    CHECK(obs[12] == doctest::Approx(0.64 + q));
    const double head[3] = {obs[4] + 0.16, obs[5] + 0.06, obs[6]};
    double dq = std::sqrt((obs[7] - 1) * (obs[7] - 1) + obs[8] * obs[8] + obs[9] * obs[9] +
                          obs[10] * obs[10]);
    double quat = std::max(1 - dq / 0.4, 0.0);
    double in_place =
        0.1 * (head[2] > 0.02) + 0.9 * tol_long_tail(dist(obs + 36, head), 0, 0.02, 0.2);
    double r = (2 * info.grasp_reward + 6 * in_place) * quat;
    CAPTURE(q);
    CHECK(info.success == (q > 0.09));
    CHECK(info.near_object == doctest::Approx(quat));
    CHECK(info.in_place_reward == doctest::Approx(in_place));
    CHECK(info.reward == doctest::Approx(q > 0.09 && r > 5 ? 10.0 : r));
  }
}

//---- disassemble (P2.2) ----

TEST_CASE("disassemble: wrench and peg, reversed x bounds, placement, success and reward") {
  auto e = make_env("disassemble");
  const mjModel* m = e->sim().m;
  CHECK(m->body_subtreemass[e->sim().body("RoundNut")] == doctest::Approx(0.22));
  const TaskSpec& s = e->task().spec();
  CHECK(s.vec_low[0] > s.vec_high[0]);
  // every draw lands in x (0, 0.1] and passes the rejection test
  auto vecs = vectors("disassemble", 200, 3);
  for (int i = 0; i < 200; ++i) {
    const double* v = vecs.data() + 6 * i;
    CHECK(v[0] > 0.0);
    CHECK(v[0] <= 0.1000001);
    CHECK(std::hypot(v[0] - v[3], v[1] - v[4]) >= 0.1);
  }
  const double v[6] = {0.05, 0.68, 0.025, -0.08, 0.62, 0.17};
  double obs[39];
  e->reset(v, obs);
  Sim& sim = e->sim();
  // the handle centre at the ring + (0.13, 0, 0); the peg at o + (0, 0, 0.03); target o + 0.15 z
  CHECK(obs[4] == doctest::Approx(v[0] + 0.13).epsilon(1e-3));
  CHECK(obs[5] == doctest::Approx(v[1]).epsilon(1e-3));
  CHECK(sim.body_pos(sim.body("peg"))[2] == doctest::Approx(0.055));
  CHECK(obs[36] == doctest::Approx(v[0]));
  CHECK(obs[38] == doctest::Approx(0.175));
  CHECK(obs[7] == doctest::Approx(0.7071).epsilon(1e-3));
  CHECK(obs[10] == doctest::Approx(0.7071).epsilon(1e-3));
  // lifted by hand: success once the handle centre is above the target's z
  int wj = sim.m->body_jntadr[sim.body("RoundNut")];
  for (double z : {0.03, 0.16, 0.18}) {
    const double ring[3] = {v[0], v[1], z};
    sim.set_free_joint_pos(wj, ring);
    const double hand[3] = {v[0] + 0.11, v[1], z + 0.05};
    place_hand(*e, hand);
    const double a[4] = {0, 0, 0, 0.8};
    StepInfo info = eval_now(*e, a, obs);
    const double* c = sim.site_pos(sim.site("RoundNut"));
    const double rg[3] = {v[0], v[1], 0.275};
    double in_place = 0.1 * (c[2] > 0.02) + 0.9 * tol_long_tail(dist(rg, c), 0, 0.02, 0.2);
    double dq = std::sqrt((obs[7] - 0.707) * (obs[7] - 0.707) + obs[8] * obs[8] + obs[9] * obs[9] +
                          (obs[10] - 0.707) * (obs[10] - 0.707));
    double quat = std::max(1 - dq / 0.4, 0.0);
    CAPTURE(z);
    CHECK(info.success == (obs[6] > 0.175));
    CHECK(info.in_place_reward == doctest::Approx(in_place));
    CHECK(info.reward ==
          doctest::Approx(info.success ? 10.0 : (2 * info.grasp_reward + 6 * in_place) * quat));
  }
}

//---- our scenes against the genuine ones ----

TEST_CASE("part-2 observed points, quaternions and targets agree with the genuine scenes") {
  const std::string assets = kPart.genuine();
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  // the task's joint set to a few values (none for the free objects): the observation follows
  struct Case {
    const char* name;
    const char* body;  // the body whose (first) joint is set, or nullptr
    double q[2];
  } cases[] = {{"dial-turn", "dial", {0.7, -1.4}},
               {"disassemble", nullptr, {0, 0}},
               {"door-close", "door_link", {-0.9, -0.1}},
               {"door-lock", "lock_link", {0.6, 1.3}},
               {"door-unlock", "lock_link", {1.0, 0.2}},
               {"hand-insert", nullptr, {0, 0}},
               {"faucet-open", "faucet_link2", {0.8, 1.45}},
               {"faucet-close", "faucet_link2", {-0.8, -1.3}},
               {"hammer", "nail_link", {0.04, 0.095}},
               {"handle-press-side", "handle_link", {-0.05, -0.09}}};
  for (const Case& c : cases) {
    auto vecs = mt50_vectors(c.name, 3);
    auto ours = make_env(c.name);
    auto gen = make_env(c.name, assets);
    for (int i = 0; i < 3; ++i) {
      double oo[39], og[39];
      ours->reset(vecs.data() + 6 * i, oo);
      gen->reset(vecs.data() + 6 * i, og);
      for (int step = 0; step < (c.body ? 3 : 1); ++step) {
        if (step > 0) {
          for (SawyerEnv* e : {ours.get(), gen.get()}) {
            Sim& s = e->sim();
            int b = s.body(c.body);
            // the dial's hinge is on its child body
            int j = s.m->body_jntadr[b] >= 0 ? s.m->body_jntadr[b] : s.m->body_jntadr[b + 1];
            s.set_joint_qpos(j, c.q[step - 1]);
            s.forward();
          }
          ours->observe(oo);
          gen->observe(og);
        }
        INFO(c.name << " vector " << i << " setting " << step);
        for (int k = 4; k < 7; ++k) CHECK(std::fabs(oo[k] - og[k]) < 2e-3);
        for (int k = 7; k < 11; ++k) CHECK(std::fabs(oo[k] - og[k]) < 5e-3);
        for (int k = 11; k < 18; ++k) CHECK(std::fabs(oo[k] - og[k]) < 1e-6);
        for (int k = 36; k < 39; ++k) CHECK(std::fabs(oo[k] - og[k]) < 1e-6);
      }
    }
  }
}

//---- scripted experts (all part-2 tasks) ----

namespace {
// the part-2 tasks with code, and the least expert success the brief asks for on the genuine
// scenes (0.90, or the spec's measured rate for Meta-World's own policy where lower)
struct ExpertCase {
  const char* name;
  double genuine_min;
};
const ExpertCase kExpertCases[] = {
    {"dial-turn", 0.9},   {"disassemble", 0.9},       {"door-close", 0.9},  {"door-lock", 0.9},
    {"door-unlock", 0.9}, {"hand-insert", 0.9},       {"faucet-open", 0.9}, {"faucet-close", 0.9},
    {"hammer", 0.9},      {"handle-press-side", 0.9},
};
}  // namespace

TEST_CASE("part-2 experts succeed on our scenes; idle policies do not") {
  for (const ExpertCase& c : kExpertCases) {
    INFO(std::string(c.name));
    CHECK(kPart.expert_rate(c.name, "", kPart.episodes()) >= 0.9);
    CHECK_FALSE(idle_succeeds(c.name));
  }
}

TEST_CASE("part-2 experts succeed on the genuine scenes") {
  const std::string assets = kPart.genuine();
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  for (const ExpertCase& c : kExpertCases) {
    INFO(std::string(c.name));
    CHECK(kPart.expert_rate(c.name, assets, kPart.episodes()) >= c.genuine_min);
  }
}
