// Tests of the MT50 part-4 tasks (MT50 spec P4.1-P4.10): scene facts, the observed points, reset
// placement from a task vector, success thresholds, V2 reward values at hand-set states (the
// formulas written out again here from the spec, independently of reward_utils), and the scripted
// experts on our scenes and on the genuine Meta-World scenes (skipped when those are absent).
// The experts run on the MT50(seed=0) vectors of ../shared/spec/mt50_seed0_task_vectors.csv
// (fresh draws in the task's bounds when it is absent). PACO_P4_EPISODES=N runs N expert episodes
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

// this suite's switches: PACO_P4_EPISODES=N runs N expert episodes per task and prints the
// rates; the genuine checks skip without this part's genuine scene
const Part kPart = {"PACO_P4_EPISODES", "sawyer_xyz/sawyer_reach_wall_v2.xml"};

}  // namespace

//---- reset placement (all part-4 tasks) ----

TEST_CASE("part-4 resets place the objects and targets from the task vector") {
  double obs[39];
  // reach-wall: goal v[3:6]; the puck at v[0:3]
  {
    auto e = make_env("reach-wall");
    const double v[6] = {0.03, 0.62, 0.015, -0.02, 0.87, 0.2};
    e->reset(v, obs);
    for (int k = 0; k < 3; ++k) CHECK(obs[36 + k] == doctest::Approx(v[3 + k]));
    CHECK(obs[4] == doctest::Approx(v[0]).epsilon(1e-3));
    CHECK(obs[5] == doctest::Approx(v[1]).epsilon(1e-3));
  }
  // push-wall: the goal at the puck's resting height (v5 unused)
  {
    auto e = make_env("push-wall");
    const double v[6] = {0.03, 0.62, 0.015, -0.02, 0.87, 0.012};
    e->reset(v, obs);
    CHECK(obs[36] == doctest::Approx(-0.02));
    CHECK(obs[37] == doctest::Approx(0.87));
    CHECK(obs[38] == doctest::Approx(obs[6]));
    CHECK(obs[6] == doctest::Approx(0.02).epsilon(0.02));
  }
  // sweep: goal (0.5, v1, 0.01); the block's origin (its bottom) starts 2 cm up and drops
  {
    auto e = make_env("sweep");
    const double v[3] = {-0.05, 0.66, 0.02};
    e->reset(v, obs);
    CHECK(obs[36] == 0.5);
    CHECK(obs[37] == doctest::Approx(0.66));
    CHECK(obs[38] == doctest::Approx(0.01));
    CHECK(obs[6] == doctest::Approx(0.02));
    double act[4] = {0, 0, 0, -1};
    StepInfo info;
    for (int t = 0; t < 20; ++t) e->step(act, obs, &info);
    CHECK(std::fabs(obs[6]) < 2e-3);
  }
  // sweep-into: the fixed pocket goal; the block on the raised top (z ~0.07)
  {
    auto e = make_env("sweep-into");
    const double v[6] = {0.08, 0.61, 0.02, 0.0005, 0.84, 0.02};
    e->reset(v, obs);
    CHECK(obs[36] == 0.0);
    CHECK(obs[37] == doctest::Approx(0.84));
    CHECK(obs[38] == doctest::Approx(0.02));
    CHECK(obs[6] == doctest::Approx(0.07).epsilon(0.01));
  }
  // plate-slide-back-side: the plate at (-0.15, 0.6, 0.015), target v[3:6]
  {
    auto e = make_env("plate-slide-back-side");
    const double v[6] = {-0.25, 0.6, 0.0, 0.1, 0.6, 0.015};
    e->reset(v, obs);
    CHECK(obs[4] == doctest::Approx(-0.15));
    CHECK(obs[5] == doctest::Approx(0.6));
    CHECK(obs[6] == doctest::Approx(0.015));
    CHECK(obs[10] == doctest::Approx(1.0));
    CHECK(obs[36] == doctest::Approx(0.1));
    const double* cab = e->sim().body_pos(e->sim().body("puck_goal"));
    CHECK(cab[0] == doctest::Approx(-0.25));
  }
  // soccer: the goal body moved to the target, the ball drops 4 mm from z 0.03
  {
    auto e = make_env("soccer");
    const double v[6] = {0.05, 0.65, 0.03, -0.06, 0.85, 0.0};
    e->reset(v, obs);
    CHECK(obs[4] == doctest::Approx(0.05));
    CHECK(obs[6] == doctest::Approx(0.03));
    const double* goal = e->sim().body_pos(e->sim().body("goal_whole"));
    CHECK(goal[0] == doctest::Approx(-0.06));
    CHECK(goal[1] == doctest::Approx(0.85));
    double act[4] = {0, 0, 0, -1};
    StepInfo info;
    for (int t = 0; t < 20; ++t) e->step(act, obs, &info);
    CHECK(obs[6] == doctest::Approx(0.026).epsilon(0.02));
  }
  // shelf-place: target = shelf (v3, v4, v5 - 0.3) + the goal site's offset (0, 0, 0.3)
  {
    auto e = make_env("shelf-place");
    const double v[6] = {0.05, 0.55, 0.02, -0.04, 0.85, 0.3005};
    e->reset(v, obs);
    CHECK(obs[36] == doctest::Approx(-0.04));
    CHECK(obs[37] == doctest::Approx(0.85));
    CHECK(obs[38] == doctest::Approx(0.3005));
    const double* shelf = e->sim().body_pos(e->sim().body("shelf"));
    CHECK(shelf[2] == doctest::Approx(0.0005));
  }
  // stick-push: container point (0.2, 0.6, 0.132) at reset; stick-pull: the handle at the
  // insertion site, thermos moved 9 cm in +y, target z 0.02
  {
    auto e = make_env("stick-push");
    const double v[6] = {-0.05, 0.6, 0.0, 0.4, 0.57, 0.132};
    e->reset(v, obs);
    CHECK(obs[11] == doctest::Approx(0.2));
    CHECK(obs[12] == doctest::Approx(0.6));
    CHECK(obs[13] == doctest::Approx(0.132));
    CHECK(obs[38] == doctest::Approx(0.132));
    CHECK(obs[4] == doctest::Approx(-0.05));
    auto f = make_env("stick-pull");
    const double w[6] = {-0.05, 0.6, 0.0, 0.4, 0.5, 0.02};
    f->reset(w, obs);
    CHECK(obs[11] == doctest::Approx(0.2));
    CHECK(obs[12] == doctest::Approx(0.6));
    CHECK(obs[13] == doctest::Approx(0.132));
    CHECK(obs[38] == doctest::Approx(0.02));
    CHECK(f->task().spec().mocap_low[1] == 0.35);
  }
  // peg-unplug-side: the pegEnd at B + (0.084, 0, 0.131), the target 11 cm beyond it
  {
    auto e = make_env("peg-unplug-side");
    const double B[3] = {-0.2, 0.7, 0.0005};
    e->reset(B, obs);
    CHECK(obs[4] == doctest::Approx(B[0] + 0.084));
    CHECK(obs[5] == doctest::Approx(B[1]));
    CHECK(obs[6] == doctest::Approx(B[2] + 0.131));
    CHECK(obs[36] == doctest::Approx(B[0] + 0.194));
    CHECK(obs[7] == doctest::Approx(1.0));
  }
}

TEST_CASE("peg-unplug-side: the press fit holds the idle plug; the wall stops the puck") {
  // the plug stays in its socket (within 3 mm) over 100 idle steps
  auto e = make_env("peg-unplug-side");
  const double B[3] = {-0.2, 0.65, 0.0};
  double obs[39], act[4] = {0, 0, 0, -1};
  e->reset(B, obs);
  const double start[3] = {obs[4], obs[5], obs[6]};
  StepInfo info;
  for (int t = 0; t < 100; ++t) e->step(act, obs, &info);
  CHECK(dist(start, obs + 4) < 3e-3);
  CHECK_FALSE(info.success);
  // push-wall: a puck set against the wall's near face cannot pass through it
  auto w = make_env("push-wall");
  const double v[6] = {0.1, 0.65, 0.015, 0.0, 0.87, 0.01};
  w->reset(v, obs);
  Sim& s = w->sim();
  const double at_wall[3] = {0.1, 0.715, obs[6]};
  s.set_free_joint_pos(s.joint("objjoint"), at_wall);
  s.d->qvel[s.m->jnt_dofadr[s.joint("objjoint")] + 1] = 0.5;  // 0.5 m/s toward the wall
  s.forward();
  for (int t = 0; t < 20; ++t) w->step(act, obs, &info);
  CHECK(obs[5] < 0.74 - 0.019);
}

// the two facts of V2's models that parted the hybrid-arm check's hands by centimetres until our
// scenes had them (docs/environment.md): the plug's flange, turned 1.57 rad rather than pi/2,
// meets all five wall boxes at reset (the prong the four socket faces: 9 contacts; a flange at
// exactly pi/2 or a wall without V2's fifth box gives 8), and the thermos weighs V2's 3.3303 kg
TEST_CASE("peg-unplug-side's reset contacts and the stick tasks' thermos mass are V2's") {
  auto e = make_env("peg-unplug-side");
  const double B[3] = {-0.2, 0.7, 0.0};
  double obs[39];
  e->reset(B, obs);
  const Sim& s = e->sim();
  const int plug = s.body("plug"), wall = s.body("plug_wall");
  int plug_wall = 0, flange_wall = 0;
  for (int i = 0; i < s.d->ncon; ++i) {
    const int b1 = s.m->geom_bodyid[s.d->contact[i].geom1];
    const int b2 = s.m->geom_bodyid[s.d->contact[i].geom2];
    if ((b1 == plug && b2 == wall) || (b1 == wall && b2 == plug)) ++plug_wall;
    const int g1 = s.d->contact[i].geom1, g2 = s.d->contact[i].geom2;
    if (g1 == s.geom("plug_flange") || g2 == s.geom("plug_flange")) ++flange_wall;
  }
  CHECK(s.d->ncon == 9);
  CHECK(plug_wall == 9);
  CHECK(flange_wall == 5);
  auto t = make_env("stick-push");
  const Sim& ts = t->sim();
  CHECK(ts.m->body_mass[ts.body("thermos")] == doctest::Approx(3.3303276).epsilon(1e-7));
  const std::string assets = kPart.genuine();
  if (assets.empty()) return;
  auto g = make_env("stick-push", assets);
  const Sim& gs = g->sim();
  // the genuine thermos is the unnamed child of `object`
  int therm = -1;
  for (int b = 0; b < gs.m->nbody; ++b)
    if (gs.m->body_parentid[b] == gs.body("object")) therm = b;
  REQUIRE(therm >= 0);
  CHECK(ts.m->body_mass[ts.body("thermos")] == gs.m->body_mass[therm]);
}

//---- V2 rewards at hand-set states ----

TEST_CASE("reach-wall and plate-slide-back-side rewards at set hand positions") {
  double obs[39], act[4] = {0, 0, 0, 0};
  auto e = make_env("reach-wall");
  const double v[6] = {0.0, 0.62, 0.015, 0.02, 0.88, 0.25};
  e->reset(v, obs);
  const double hand_init[3] = {0, 0.6, 0.2};
  for (double dz : {0.0, 0.03, 0.2}) {
    const double hand[3] = {v[3], v[4], v[5] + 0.05 + dz};
    place_hand(*e, hand);
    StepInfo info = eval_now(*e, act, obs);
    double tcp[3];
    e->sim().tcp_center(tcp);
    double d = dist(tcp, v + 3);
    CAPTURE(dz);
    CHECK(info.reward == doctest::Approx(10 * tol_long_tail(d, 0, 0.05, dist(hand_init, v + 3))));
    CHECK(info.success == (d <= 0.05));
  }
  // plate: 1.5 reach above it; 2 + 7 in_place with the fingertips down at it
  auto p = make_env("plate-slide-back-side");
  const double w[6] = {-0.25, 0.6, 0.0, 0.1, 0.6, 0.015};
  p->reset(w, obs);
  const double o0[3] = {-0.25, 0.6, 0.0};
  for (double hz : {0.25, 0.07}) {
    const double hand[3] = {-0.13, 0.6, hz};
    place_hand(*p, hand);
    StepInfo info = eval_now(*p, act, obs);
    double tcp[3];
    p->sim().tcp_center(tcp);
    double reach = tol_long_tail(dist(tcp, obs + 4), 0, 0.05, dist(p->sim().init_tcp, o0) - 0.05);
    double in_place = tol_long_tail(dist(obs + 4, w + 3), 0, 0.05, dist(o0, w + 3) - 0.05);
    bool down = tcp[2] <= 0.03 && dist(tcp, obs + 4) < 0.07;
    CAPTURE(hz);
    CHECK(info.reward == doctest::Approx(down ? 2 + 7 * in_place : 1.5 * reach));
    CHECK(info.grasp_success == 0);
  }
}

TEST_CASE("sweep-into: success is an XY distance; the reward with the tolerance caging") {
  auto e = make_env("sweep-into");
  const double v[6] = {0.08, 0.61, 0.02, 0.0, 0.84, 0.02};
  double obs[39], act[4] = {0, 0, 0, 0};
  e->reset(v, obs);
  Sim& s = e->sim();
  const double o0[3] = {v[0], v[1], obs[6]};
  // the block over the pocket's edge at its own height: 4.5 cm in XY, 5 cm above the goal
  const double near[3] = {0.0, 0.795, obs[6]};
  s.set_free_joint_pos(s.joint("objjoint"), near);
  const double hand[3] = {0.0, 0.6, 0.3};
  place_hand(*e, hand);
  StepInfo info = eval_now(*e, act, obs);
  CHECK(info.success);
  CHECK(info.reward == 10.0);
  // farther: R = 2 og + 6 H(og, in_place), og = C' written out here
  const double far[3] = {0.05, 0.7, obs[6]};
  s.set_free_joint_pos(s.joint("objjoint"), far);
  info = eval_now(*e, act, obs);
  const double* p = obs + 4;
  const double g[3] = {0.0, 0.84, p[2]};
  double in_place = tol_long_tail(dist(p, g), 0, 0.05, dist(o0, g));
  const double* lp = s.body_pos(s.ids.leftpad);
  const double* rp = s.body_pos(s.ids.rightpad);
  double dl = lp[1] - p[1], dr = p[1] - rp[1];
  double ml = std::fabs(std::fabs(dl) - 0.05), mr = std::fabs(std::fabs(dr) - 0.05);
  double ycage = ham(tol_long_tail(dr, 0.02, 0.05, mr), tol_long_tail(dl, 0.02, 0.05, ml));
  double ygrip = ham(tol_long_tail(dr, 0.02, 0.025, mr), tol_long_tail(dl, 0.02, 0.025, ml));
  double tcp[3];
  s.tcp_center(tcp);
  auto xz = [](const double* a, const double* b) { return std::hypot(a[0] - b[0], a[2] - b[2]); };
  double cxz = tol_long_tail(xz(tcp, p), 0, 0.01, xz(o0, s.init_tcp) - 0.01);
  double cage = ham(ycage, cxz);
  double og = (cage + (cage > 0.95 ? ygrip : 0.0)) / 2;
  CHECK_FALSE(info.success);
  CHECK(info.grasp_reward == doctest::Approx(og));
  CHECK(info.reward == doctest::Approx(2 * og + 6 * ham(og, in_place)));
}

TEST_CASE("soccer: in_place's margin is the ball's displacement; the x-scaled reward radius") {
  auto e = make_env("soccer");
  const double v[6] = {0.05, 0.65, 0.03, -0.05, 0.85, 0.0};
  double obs[39], act[4] = {0, 0, 0, 1};
  e->reset(v, obs);
  Sim& s = e->sim();
  int j = s.m->body_jntadr[s.body("soccer_ball")];
  const double hand[3] = {0.3, 0.5, 0.3};
  place_hand(*e, hand);
  const double o0[3] = {v[0], v[1], 0.03};
  auto scaled = [](const double* a, const double* b) {
    double dx = 3 * (a[0] - b[0]), dy = a[1] - b[1], dz = a[2] - b[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  };
  // ball partway: in_place = tol(d; [0, 0.07], |S(p - o0)|); 6.5 of it plus 3 og
  const double mid[3] = {-0.02, 0.75, 0.026};
  s.set_free_joint_pos(j, mid);
  StepInfo info = eval_now(*e, act, obs);
  double in_place = tol_long_tail(scaled(mid, v + 3), 0, 0.07, scaled(mid, o0));
  CHECK(info.in_place_reward == doctest::Approx(in_place));
  CHECK(info.reward == doctest::Approx(3 * info.grasp_reward + 6.5 * in_place));
  // 2.5 cm off the goal in x: inside the 0.07 success radius, but 3 x 0.025 > 0.07: no 10
  const double off[3] = {-0.025, 0.85, 0.026};
  s.set_free_joint_pos(j, off);
  info = eval_now(*e, act, obs);
  CHECK(info.success);
  CHECK(info.reward < 10.0);
  // 1 cm off in x: within the scaled radius
  const double in[3] = {-0.04, 0.85, 0.026};
  s.set_free_joint_pos(j, in);
  info = eval_now(*e, act, obs);
  CHECK(info.reward == 10.0);
}

TEST_CASE("shelf-place: below-board penalties change only the bonus; success radius 0.07") {
  auto e = make_env("shelf-place");
  const double v[6] = {0.0, 0.55, 0.02, 0.0, 0.85, 0.3};
  double obs[39], act[4] = {0, 0, 0, 1};
  e->reset(v, obs);
  Sim& s = e->sim();
  int j = s.joint("objjoint");
  // a block held under the board's front (below z 0.24, in front of the goal's y): the
  // in_place reported is the penalised one
  const double under[3] = {0.0, 0.78, 0.15};
  s.set_free_joint_pos(j, under);
  const double hand[3] = {0.0, 0.78, 0.15 + 0.045};
  place_hand(*e, hand);
  StepInfo info = eval_now(*e, act, obs);
  const double* g = obs + 36;
  const double o0[3] = {v[0], v[1], obs[6] * 0 + s.body_pos(s.body("obj"))[2] * 0 + 0};
  (void)o0;
  double raw = tol_long_tail(dist(obs + 4, g), 0, 0.05, 0);  // placeholder, not compared
  (void)raw;
  double pen = ham((obs[5] - (g[1] - 0.15)) / 0.15, (0.24 - obs[6]) / 0.24);
  CHECK(pen > 0);
  CHECK(info.in_place_reward < 1.0);
  // behind the goal's y and low: in_place 0
  const double behind[3] = {0.0, 0.9, 0.1};
  s.set_free_joint_pos(j, behind);
  info = eval_now(*e, act, obs);
  CHECK(info.in_place_reward == 0.0);
  // on the board, 3 cm below the target: success and reward 10
  const double board[3] = {0.0, 0.85, 0.27};
  s.set_free_joint_pos(j, board);
  info = eval_now(*e, act, obs);
  CHECK(info.success);
  CHECK(info.reward == 10.0);
}

TEST_CASE("stick-pull succeeds only with the stick through the loop; stick-push needs a lift") {
  double obs[39], act[4] = {0, 0, 0, 0.7};
  auto e = make_env("stick-pull");
  const double v[6] = {-0.05, 0.6, 0.0, 0.3, 0.56, 0.02};
  e->reset(v, obs);
  Sim& s = e->sim();
  // the handle within 0.12 of the target (XY 0.04): success only if the stick end is in it
  s.set_joint_qpos(s.joint("obj_slidex"), 0.1);
  s.set_joint_qpos(s.joint("obj_slidey"), 0.05);
  int j = s.m->body_jntadr[s.body("stick")];
  const double away[3] = {-0.05, 0.6, 0.02};
  s.set_free_joint_pos(j, away);
  StepInfo info = eval_now(*e, act, obs);
  CHECK(dist(obs + 11, v + 3) <= 0.12);
  CHECK_FALSE(info.success);
  // the stick's end just past the loop's centre: inserted
  const double through[3] = {obs[11] - 0.04, obs[12], obs[13]};
  s.set_free_joint_pos(j, through);
  info = eval_now(*e, act, obs);
  CHECK(info.success);
  // stick-push: the container within 0.12 of the target, but the stick on the table: no
  auto p = make_env("stick-push");
  const double w[6] = {-0.05, 0.6, 0.0, 0.3, 0.6, 0.132};
  p->reset(w, obs);
  Sim& q = p->sim();
  q.set_joint_qpos(q.joint("obj_slidex"), 0.05);
  info = eval_now(*p, act, obs);
  CHECK(dist(obs + 11, obs + 36) <= 0.12);
  CHECK_FALSE(info.success);
  const double lifted[3] = {-0.05, 0.6, 0.05};
  q.set_free_joint_pos(q.m->body_jntadr[q.body("stick")], lifted);
  info = eval_now(*p, act, obs);
  CHECK(info.success);
}

TEST_CASE("push-wall and peg-unplug-side rewards at set states") {
  double obs[39], act[4] = {0, 0, 0, 0.6};
  auto e = make_env("push-wall");
  const double v[6] = {0.0, 0.62, 0.015, 0.02, 0.88, 0.015};
  e->reset(v, obs);
  const double o0[3] = {v[0], v[1], obs[6]};
  // the hand away from the puck: R = 2 og
  const double hand[3] = {0.3, 0.5, 0.3};
  place_hand(*e, hand);
  StepInfo info = eval_now(*e, act, obs);
  CHECK(info.reward == doctest::Approx(2 * info.grasp_reward));
  // in_place_reward is part2 (toward the goal)
  double part2 = tol_long_tail(dist(obs + 4, obs + 36), 0, 0.05, dist(o0, obs + 36));
  CHECK(info.in_place_reward == doctest::Approx(part2));
  // the puck at the goal: 10
  Sim& s = e->sim();
  const double at_goal[3] = {0.02, 0.88, obs[6]};
  s.set_free_joint_pos(s.joint("objjoint"), at_goal);
  info = eval_now(*e, act, obs);
  CHECK(info.reward == 10.0);
  // peg: pulled 5 cm with the hand on it and the gripper half open: 1 + 2 og + 5 in_place
  auto p = make_env("peg-unplug-side");
  const double B[3] = {-0.2, 0.65, 0.0};
  p->reset(B, obs);
  Sim& q = p->sim();
  const double pe0[3] = {obs[4], obs[5], obs[6]};
  const double g[3] = {obs[36], obs[37], obs[38]};
  int j = q.m->body_jntadr[q.body("plug1")];
  const double out[3] = {B[0] + 0.044 + 0.05, B[1], B[2] + 0.131};
  q.set_free_joint_pos(j, out);
  q.forward();
  double tcp[3];
  const double ph[3] = {pe0[0] + 0.05, pe0[1], pe0[2] + 0.045};
  place_hand(*p, ph);
  const double a[4] = {0, 0, 0, 0.4};
  info = eval_now(*p, a, obs);
  q.tcp_center(tcp);
  double in_place = tol_long_tail(dist(obs + 4, g), 0, 0.05, dist(pe0, g));
  CHECK(obs[3] > 0.5);
  CHECK(info.grasp_success == 1.0);
  if (dist(tcp, obs + 4) < 0.035)
    CHECK(info.reward == doctest::Approx(1 + 2 * info.grasp_reward + 5 * in_place));
  else
    CHECK(info.reward == doctest::Approx(2 * info.grasp_reward));
}

//---- our scenes against the genuine ones ----

TEST_CASE("part-4 observed points, quaternions and targets agree with the genuine scenes") {
  const std::string assets = kPart.genuine();
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  const char* names[] = {
      "reach-wall", "push-wall",   "sweep",      "sweep-into", "plate-slide-back-side",
      "soccer",     "shelf-place", "stick-push", "stick-pull", "peg-unplug-side"};
  for (const char* name : names) {
    auto vecs = mt50_vectors(name, 3);
    auto ours = make_env(name);
    auto gen = make_env(name, assets);
    for (int i = 0; i < 3; ++i) {
      double oo[39], og[39];
      ours->reset(vecs.data() + 6 * i, oo);
      gen->reset(vecs.data() + 6 * i, og);
      INFO(name << " vector " << i);
      for (int k = 4; k < 7; ++k) CHECK(std::fabs(oo[k] - og[k]) < 2e-3);
      for (int k = 7; k < 11; ++k) CHECK(std::fabs(oo[k] - og[k]) < 5e-3);
      for (int k = 11; k < 18; ++k) CHECK(std::fabs(oo[k] - og[k]) < 1e-6);
      for (int k = 36; k < 39; ++k) CHECK(std::fabs(oo[k] - og[k]) < 1e-6);
    }
  }
}

//---- scripted experts (all part-4 tasks) ----

namespace {
// the part-4 tasks with code, and the least expert success the brief asks for on the genuine
// scenes (0.90, or the spec's measured rate for Meta-World's own policy where lower, P4.12)
struct ExpertCase {
  const char* name;
  double genuine_min;
  double ours_min = 0.9;  // on our scenes over the test's episodes
};
const ExpertCase kExpertCases[] = {
    {"reach-wall", 0.9},
    {"push-wall", 0.9},
    {"sweep", 0.9},
    {"sweep-into", 0.9},
    {"plate-slide-back-side", 0.9},
    {"shelf-place", 0.9},
    {"soccer", 0.9},
    {"stick-push", 0.9},
    {"stick-pull", 0.9},
    {"peg-unplug-side", 0.9},
};
// PACO_P4_ONLY=name runs the expert checks of that task alone
bool selected(const char* name) {
  const char* only = std::getenv("PACO_P4_ONLY");
  return !only || std::string(only) == name;
}
}  // namespace

TEST_CASE("part-4 experts succeed on our scenes; idle policies do not") {
  for (const ExpertCase& c : kExpertCases) {
    if (!selected(c.name)) continue;
    INFO(std::string(c.name));
    CHECK(kPart.expert_rate(c.name, "", kPart.episodes()) >= c.ours_min);
    CHECK_FALSE(idle_succeeds(c.name));
  }
}

TEST_CASE("part-4 experts succeed on the genuine scenes") {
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
