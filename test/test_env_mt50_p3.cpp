// Tests of the MT50 part-3 tasks (MT50 spec P3.1-P3.10): scene facts, the observed points, reset
// placement from a task vector, success thresholds, V2 reward values at hand-set states (the
// formulas written out again here from the spec, independently of reward_utils), and the scripted
// experts on our scenes and on the genuine Meta-World scenes (skipped when those are absent).
// The experts run on the MT50(seed=0) vectors of ../shared/spec/mt50_seed0_task_vectors.csv
// (fresh draws in the task's bounds when it is absent). PACO_P3_EPISODES=N runs N expert episodes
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

// this suite's switches: PACO_P3_EPISODES=N runs N expert episodes per task and prints the
// rates; the genuine checks skip without this part's genuine scene
const Part kPart = {"PACO_P3_EPISODES", "sawyer_xyz/sawyer_plate_slide.xml"};

}  // namespace

//---- the handle family (P3.1-P3.3) ----

namespace {
// the handle press's slide (unnamed in the genuine scene) to q, then forward
void set_handle(SawyerEnv& e, double q) {
  Sim& s = e.sim();
  s.set_joint_qpos(s.m->body_jntadr[s.body("handle_link")], q);
  s.forward();
}
}  // namespace

TEST_CASE(
    "handle press: a 2 g handle on a damped slide of range [-0.1, 0], the press touches "
    "the gripper only") {
  auto e = make_env("handle-press");
  const mjModel* m = e->sim().m;
  int link = e->sim().body("handle_link");
  int j = m->body_jntadr[link];
  CHECK(m->body_mass[link] == doctest::Approx(0.002));
  CHECK(m->jnt_range[2 * j] == doctest::Approx(-0.1));
  CHECK(m->jnt_range[2 * j + 1] == doctest::Approx(0.0));
  CHECK(m->dof_damping[m->jnt_dofadr[j]] == doctest::Approx(30));
  CHECK(m->dof_armature[m->jnt_dofadr[j]] == doctest::Approx(0.001));
  for (int g = 0; g < m->ngeom; ++g) {
    int b = m->geom_bodyid[g];
    if (b == link || b == e->sim().body("hdlprs")) {
      CHECK(m->geom_contype[g] == 0);
      CHECK(m->geom_conaffinity[g] == 1);
    }
  }
}

TEST_CASE("handle-press: placement, success at a 7.7 cm press and the V2 reward") {
  auto e = make_env("handle-press");
  const double B[3] = {0.05, 0.85, 0.0005};
  double obs[39];
  e->reset(B, obs);
  // the grip top 1 mm down; the target is goalPress
  CHECK(obs[4] == doctest::Approx(B[0]).epsilon(1e-3));
  CHECK(obs[5] == doctest::Approx(B[1] - 0.216).epsilon(1e-3));
  CHECK(obs[6] == doctest::Approx(B[2] + 0.171).epsilon(1e-3));
  CHECK(obs[36] == doctest::Approx(B[0]));
  CHECK(obs[37] == doctest::Approx(B[1] - 0.216));
  CHECK(obs[38] == doctest::Approx(B[2] + 0.075));
  for (int k = 7; k < 18; ++k) CHECK(obs[k] == 0.0);
  const double k0[3] = {obs[4], obs[5], obs[6]};
  const double hand[3] = {0.02, 0.58, 0.25};
  for (double q : {-0.01, -0.05, -0.075, -0.079, -0.09}) {
    set_handle(*e, q);
    place_hand(*e, hand);
    const double a[4] = {0, 0, 0, -1};
    StepInfo info = eval_now(*e, a, obs);
    double tcp[3];
    e->sim().tcp_center(tcp);
    double dz = std::fabs(obs[6] - obs[38]);
    double in_place = tol_long_tail(dz, 0, 0.02, std::fabs(std::fabs(k0[2] - obs[38]) - 0.02));
    double reach =
        tol_long_tail(dist(obs + 4, tcp), 0, 0.02, std::fabs(dist(k0, e->sim().init_tcp) - 0.02));
    CAPTURE(q);
    CHECK(obs[6] == doctest::Approx(B[2] + 0.172 + q).epsilon(1e-3));
    CHECK(info.success == (q <= -0.0775));
    CHECK(info.grasp_success == 1);
    CHECK(info.in_place_reward == doctest::Approx(in_place));
    CHECK(info.reward == doctest::Approx(info.success ? 10.0 : 10 * ham(reach, in_place)));
  }
}

TEST_CASE(
    "handle-pull: obj_init is the box, the handle starts fully down, success at a 5.8 cm "
    "lift") {
  auto e = make_env("handle-pull");
  const double B[3] = {-0.04, 0.82, 0.0};
  double obs[39];
  e->reset(B, obs);
  // handleRight at q = -0.1; target goalPull
  CHECK(obs[4] == doctest::Approx(B[0] + 0.05).epsilon(1e-3));
  CHECK(obs[5] == doctest::Approx(B[1] - 0.216).epsilon(1e-3));
  CHECK(obs[6] == doctest::Approx(B[2] + 0.064).epsilon(2e-3));
  CHECK(obs[38] == doctest::Approx(B[2] + 0.172));
  const double hand[3] = {0.1, 0.55, 0.2};
  for (double q : {-0.08, -0.045, -0.039, -0.01}) {
    set_handle(*e, q);
    place_hand(*e, hand);
    const double a[4] = {0, 0, 0, 1};
    StepInfo info = eval_now(*e, a, obs);
    double dz = std::fabs(obs[38] - obs[6]);
    // the in-place margin is the box's height gap to the target, 0.172
    double in_place = tol_long_tail(dz, 0, 0.05, 0.172);
    CAPTURE(q);
    CHECK(info.success == (q >= -0.042));
    CHECK(info.obj_to_target == doctest::Approx(dz));
    CHECK(info.in_place_reward == doctest::Approx(in_place));
    CHECK(info.grasp_success == 1);  // handleRight is always 6.4 cm or more above the box
    if (info.success) CHECK(info.reward == 10.0);
    if (!info.success) CHECK(info.reward < 10.0);
  }
}

TEST_CASE(
    "handle-pull-side: the sideways press, success at q >= -0.0435, reward 10 only above "
    "the slide's upper limit") {
  auto e = make_env("handle-pull-side");
  const double B[3] = {-0.3, 0.7, 0.0};
  double obs[39];
  e->reset(B, obs);
  // handleCenter at q = -0.1 and goalPull, with the 1.57 rad turn
  CHECK(obs[4] == doctest::Approx(B[0] + 0.170).epsilon(1e-3));
  CHECK(std::fabs(obs[5] - (B[1] - 0.0001)) < 1e-3);
  CHECK(obs[6] == doctest::Approx(B[2] + 0.05).epsilon(2e-3));
  CHECK(obs[36] == doctest::Approx(B[0] + 0.216).epsilon(1e-3));
  CHECK(obs[38] == doctest::Approx(0.172).epsilon(1e-3));
  const double o0[3] = {obs[4], obs[5], obs[6]};
  const double hand[3] = {0.1, 0.55, 0.2};
  for (double q : {-0.06, -0.045, -0.04, 0.0, 0.004}) {
    set_handle(*e, q);
    place_hand(*e, hand);
    const double a[4] = {0, 0, 0, 1};
    StepInfo info = eval_now(*e, a, obs);
    double d = dist(obs + 4, obs + 36);
    CAPTURE(q);
    CHECK(info.success == (q >= -0.0435));
    CHECK(info.in_place_reward == doctest::Approx(tol_long_tail(d, 0, 0.05, dist(o0, obs + 36))));
    CHECK((info.reward == 10.0) == (q > 0.0024));
  }
}

//---- lever-pull (P3.4) ----

TEST_CASE(
    "lever-pull: a 4 g lever whose range [0, 1.57] excludes the task's motion, success "
    "band, quaternion and the V2 reward") {
  auto e = make_env("lever-pull");
  Sim& sim = e->sim();
  const mjModel* m = sim.m;
  int link = sim.body("lever_link1");
  int j = sim.joint("LeverAxis");
  CHECK(m->body_mass[link] == doctest::Approx(0.004));
  CHECK(m->jnt_range[2 * j] == doctest::Approx(0.0));
  CHECK(m->jnt_range[2 * j + 1] == doctest::Approx(1.57));
  CHECK(m->dof_damping[m->jnt_dofadr[j]] == doctest::Approx(2));
  CHECK(e->task().spec().mocap_low[2] == doctest::Approx(-0.15));
  CHECK(e->task().spec().hand_init[1] == doctest::Approx(0.4));
  const double L[3] = {0.05, 0.75, 0.0};
  double obs[39];
  e->reset(L, obs);
  CHECK(obs[36] == doctest::Approx(L[0] + 0.12));
  CHECK(obs[37] == doctest::Approx(L[1]));
  CHECK(obs[38] == doctest::Approx(0.45));
  const double k0[3] = {L[0] + 0.12, L[1] - 0.2, 0.25};
  const double hand[3] = {0.1, 0.5, 0.15};
  for (double q : {0.0, -0.8, -1.40, -1.45, -1.6, -1.75}) {
    sim.set_joint_qpos(j, q);
    place_hand(*e, hand);
    const double a[4] = {0, 0, 0, 1};
    StepInfo info = eval_now(*e, a, obs);
    CAPTURE(q);
    // the knob at L + (0.12, -0.2 cos q, 0.25 - 0.2 sin q)
    CHECK(obs[4] == doctest::Approx(L[0] + 0.12).epsilon(1e-3));
    CHECK(obs[5] == doctest::Approx(L[1] - 0.2 * std::cos(q)).epsilon(1e-3));
    CHECK(obs[6] == doctest::Approx(0.25 - 0.2 * std::sin(q)).epsilon(1e-3));
    CHECK(info.success == (std::fabs(-q - M_PI / 2) <= M_PI / 24));
    double s[3], s0[3];
    const double off[3] = {0, 0.055, 0.07}, w[3] = {4, 1, 4};
    for (int k = 0; k < 3; ++k) {
      s[k] = w[k] * (obs[k] + off[k] - obs[4 + k]);
      s0[k] = w[k] * (sim.init_tcp[k] + off[k] - k0[k]);
    }
    const double zero[3] = {0, 0, 0};
    double ready = tol_long_tail(dist(s, zero), 0, 0.02, dist(s0, zero));
    double in_place = tol_long_tail(dist(obs + 4, obs + 36), 0, 0.04, dist(k0, obs + 36));
    CHECK(info.reward == doctest::Approx(10 * ham(ready, in_place)));
    CHECK(info.obj_to_target == doctest::Approx(dist(s, zero)));
    CHECK(info.in_place_reward == doctest::Approx(tol_long_tail(std::fabs(-q - M_PI / 2), 0,
                                                                M_PI / 48, M_PI / 2 - M_PI / 12)));
  }
  // at rest the observed quaternion (x, y, z, w) is about (0.6628, -0.2473, 0.2471, 0.6622)
  sim.set_joint_qpos(j, 0.0);
  sim.forward();
  e->observe(obs);
  CHECK(obs[7] == doctest::Approx(0.6625).epsilon(2e-3));
  CHECK(obs[8] == doctest::Approx(-0.2472).epsilon(3e-3));
  CHECK(obs[9] == doctest::Approx(0.2472).epsilon(3e-3));
  CHECK(obs[10] == doctest::Approx(0.6625).epsilon(2e-3));
}

//---- the plate-slide family (P3.8-P3.10) ----

TEST_CASE("plate: 50 g on two soft-limited slides, flush with the table top") {
  auto e = make_env("plate-slide");
  Sim& sim = e->sim();
  const mjModel* m = sim.m;
  int jx = sim.joint("goal_slidex"), jy = sim.joint("goal_slidey");
  CHECK(m->body_mass[m->jnt_bodyid[jx]] == doctest::Approx(0.05));
  CHECK(m->jnt_range[2 * jx] == doctest::Approx(-0.2));
  CHECK(m->jnt_range[2 * jx + 1] == doctest::Approx(0.2));
  CHECK(m->jnt_range[2 * jy] == doctest::Approx(0.0));
  CHECK(m->jnt_range[2 * jy + 1] == doctest::Approx(0.3));
  // MuJoCo's default limit softness (spec P3.0.3)
  CHECK(m->jnt_solref[mjNREF * jx] == doctest::Approx(0.02));
  CHECK(m->jnt_solimp[mjNIMP * jx] == doctest::Approx(0.9));
  const double v[6] = {0, 0.6, 0, 0.05, 0.88, 0};
  double obs[39];
  e->reset(v, obs);
  CHECK(obs[4] == doctest::Approx(0.0));
  CHECK(obs[5] == doctest::Approx(0.6));
  CHECK(obs[6] == doctest::Approx(0.015));
  CHECK(obs[10] == doctest::Approx(1.0));
  CHECK(sim.body_pos(sim.body("puck_goal"))[0] == doctest::Approx(0.05));
  CHECK(sim.body_pos(sim.body("puck_goal"))[1] == doctest::Approx(0.88));
}

TEST_CASE("plate-slide, -side, -back: placement, success and the V2 rewards at set states") {
  struct Case {
    const char* name;
    double v[6];
    double q0[2];  // the slides after the reset
  } cases[] = {{"plate-slide", {0, 0.6, 0, -0.06, 0.87, 0}, {0, 0}},
               {"plate-slide-side", {0, 0.6, 0, -0.28, 0.58, 0}, {0, 0}},
               {"plate-slide-back", {0, 0.85, 0, 0.04, 0.6, 0.015}, {0, 0.15}}};
  for (const Case& c : cases) {
    auto e = make_env(c.name);
    Sim& sim = e->sim();
    double obs[39];
    e->reset(c.v, obs);
    int jx = sim.joint("goal_slidex"), jy = sim.joint("goal_slidey");
    CAPTURE(c.name);
    CHECK(sim.joint_qpos(jx) == doctest::Approx(c.q0[0]));
    CHECK(sim.joint_qpos(jy) == doctest::Approx(c.q0[1]));
    for (int k = 0; k < 3; ++k) CHECK(obs[36 + k] == doctest::Approx(c.v[3 + k]));
    bool slide = std::string(c.name) == "plate-slide";
    // the hand low beside the plate (tcp at z <= 0.03 for the side/back bonus) and high
    const double hands[2][3] = {{0.2, 0.5, 0.06}, {0.0, 0.5, 0.3}};
    for (double qx : {-0.25, -0.05, 0.03}) {
      for (double qy : {0.0, 0.1, 0.27}) {
        for (const auto& hand : hands) {
          sim.set_joint_qpos(jx, qx);
          sim.set_joint_qpos(jy, qy);
          place_hand(*e, hand);
          const double a[4] = {0, 0, 0, -1};
          StepInfo info = eval_now(*e, a, obs);
          double tcp[3];
          sim.tcp_center(tcp);
          const double* p = obs + 4;
          const double* g = obs + 36;
          double d = dist(p, g), tp = dist(tcp, p);
          double r;
          if (slide) {
            double in_place = tol_long_tail(d, 0, 0.05, dist(c.v, g));
            double reach = tol_long_tail(tp, 0, 0.05, dist(sim.init_tcp, c.v));
            r = 8 * ham(reach, in_place);
          } else {
            double in_place = tol_long_tail(d, 0, 0.05, dist(c.v, g) - 0.05);
            double reach = tol_long_tail(tp, 0, 0.05, dist(sim.init_tcp, c.v) - 0.05);
            r = tcp[2] <= 0.03 && tp < 0.07 ? 2 + 7 * in_place : 1.5 * reach;
          }
          CAPTURE(qx);
          CAPTURE(qy);
          CHECK(p[0] == doctest::Approx(qx));
          CHECK(p[1] == doctest::Approx(0.6 + qy));
          CHECK(info.success == (d <= 0.07));
          CHECK(info.grasp_success == 0);
          CHECK(info.reward == doctest::Approx(d < 0.05 ? 10.0 : r));
        }
      }
    }
  }
}

//---- push-back (P3.7) ----

TEST_CASE(
    "push-back: the target at the block's rest height; the caging reward with the pads "
    "aliased to the current ones") {
  auto e = make_env("push-back");
  Sim& sim = e->sim();
  const double v[6] = {0.03, 0.82, 0.02, -0.05, 0.64, 0.02};
  double obs[39];
  e->reset(v, obs);
  // rest height of the 4 cm cube, about 0.0199
  CHECK(obs[38] == doctest::Approx(0.02).epsilon(0.01));
  CHECK(obs[6] == doctest::Approx(obs[38]));
  CHECK(obs[36] == doctest::Approx(v[3]));
  CHECK(obs[4] == doctest::Approx(v[0]));
  const double o0[3] = {v[0], v[1], obs[38]};
  int j = sim.joint("objjoint");
  // the block moved toward the goal, the hand over it with the fingers in several states
  for (double f : {0.0, 0.5, 1.0}) {
    for (double y : {0.80, 0.72, 0.66}) {
      const double b[3] = {v[0], y, o0[2]};
      sim.set_free_joint_pos(j, b);
      const double hand[3] = {v[0], y, 0.065};
      place_hand(*e, hand);
      const double a[4] = {0, 0, 0, f};
      StepInfo info = eval_now(*e, a, obs);
      const double* p = obs + 4;
      double tcp[3];
      sim.tcp_center(tcp);
      const double* lp = sim.body_pos(sim.ids.leftpad);
      const double* rp = sim.body_pos(sim.ids.rightpad);
      double dl = lp[1] - p[1], dr = p[1] - rp[1];
      double ml = std::fabs(std::fabs(dl) - 0.05), mr = std::fabs(std::fabs(dr) - 0.05);
      double yc = ham(tol_long_tail(dr, 0.007, 0.05, mr), tol_long_tail(dl, 0.007, 0.05, ml));
      double yg = ham(tol_long_tail(dr, 0.007, 0.01, mr), tol_long_tail(dl, 0.007, 0.01, ml));
      double xzd = std::hypot(tcp[0] - p[0], tcp[2] - p[2]);
      double xzm = std::hypot(o0[0] - sim.init_tcp[0], o0[2] - sim.init_tcp[2]) - 0.01;
      double caging = ham(yc, tol_long_tail(xzd, 0, 0.01, xzm));
      double og = (caging + (caging > 0.95 ? yg : 0.0)) / 2;
      double d = dist(p, obs + 36), d0 = dist(o0, obs + 36);
      double in_place = tol_long_tail(d, 0, 0.05, d0);
      double r = ham(og, in_place);
      if (dist(p, tcp) < 0.01 && obs[3] > 0 && obs[3] < 0.55 && d0 - d > 0.01)
        r += 1 + 5 * in_place;
      if (d < 0.05) r = 10;
      CAPTURE(f);
      CAPTURE(y);
      CHECK(info.grasp_reward == doctest::Approx(og));
      CHECK(info.reward == doctest::Approx(r));
      CHECK(info.success == (d <= 0.07));
    }
  }
}

//---- pick-place-wall (P3.5) ----

TEST_CASE(
    "pick-place-wall: the wall's extent, the puck starting inside the table, the via-point "
    "reward") {
  auto e = make_env("pick-place-wall");
  Sim& sim = e->sim();
  const double* w = sim.m->body_pos + 3 * sim.body("wall");
  CHECK(w[0] == doctest::Approx(0.1));
  CHECK(w[1] == doctest::Approx(0.75));
  CHECK(w[2] == doctest::Approx(0.06));
  const double v[6] = {0.02, 0.62, 0.015, -0.03, 0.87, 0.2};
  double obs[39];
  e->reset(v, obs);
  CHECK(obs[6] == doctest::Approx(0.015));
  // contact pushes the puck up toward its rest height within a few steps
  const double idle[4] = {0, 0, 0, -1};
  StepInfo info;
  for (int t = 0; t < 10; ++t) e->step(idle, obs, &info);
  CHECK(obs[6] > 0.0175);
  int j = sim.joint("objjoint");
  // the puck held in the closed hand at points on the way; the hand's tcp on it
  const double pts[3][3] = {{0.02, 0.62, 0.1}, {0.0, 0.7, 0.26}, {-0.03, 0.8, 0.21}};
  for (const auto& pt : pts) {
    sim.set_free_joint_pos(j, pt);
    sim.forward();
    double tcp[3];
    sim.tcp_center(tcp);
    const double* hp = sim.hand_pos();
    const double hand[3] = {hp[0] + pt[0] - tcp[0], hp[1] + pt[1] - tcp[1], hp[2] + pt[2] - tcp[2]};
    place_hand(*e, hand);
    const double a[4] = {0, 0, 0, 1};
    info = eval_now(*e, a, obs);
    const double* p = obs + 4;
    const double* g = obs + 36;
    const double via[3] = {g[0], 0.77, 0.25};
    double sp = std::sqrt((p[0] - via[0]) * (p[0] - via[0]) + (p[1] - via[1]) * (p[1] - via[1]) +
                          9 * (p[2] - via[2]) * (p[2] - via[2]));
    double s0 = std::sqrt((v[0] - via[0]) * (v[0] - via[0]) + (v[1] - via[1]) * (v[1] - via[1]) +
                          9 * (v[2] - via[2]) * (v[2] - via[2]));
    double ip1 = tol_long_tail(sp, 0, 0.05, s0);
    double ip2 = tol_long_tail(dist(p, g), 0, 0.05, dist(v, g));
    double ig = ham(info.grasp_reward, ip1);
    sim.tcp_center(tcp);
    double r = ig;
    if (dist(p, tcp) < 0.02 && obs[3] > 0 && p[2] - 0.015 > v[2])
      r = p[1] > 0.75 ? ig + 5 + 3 * ip2 : ig + 1 + 4 * ip1;
    if (dist(p, g) < 0.05) r = 10;
    CAPTURE(pt[1]);
    CHECK(info.in_place_reward == doctest::Approx(ip2));
    CHECK(info.reward == doctest::Approx(r));
    CHECK(info.success == (dist(p, g) <= 0.07));
  }
}

//---- pick-out-of-hole (P3.6) ----

TEST_CASE(
    "pick-out-of-hole: the puck rests in the hole, the mocap may go 5 cm under the table, "
    "success and reward") {
  auto e = make_env("pick-out-of-hole");
  Sim& sim = e->sim();
  CHECK(e->task().spec().mocap_low[2] == doctest::Approx(-0.05));
  const double v[6] = {0, 0.75, 0.02, 0.05, 0.55, 0.2};
  double obs[39];
  e->reset(v, obs);
  const double idle[4] = {0, 0, 0, -1};
  StepInfo info;
  for (int t = 0; t < 10; ++t) e->step(idle, obs, &info);
  // on the hole's floor (the main table top), the quaternion as MuJoCo's (w, x, y, z)
  CHECK(obs[6] == doctest::Approx(0.0199).epsilon(3e-3));
  CHECK(obs[5] == doctest::Approx(0.75).epsilon(1e-3));
  CHECK(obs[7] == doctest::Approx(1.0));
  // a puck on the raised top beside the hole would stand 5.4 cm higher
  int j = sim.joint("objjoint");
  const double beside[3] = {0.3, 0.75, 0.1};
  sim.set_free_joint_pos(j, beside);
  sim.forward();
  for (int t = 0; t < 40; ++t) e->step(idle, obs, &info);
  CHECK(obs[6] == doctest::Approx(0.074).epsilon(0.02));
  // the puck held at points on the way out, the hand on it, the fingers at openness >= 0.33
  const double pts[3][3] = {{0, 0.75, 0.06}, {0.03, 0.62, 0.18}, {0.04, 0.56, 0.21}};
  for (const auto& pt : pts) {
    sim.set_free_joint_pos(j, pt);
    sim.forward();
    double tcp[3];
    sim.tcp_center(tcp);
    const double* hp = sim.hand_pos();
    const double hand[3] = {hp[0] + pt[0] - tcp[0], hp[1] + pt[1] - tcp[1], hp[2] + pt[2] - tcp[2]};
    place_hand(*e, hand);
    const double a[4] = {0, 0, 0, 0.1};
    info = eval_now(*e, a, obs);
    sim.tcp_center(tcp);
    const double* p = obs + 4;
    double d = dist(p, obs + 36);
    double in_place = tol_long_tail(d, 0, 0.02, dist(v, obs + 36));
    bool grasped = dist(p, tcp) < 0.04 && p[2] - 0.02 > v[2] && obs[3] >= 0.33;
    CAPTURE(pt[1]);
    CHECK(info.in_place_reward == doctest::Approx(in_place));
    CHECK(info.grasp_success == grasped);
    CHECK(info.success == (d <= 0.07));
    if (d < 0.05) CHECK(info.reward == 10.0);
    // the lift bonus 1 + 5 H(in_place, above_floor) lies in [1, 6]
    double base = ham(info.grasp_reward, in_place);
    if (d >= 0.05 && !grasped) CHECK(info.reward == doctest::Approx(base));
    if (d >= 0.05 && grasped) {
      CHECK(info.reward >= base + 1 - 1e-9);
      CHECK(info.reward <= base + 6 + 1e-9);
    }
  }
}

//---- our scenes against the genuine ones ----

TEST_CASE("part-3 observed points, quaternions and targets agree with the genuine scenes") {
  const std::string assets = kPart.genuine();
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  // the task's joint set to a few values (none for the free objects): the observation follows
  struct Case {
    const char* name;
    const char* joint_body;  // the body whose first joint is set, or nullptr
    double q[2];
  } cases[] = {{"handle-press", "handle_link", {-0.03, -0.08}},
               {"handle-pull-side", "handle_link", {-0.06, -0.02}},
               {"handle-pull", "handle_link", {-0.07, -0.03}},
               {"lever-pull", "lever_link1", {0.4, -1.2}},
               {"pick-place-wall", nullptr, {0, 0}},
               {"pick-out-of-hole", nullptr, {0, 0}},
               {"push-back", nullptr, {0, 0}},
               {"plate-slide", "puck_link", {0.1, -0.15}},
               {"plate-slide-side", "puck_link", {-0.1, 0.05}},
               {"plate-slide-back", "puck_link", {0.06, -0.04}}};
  for (const Case& c : cases) {
    auto vecs = mt50_vectors(c.name, 3);
    auto ours = make_env(c.name);
    auto gen = make_env(c.name, assets);
    for (int i = 0; i < 3; ++i) {
      double oo[39], og[39];
      ours->reset(vecs.data() + 6 * i, oo);
      gen->reset(vecs.data() + 6 * i, og);
      for (int step = 0; step < (c.joint_body ? 3 : 1); ++step) {
        if (step > 0) {
          for (SawyerEnv* e : {ours.get(), gen.get()}) {
            Sim& s = e->sim();
            // the plate's child body is unnamed in the genuine scene: the x slide's body
            int b = std::string(c.joint_body) == "puck_link"
                        ? s.m->jnt_bodyid[s.joint("goal_slidex")]
                        : s.body(c.joint_body);
            s.set_joint_qpos(s.m->body_jntadr[b], c.q[step - 1]);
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

namespace {
// the plate's contacts with each of the cage's first four colliders (the nets: back, left, roof,
// right, in Meta-World's order) with the plate's centre set to (x, y), after a forward pass; (4)
std::vector<int> plate_net_contacts(SawyerEnv& e, double x, double y) {
  Sim& s = e.sim();
  s.set_joint_qpos(s.joint("goal_slidex"), x);
  s.set_joint_qpos(s.joint("goal_slidey"), y - 0.6);
  s.forward();
  // the cage's body (unnamed in the genuine scene): the child of puck_goal
  const int goal = s.body("puck_goal");
  int cage = -1;
  for (int b = 0; b < s.m->nbody; ++b)
    if (s.m->body_parentid[b] == goal && b != goal) cage = b;
  REQUIRE(cage >= 0);
  std::vector<int> nets;
  for (int g = 0; g < s.m->ngeom && nets.size() < 4; ++g)
    if (s.m->geom_bodyid[g] == cage && s.m->geom_contype[g]) nets.push_back(g);
  REQUIRE(nets.size() == 4);
  const int plate = s.m->body_geomadr[s.m->jnt_bodyid[s.joint("goal_slidex")]];
  std::vector<int> count(4, 0);
  for (int i = 0; i < s.d->ncon; ++i) {
    const mjContact& c = s.d->contact[i];
    const bool plate_side = s.m->geom_bodyid[c.geom1] == s.m->geom_bodyid[plate] ||
                            s.m->geom_bodyid[c.geom2] == s.m->geom_bodyid[plate];
    for (int k = 0; k < 4; ++k)
      count[k] += plate_side && (c.geom1 == nets[k] || c.geom2 == nets[k]);
  }
  return count;
}
}  // namespace

TEST_CASE("plate-slide-side's nets are convex meshes: one contact per pair, as V2's") {
  const char* nets[] = {"cage_back_net", "cage_side_net_left", "cage_roof", "cage_side_net_right"};
  // vertices of our meshes: the nets 10 (their top ridges), the roof 8 (a box)
  const int vertices[] = {10, 10, 8, 10};
  const std::vector<double> vecs = mt50_vectors("plate-slide-side", 1);
  auto ours = make_env("plate-slide-side");
  double obs[39];
  ours->reset(vecs.data(), obs);
  const mjModel* m = ours->sim().m;
  for (int k = 0; k < 4; ++k) {
    const int g = ours->sim().geom(nets[k]);
    CHECK(m->geom_type[g] == mjGEOM_MESH);
    CHECK(m->mesh_vertnum[m->geom_dataid[g]] == vertices[k]);
  }
  // plate-slide's scene keeps the same nets as boxes (the meshes did not help there)
  auto slide = make_env("plate-slide");
  for (const char* n : nets) CHECK(slide->sim().m->geom_type[slide->sim().geom(n)] == mjGEOM_BOX);
  // the plate's centre on the back net's and each side net's centre (x, y): one contact with
  // that net, where a box gives two or more
  const std::string assets = kPart.genuine();
  auto gen = assets.empty() ? nullptr : make_env("plate-slide-side", assets);
  if (gen) gen->reset(vecs.data(), obs);
  for (int k : {0, 1, 3}) {
    const double* at = ours->sim().geom_pos(ours->sim().geom(nets[k]));
    const double x = at[0], y = at[1];
    CAPTURE(nets[k]);
    const std::vector<int> n = plate_net_contacts(*ours, x, y);
    CHECK(n[k] == 1);
    if (gen) CHECK(plate_net_contacts(*gen, x, y) == n);
  }
  // the box scene at the same offsets from its cage: more than one contact per pair
  slide->reset(mt50_vectors("plate-slide", 1).data(), obs);
  const double* back = slide->sim().geom_pos(slide->sim().geom("cage_back_net"));
  CHECK(plate_net_contacts(*slide, back[0], back[1])[0] >= 2);
}

//---- scripted experts (all part-3 tasks) ----

namespace {
// the part-3 tasks, the least expert success on our scenes and on the genuine ones (0.90, or
// the spec's measured rate for Meta-World's own policy where lower). handle-pull-side gets 0.8
// on ours: 49/50 on the MT50(seed=0) vectors but 8 of the first 10 fresh draws (seed 0) that
// stand in without the CSV (the hand pressing the light arm down while the fingers close)
struct ExpertCase {
  const char* name;
  double ours_min;
  double genuine_min;
};
const ExpertCase kExpertCases[] = {
    {"handle-press", 0.9, 0.9},     {"handle-pull-side", 0.8, 0.9}, {"handle-pull", 0.9, 0.9},
    {"push-back", 0.9, 0.9},        {"plate-slide", 0.9, 0.9},      {"plate-slide-side", 0.9, 0.9},
    {"plate-slide-back", 0.9, 0.9}, {"pick-place-wall", 0.9, 0.9},  {"pick-out-of-hole", 0.9, 0.9},
    {"lever-pull", 0.9, 0.9},
};
// PACO_P3_ONLY=name restricts the expert runs to one task (for the report's runs)
bool selected(const char* name) {
  const char* only = std::getenv("PACO_P3_ONLY");
  return !only || std::string(only) == name;
}
}  // namespace

TEST_CASE("part-3 experts succeed on our scenes; idle policies do not") {
  for (const ExpertCase& c : kExpertCases) {
    if (!selected(c.name)) continue;
    INFO(std::string(c.name));
    CHECK(kPart.expert_rate(c.name, "", kPart.episodes()) >= c.ours_min);
    CHECK_FALSE(idle_succeeds(c.name));
  }
}

TEST_CASE("part-3 experts succeed on the genuine scenes") {
  const std::string assets = kPart.genuine();
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  for (const ExpertCase& c : kExpertCases) {
    if (!selected(c.name)) continue;
    INFO(std::string(c.name));
    CHECK(kPart.expert_rate(c.name, assets, kPart.episodes()) >= c.genuine_min);
  }
}
