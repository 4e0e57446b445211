// Tests of the ten MT50 tasks of the spec's part 1 (assembly, basketball, bin-picking, box-close,
// button-press-topdown-wall, button-press, button-press-wall, coffee-button, coffee-pull,
// coffee-push): scene facts, reset placement from MT50(seed=0) vectors, observation layout, V2
// rewards at hand-placed states against formulas written out here (independently of
// reward_utils), success thresholds, and the scripted experts on our scenes and on the genuine
// ones (skipped when ../shared/metaworld_v2_assets is absent).
//
// Expert episodes per task: 10 by default (fast); PACO_EXPERT_EPISODES=50 gives the report's
// 50-episode numbers (printed per task).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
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

// the 50 MT50(seed=0) vectors of a task, one vector of 6 each (fresh draws without the CSV)
std::vector<std::vector<double>> task_vectors(const std::string& name) {
  const std::vector<double> flat = mt50_vectors(name, kGoalsPerTask);
  std::vector<std::vector<double>> out;
  for (int i = 0; i < kGoalsPerTask; ++i) out.emplace_back(&flat[6 * i], &flat[6 * i] + 6);
  return out;
}

//---- the reward formulas of MT10 spec §1.9, written out again for the checks ----

double ref_tol(double x, double lo, double hi, double margin) {
  if (x >= lo && x <= hi) return 1.0;
  if (margin == 0) return 0.0;
  double d = (x < lo ? lo - x : x - hi) / margin;
  return 1.0 / (1.0 + 9.0 * d * d);  // long_tail
}

void ref_tcp(const Sim& s, double out[3]) {
  const double* r = s.site_pos(s.site("rightEndEffector"));
  const double* l = s.site_pos(s.site("leftEndEffector"));
  for (int k = 0; k < 3; ++k) out[k] = (r[k] + l[k]) / 2;
}

// the base caging reward C(a, p; r, s, rho, xi, e) of spec §1.9 / P1.0.2, current pads
double ref_caging(const Sim& s, double a3, const double* p, const double* o0, double r,
                  double pad_s, double rho, double xi, double effort, bool high, bool medium) {
  const double* lp = s.body_pos(s.body("leftpad"));
  const double* rp = s.body_pos(s.body("rightpad"));
  double cl =
      ref_tol(std::fabs(lp[1] - p[1]), r, pad_s, std::fabs(std::fabs(lp[1] - o0[1]) - pad_s));
  double cr =
      ref_tol(std::fabs(rp[1] - p[1]), r, pad_s, std::fabs(std::fabs(rp[1] - o0[1]) - pad_s));
  double tcp[3];
  ref_tcp(s, tcp);
  double xz = std::hypot(tcp[0] - p[0], tcp[2] - p[2]);
  double xz_margin = std::hypot(o0[0] - s.init_tcp[0], o0[2] - s.init_tcp[2]) - xi;
  double caging = ham(ham(cl, cr), ref_tol(xz, 0, xi, xz_margin));
  double closed = std::min(std::max(0.0, a3), effort) / effort;
  double gripping = caging > 0.97 ? closed : 0.0;
  double out = ham(caging, gripping);
  if (high) out = (out + caging) / 2;
  if (medium) {
    double margin = std::fabs(dist(o0, s.init_tcp) - rho);
    out = (out + ref_tol(dist(p, tcp), 0, rho, margin)) / 2;
  }
  return out;
}

// put our free-floating hand (and the mocap) at a position, fingers as they are, and recompute
void place_hand(SawyerEnv& env, double x, double y, double z) {
  Sim& s = env.sim();
  int j = s.joint("hand_free");
  double* q = s.d->qpos + s.m->jnt_qposadr[j];
  q[0] = x, q[1] = y, q[2] = z;
  q[3] = std::sqrt(0.5), q[4] = 0, q[5] = std::sqrt(0.5), q[6] = 0;
  for (int k = 0; k < 6; ++k) s.d->qvel[s.m->jnt_dofadr[j] + k] = 0;
  double* mp = s.d->mocap_pos + 3 * s.ids.mocap;
  mp[0] = x, mp[1] = y, mp[2] = z;
  s.forward();
}

// close (+1) or open (-1) the fingers fully, then recompute
void set_fingers(SawyerEnv& env, double closed) {
  Sim& s = env.sim();
  s.d->qpos[s.m->jnt_qposadr[s.ids.r_close]] = closed > 0 ? 0.04 : 0.0;
  s.d->qpos[s.m->jnt_qposadr[s.ids.l_close]] = closed > 0 ? -0.03 : 0.0;
  s.forward();
}

// observation and evaluation of the current (hand-placed) state
StepInfo observe_and_evaluate(SawyerEnv& env, const double act[4], double obs[39]) {
  env.observe(obs);
  return env.task().evaluate(env.sim(), act, obs);
}

// this suite's switches: PACO_EXPERT_EPISODES=N runs N expert episodes per task (default 10)
const Part kPart = {"PACO_EXPERT_EPISODES", "sawyer_xyz/sawyer_reach_v2.xml"};

// the expert's success on our scene (>= ours_min) and on the genuine one (>= genuine_min)
void check_expert(const std::string& name, double ours_min, double genuine_min) {
  const int n = kPart.episodes();
  double first = 0;
  double ours = expert_rate(name, "", n, &first);
  std::printf("expert %-26s ours    %3d episodes: success %.2f, mean first step %.0f\n",
              name.c_str(), n, ours, first);
  CHECK(ours >= ours_min);
  const std::string genuine = kPart.genuine();
  if (genuine.empty()) {
    MESSAGE("genuine scenes absent (../shared/metaworld_v2_assets): skipped for " << name);
    return;
  }
  double gen = expert_rate(name, genuine, n, &first);
  std::printf("expert %-26s genuine %3d episodes: success %.2f, mean first step %.0f\n",
              name.c_str(), n, gen, first);
  CHECK(gen >= genuine_min);
}

}  // namespace

//---- the registry rows ----

TEST_CASE("mt50 part 1: the implemented tasks are in the MT50 table with their specs") {
  const char* names[] = {"button-press-topdown-wall",
                         "button-press",
                         "button-press-wall",
                         "coffee-button",
                         "coffee-pull",
                         "coffee-push",
                         "bin-picking",
                         "basketball",
                         "assembly",
                         "box-close"};
  for (const char* n : names) {
    CAPTURE(n);
    int i = mt50_index(n);
    REQUIRE(i >= 0);
    CHECK(mt50_task_available(i));
    auto t = make_task(n);
    CHECK(std::string(t->spec().name) == n);
    // the MT50 seed-0 vectors lie inside the spec's float32 bounds
    for (const auto& v : task_vectors(n))
      for (int k = 0; k < t->spec().vec_dim; ++k) {
        CHECK(v[k] >= (double)t->spec().vec_low[k]);
        CHECK(v[k] <= (double)t->spec().vec_high[k]);
      }
  }
}

//---- button-press-topdown-wall ----

TEST_CASE("button-press-topdown-wall: stale target and first observation, V2 reward, expert") {
  auto env = make_env("button-press-topdown-wall");
  Sim& s = env->sim();
  auto vecs = task_vectors("button-press-topdown-wall");
  double obs[39];
  // first reset: target and observed point from the scene's layout (0, 0.85, 0.12)
  env->reset(vecs[0].data(), obs);
  // the wall: a static board x 0..0.2, y 0.69..0.71, z 0..0.15
  int wall = s.geom("wall_board");
  CHECK(s.geom_pos(wall)[0] == doctest::Approx(0.1));
  CHECK(s.geom_pos(wall)[1] == doctest::Approx(0.7));
  CHECK(s.geom_pos(wall)[2] == doctest::Approx(0.075));
  CHECK(s.m->geom_size[3 * wall + 0] == 0.1);
  CHECK(s.m->geom_size[3 * wall + 1] == 0.01);
  CHECK(s.m->geom_size[3 * wall + 2] == 0.075);
  CHECK(s.m->geom_contype[wall] == 0);
  CHECK(s.m->geom_conaffinity[wall] == 1);
  const double* g = env->task().target();
  CHECK(std::fabs(g[0]) < 1e-9);
  CHECK(g[1] == doctest::Approx(0.8499).epsilon(1e-4));
  CHECK(g[2] == doctest::Approx(0.22).epsilon(1e-6));
  CHECK(obs[5] == doctest::Approx(0.85).epsilon(1e-3));
  CHECK(obs[6] == doctest::Approx(0.3135).epsilon(1e-3));
  for (int k = 0; k < 3; ++k) CHECK(obs[36 + k] == g[k]);
  // one step later the point is at the new box
  double act0[4] = {0, 0, 0, -1};
  StepInfo info;
  env->step(act0, obs, &info);
  CHECK(std::fabs(obs[4] - vecs[0][0]) < 1e-3);
  CHECK(std::fabs(obs[5] - vecs[0][1]) < 1e-3);
  // second reset: the target is the first vector's hole, at z 0.215
  env->reset(vecs[1].data(), obs);
  CHECK(g[0] == doctest::Approx(vecs[0][0]).epsilon(1e-6));
  // the hole 0.1 along the box's local -y, turned -1.57 (not -pi/2) about x
  CHECK(g[1] == doctest::Approx(vecs[0][1] - 0.1 * std::cos(-1.57)).epsilon(1e-12));
  CHECK(g[2] == doctest::Approx(0.215).epsilon(1e-6));
  CHECK(std::fabs(obs[4] - vecs[0][0]) < 1e-3);

  // the topdown reward at hand-placed states (box at vecs[1] after a forward)
  s.forward();
  int btn = s.joint("btnbox_joint");
  EpisodeState ep = env->task().episode_state();
  REQUIRE(ep.n == 4);
  CHECK(ep.data[3] == doctest::Approx(0.0935).epsilon(1e-4));
  struct State {
    double q, hx, hy, hz;
    double grip;
  };
  const State states[] = {
      {0.0, 0.05, -0.2, 0.2, -1.0}, {0.0, 0.0, 0.0, 0.045, 1.0}, {-0.075, 0.0, -0.01, 0.05, -1.0}};
  for (const State& st : states) {
    s.set_joint_qpos(btn, st.q);
    s.forward();
    const double* bb = s.body_pos(s.body("button"));
    double p[3] = {bb[0], bb[1], bb[2] + 0.193};
    place_hand(*env, p[0] + st.hx, p[1] + st.hy, p[2] + st.hz);
    set_fingers(*env, st.grip);
    double act[4] = {0, 0, 0, st.grip};
    info = observe_and_evaluate(*env, act, obs);
    double tcp[3];
    ref_tcp(s, tcp);
    double d = dist(p, tcp), dz = std::fabs(g[2] - p[2]);
    double near = ref_tol(d, 0, 0.01, dist(p, s.init_tcp));
    double pressed = ref_tol(dz, 0, 0.005, ep.data[3]);
    double r = 5 * ham(1 - obs[3], near) + (d <= 0.03 ? 5 * pressed : 0);
    CAPTURE(st.q);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.success == (dz <= 0.02));
    CHECK(info.obj_to_target == doctest::Approx(dz).epsilon(1e-9));
  }
  // success at the point 2 cm above the target, give or take 1 mm
  s.set_joint_qpos(btn, 0);
  s.forward();
  const double rest_z = s.body_pos(s.body("button"))[2] + 0.193;
  for (double side : {-0.001, 0.001}) {
    double q = g[2] + 0.02 + side - rest_z;
    s.set_joint_qpos(btn, q);
    s.forward();
    double act[4] = {0, 0, 0, -1};
    CHECK(observe_and_evaluate(*env, act, obs).success == (side < 0));
  }
  check_expert("button-press-topdown-wall", 0.9, 0.9);
}

//---- button-press and button-press-wall ----

TEST_CASE("button-press: unturned box, fresh target, V2 reward (openness factor), expert") {
  auto env = make_env("button-press");
  Sim& s = env->sim();
  auto vecs = task_vectors("button-press");
  double obs[39];
  env->reset(vecs[2].data(), obs);
  const double* v = vecs[2].data();
  const double* g = env->task().target();
  // target = hole = B + (0, -0.1, 0); point = button + (0, -0.193, 0); quaternion identity
  CHECK(g[0] == doctest::Approx(v[0]).epsilon(1e-12));
  CHECK(g[1] == doctest::Approx(v[1] - 0.1).epsilon(1e-12));
  CHECK(g[2] == doctest::Approx(v[2]).epsilon(1e-12));
  CHECK(obs[4] == doctest::Approx(v[0]).epsilon(1e-9));
  CHECK(obs[5] == doctest::Approx(v[1] - 0.193).epsilon(1e-9));
  CHECK(obs[6] == doctest::Approx(v[2]).epsilon(1e-9));
  CHECK(obs[7] == 1.0);
  for (int k = 8; k < 18; ++k) CHECK(obs[k] == 0.0);
  EpisodeState ep = env->task().episode_state();
  CHECK(ep.data[3] == doctest::Approx(0.0935).epsilon(1e-9));

  int btn = s.joint("btnbox_joint");
  struct State {
    double q, hx, hy, hz, grip;
  };
  const State states[] = {{0.0, 0.0, -0.2, 0.05, -1},
                          {0.0, 0.0, -0.01, -0.07, -1},
                          {-0.05, 0.01, -0.02, -0.06, 1},
                          {-0.08, 0.0, -0.005, -0.07, -1}};
  for (const State& st : states) {
    s.set_joint_qpos(btn, st.q);
    s.forward();
    const double* bb = s.body_pos(s.body("button"));
    double p[3] = {bb[0], bb[1] - 0.193, bb[2]};
    place_hand(*env, p[0] + st.hx, p[1] + st.hy, p[2] + st.hz);
    set_fingers(*env, st.grip);
    double act[4] = {0, 0, 0, st.grip};
    StepInfo info = observe_and_evaluate(*env, act, obs);
    double tcp[3];
    ref_tcp(s, tcp);
    double d = dist(p, tcp), dy = std::fabs(g[1] - p[1]);
    double near = ref_tol(d, 0, 0.05, dist(p, s.init_tcp));
    double pressed = ref_tol(dy, 0, 0.005, 0.0935);
    double r = 2 * ham(std::max(obs[3], 0.0), near) + (d <= 0.05 ? 8 * pressed : 0);
    CAPTURE(st.q);
    CHECK(obs[5] == doctest::Approx(p[1]).epsilon(1e-12));
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.grasp_reward == doctest::Approx(near).epsilon(1e-9));
    CHECK(info.in_place_reward == doctest::Approx(pressed).epsilon(1e-9));
    CHECK(info.success == (dy <= 0.02));
  }
  // success: q <= -0.073 (|0.093 + q| <= 0.02), give or take 1 mm
  for (double q : {-0.072, -0.074}) {
    s.set_joint_qpos(btn, q);
    s.forward();
    double act[4] = {0, 0, 0, 0};
    CHECK(observe_and_evaluate(*env, act, obs).success == (q < -0.073));
  }
  check_expert("button-press", 0.9, 0.9);
}

TEST_CASE("button-press-wall: the wall on the path, the two-regime V2 reward, expert") {
  auto env = make_env("button-press-wall");
  Sim& s = env->sim();
  auto vecs = task_vectors("button-press-wall");
  double obs[39];
  env->reset(vecs[4].data(), obs);
  int wall = s.geom("wall_board");
  CHECK(s.geom_pos(wall)[0] == doctest::Approx(0.1));
  CHECK(s.geom_pos(wall)[1] == doctest::Approx(0.6));
  const double* v = vecs[4].data();
  const double* g = env->task().target();
  CHECK(g[1] == doctest::Approx(v[1] - 0.1).epsilon(1e-12));
  CHECK(g[2] == doctest::Approx(v[2]).epsilon(1e-12));

  int btn = s.joint("btnbox_joint");
  struct State {
    double q, hx, hy, hz, grip;
  };
  const State states[] = {{0.0, 0.0, -0.2, 0.05, 1},
                          {0.0, 0.0, -0.2, 0.05, -1},
                          {-0.03, 0.0, -0.01, -0.045, -1},
                          {-0.065, 0.005, -0.01, -0.045, 1}};
  for (const State& st : states) {
    s.set_joint_qpos(btn, st.q);
    s.forward();
    const double* bb = s.body_pos(s.body("button"));
    double p[3] = {bb[0], bb[1] - 0.193, bb[2]};
    place_hand(*env, p[0] + st.hx, p[1] + st.hy, p[2] + st.hz);
    set_fingers(*env, st.grip);
    double act[4] = {0, 0, 0, st.grip};
    StepInfo info = observe_and_evaluate(*env, act, obs);
    double tcp[3];
    ref_tcp(s, tcp);
    double d = dist(p, tcp), dy = std::fabs(g[1] - p[1]);
    double near = ref_tol(d, 0, 0.01, dist(p, s.init_tcp));
    double pressed = ref_tol(dy, 0, 0.005, 0.0935);
    double r =
        d > 0.07 ? 2 * ham((1 - obs[3]) / 2, near) : 2 + 2 * (1 + obs[3]) + 4 * pressed * pressed;
    CAPTURE(st.q);
    CAPTURE(d);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.success == (dy <= 0.03));
  }
  // success: q <= -0.063, give or take 1 mm
  for (double q : {-0.062, -0.064}) {
    s.set_joint_qpos(btn, q);
    s.forward();
    double act[4] = {0, 0, 0, 0};
    CHECK(observe_and_evaluate(*env, act, obs).success == (q < -0.063));
  }
  check_expert("button-press-wall", 0.9, 0.8);
}

//---- the coffee machine: coffee-button, coffee-pull, coffee-push ----

TEST_CASE("coffee-button: machine at M, mug under the spout, pushed-in target, V2 reward") {
  auto env = make_env("coffee-button");
  Sim& s = env->sim();
  auto vecs = task_vectors("coffee-button");
  const double* v = vecs[6].data();
  double obs[39];
  env->reset(v, obs);
  const double* g = env->task().target();
  // machine at M; the mug's bottom centre under the spout (M + (0, -0.22, 0)); target = the
  // button face pushed in by 0.03: M + (0, -0.19, 0.3)
  const double* M = s.body_pos(s.body("coffee_machine"));
  for (int k = 0; k < 3; ++k) CHECK(M[k] == doctest::Approx(v[k]).epsilon(1e-12));
  const double* mug = s.body_pos(s.body("obj"));
  CHECK(mug[0] == doctest::Approx(v[0]).epsilon(1e-9));
  CHECK(mug[1] == doctest::Approx(v[1] - 0.22).epsilon(1e-9));
  CHECK(g[0] == doctest::Approx(v[0]).epsilon(1e-9));
  CHECK(g[1] == doctest::Approx(v[1] - 0.19).epsilon(1e-9));
  CHECK(g[2] == doctest::Approx(v[2] + 0.3).epsilon(1e-9));
  // observed point: buttonStart = M + (0, -0.22 + q, 0.3); quaternion the constant (1, 0, 0, 0)
  CHECK(obs[5] == doctest::Approx(v[1] - 0.22).epsilon(1e-9));
  CHECK(obs[6] == doctest::Approx(v[2] + 0.3).epsilon(1e-9));
  CHECK(obs[7] == 1.0);
  for (int k = 8; k < 18; ++k) CHECK(obs[k] == 0.0);
  // goal inside goal_space
  for (int k = 0; k < 3; ++k) {
    CHECK(g[k] >= env->task().spec().goal_low[k]);
    CHECK(g[k] <= env->task().spec().goal_high[k]);
  }
  // the button: a +y slide over [0, 0.03], no spring
  int btn = s.joint("goal_slidey");
  CHECK(s.m->jnt_range[2 * btn + 1] == 0.03);
  CHECK(s.m->jnt_stiffness[btn] == 0.0);
  CHECK(s.m->body_mass[s.body("cmbutton")] == doctest::Approx(0.1));

  struct State {
    double q, hx, hy, hz, grip;
  };
  const State states[] = {{0.0, 0.0, -0.25, -0.05, -1},
                          {0.0, 0.0, -0.02, -0.07, -1},
                          {0.012, 0.0, -0.01, -0.07, 1},
                          {0.028, 0.005, -0.005, -0.07, -1}};
  for (const State& st : states) {
    s.set_joint_qpos(btn, st.q);
    s.forward();
    const double* b = s.site_pos(s.site("buttonStart"));
    double p[3] = {b[0], b[1], b[2]};
    place_hand(*env, p[0] + st.hx, p[1] + st.hy, p[2] + st.hz);
    set_fingers(*env, st.grip);
    double act[4] = {0, 0, 0, st.grip};
    StepInfo info = observe_and_evaluate(*env, act, obs);
    double tcp[3];
    ref_tcp(s, tcp);
    double d = dist(p, tcp), dy = std::fabs(g[1] - p[1]);
    double near = ref_tol(d, 0, 0.05, dist(p, s.init_tcp));
    double pressed = ref_tol(dy, 0, 0.005, 0.03);
    double r = 2 * ham(std::max(obs[3], 0.0), near) + (d <= 0.05 ? 8 * pressed : 0);
    CAPTURE(st.q);
    CHECK(obs[5] == doctest::Approx(v[1] - 0.22 + st.q).epsilon(1e-9));
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.in_place_reward == doctest::Approx(pressed).epsilon(1e-9));
    CHECK(info.success == (dy <= 0.02));
  }
  // success from q >= 0.01 (a third of the travel), give or take 1 mm
  for (double q : {0.009, 0.011}) {
    s.set_joint_qpos(btn, q);
    s.forward();
    double act[4] = {0, 0, 0, -1};
    CHECK(observe_and_evaluate(*env, act, obs).success == (q > 0.01));
  }
  check_expert("coffee-button", 0.9, 0.9);
}

// the mug reward of coffee-pull and coffee-push (P1.9) at hand-placed states
void check_mug_task(const std::string& name, int vec_index, bool machine_at_mug) {
  CAPTURE(name);
  auto env = make_env(name);
  Sim& s = env->sim();
  auto vecs = task_vectors(name);
  const double* v = vecs[vec_index].data();
  double obs[39];
  env->reset(v, obs);
  const double* g = env->task().target();
  for (int k = 0; k < 3; ++k) CHECK(g[k] == v[3 + k]);
  // the vectors keep the two points 0.15 apart in xy
  CHECK(std::hypot(v[0] - v[3], v[1] - v[4]) >= 0.15);
  // mug at v[0:3] (its bottom centre), upright: the `mug` geom reads (0, 0, 0.7071, 0.7071)
  for (int k = 0; k < 3; ++k) CHECK(obs[4 + k] == doctest::Approx(v[k]).epsilon(1e-9));
  CHECK(std::fabs(obs[9] - std::sqrt(0.5)) < 0.01);
  CHECK(std::fabs(obs[10] - std::sqrt(0.5)) < 0.01);
  // the machine: its spout over the mug (pull) or over the goal (push)
  const double* at = machine_at_mug ? v : v + 3;
  const double* M = s.m->body_pos + 3 * s.body("coffee_machine");
  CHECK(M[0] == at[0]);
  CHECK(M[1] == doctest::Approx(at[1] + 0.22).epsilon(1e-12));
  // one step later the coffee_goal site is where the machine puts it
  double act0[4] = {0, 0, 0, -1};
  StepInfo info;
  env->step(act0, obs, &info);
  const double* spot = s.site_pos(s.site("coffee_goal"));
  CHECK(spot[1] == doctest::Approx(at[1]).epsilon(1e-9));
  // the mug settles on the table (origin a few mm below z 0 at most)
  for (int t = 0; t < 20; ++t) env->step(act0, obs, &info);
  CHECK(obs[6] < 0.002);
  CHECK(obs[6] > -0.006);

  const double o0[3] = {v[0], v[1], v[2]};
  auto scaled = [](const double* a, const double* b) {
    return std::sqrt(4 * (a[0] - b[0]) * (a[0] - b[0]) + 4 * (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
  };
  int mug_joint = s.m->body_jntadr[s.body("obj")];
  struct State {
    double mx, my, hx, hy, hz, grip;
  };
  // mug at the start or near the goal; the hand away, around it (open, closed, half effort)
  const State states[] = {{v[0], v[1], 0.0, -0.15, 0.15, -1},
                          {v[0], v[1], 0, 0.0, 0.05, 1},
                          {v[0], v[1], 0, 0.003, 0.045, 0.5},
                          {g[0] + 0.02, g[1] + 0.015, 0, 0.0, 0.05, 0.7},
                          {g[0] + 0.05, g[1], 0, 0.0, 0.05, 1}};
  for (const State& st : states) {
    double mp[3] = {st.mx, st.my, obs[6]};
    s.set_free_joint_pos(mug_joint, mp);
    s.forward();
    const double* p = s.body_pos(s.body("obj"));
    place_hand(*env, p[0] + st.hx, p[1] + st.hy, p[2] + st.hz);
    set_fingers(*env, st.grip);
    double act[4] = {0.1, -0.2, 0.3, st.grip};
    info = observe_and_evaluate(*env, act, obs);
    double tcp[3];
    ref_tcp(s, tcp);
    double d = scaled(p, g);
    double in_place = ref_tol(d, 0, 0.05, scaled(o0, g));
    double og = ref_caging(s, st.grip, p, o0, 0.02, 0.05, 0.04, 0.05, 0.7, false, true);
    double r = ham(og, in_place);
    double tcp_to_obj = dist(p, tcp);
    if (tcp_to_obj < 0.04 && obs[3] > 0) r += 1 + 5 * in_place;
    if (d < 0.05) r = 10;
    CAPTURE(st.mx);
    CAPTURE(st.grip);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.grasp_reward == doctest::Approx(og).epsilon(1e-9));
    CHECK(info.in_place_reward == doctest::Approx(in_place).epsilon(1e-9));
    CHECK(info.obj_to_target == doctest::Approx(dist(p, g)).epsilon(1e-9));
    CHECK(info.success == (dist(p, g) <= 0.07));
    CHECK(info.grasp_success == (obs[3] > 0));
  }
  // success on the plain distance (0.07), the reward's 10 on the scaled one (0.05): 0.05 off
  // in x succeeds without the 10
  double mp[3] = {g[0] + 0.05, g[1], g[2]};
  s.set_free_joint_pos(mug_joint, mp);
  s.forward();
  double act[4] = {0, 0, 0, -1};
  info = observe_and_evaluate(*env, act, obs);
  CHECK(info.success);
  CHECK(info.reward < 10);
  mp[0] = g[0] + 0.071;
  s.set_free_joint_pos(mug_joint, mp);
  s.forward();
  CHECK_FALSE(observe_and_evaluate(*env, act, obs).success);
}

TEST_CASE("coffee-pull: mug under the spout, dragged to the goal; V2 reward (effort 0.7)") {
  check_mug_task("coffee-pull", 7, true);
  check_expert("coffee-pull", 0.9, 0.9);
}

TEST_CASE("coffee-push: mug pushed under the spout; V2 reward (effort 0.7)") {
  check_mug_task("coffee-push", 9, false);
  check_expert("coffee-push", 0.9, 0.9);
}

// the mug falls from 10 cm during the hand hold, as in V2 (P1.9): our free hand starts the hold
// at hand_init, clear of it (CoffeeTask::before_hold), so the fall leaves the mug as the genuine
// scene's does (yawed by about 1.4 deg, upright); the genuine arm is not moved
TEST_CASE(
    "coffee: the mug's fall during the hand hold is the genuine one; our hand is kept clear") {
  auto ours = make_env("coffee-push");
  Sim& s = ours->sim();
  const int mug_joint = s.m->body_jntadr[s.body("obj")];
  // the scene puts the mug 10 cm up, our hand at (0, 0.6, 0.2) around it
  CHECK(s.m->qpos0[s.m->jnt_qposadr[mug_joint] + 2] == doctest::Approx(0.1));
  CHECK(s.m->body_pos[3 * s.ids.hand + 1] == doctest::Approx(0.6));
  auto vecs = task_vectors("coffee-push");
  double obs[39];
  ours->reset(vecs[0].data(), obs);
  const double* q = s.d->qpos + s.m->jnt_qposadr[mug_joint];  // (pos 3, quat w x y z)
  // upright (tilt under 1 deg) and yawed by 1-2 deg: the fall, not a knock by a finger
  const double tilt = 2 * std::asin(std::min(1.0, std::hypot(q[4], q[5])));
  const double yaw = 2 * std::atan2(q[6], q[3]);
  CHECK(tilt < 1.0 * M_PI / 180);
  CHECK(std::fabs(yaw) > 1.0 * M_PI / 180);
  CHECK(std::fabs(yaw) < 2.0 * M_PI / 180);
  const std::string genuine = kPart.genuine();
  if (genuine.empty()) {
    MESSAGE("genuine comparison skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  // the genuine scene after its own hold: the same mug orientation (to 1e-6; the two solvers see
  // different arms, so the last bits may differ)
  auto gen = make_env("coffee-push", genuine);
  Sim& g = gen->sim();
  gen->reset(vecs[0].data(), obs);
  const double* qg = g.d->qpos + g.m->jnt_qposadr[g.m->body_jntadr[g.body("obj")]];
  for (int k = 3; k < 7; ++k) CHECK(q[k] == doctest::Approx(qg[k]).epsilon(1e-6));
}

//---- bin-picking ----

TEST_CASE("bin-picking: two bins, cube placement, mocap floor 0.07, V2 reward, expert") {
  auto env = make_env("bin-picking");
  Sim& s = env->sim();
  auto vecs = task_vectors("bin-picking");
  const double* v = vecs[3].data();
  double obs[39];
  env->reset(v, obs);
  const double* g = env->task().target();
  // target = bin B's origin (0.12, 0.7, 0); the goal half of the vector is unused
  CHECK(g[0] == doctest::Approx(0.12));
  CHECK(g[1] == doctest::Approx(0.7));
  CHECK(g[2] == 0.0);
  // the cube at (v0, v1, its height after dropping onto bin A's floor during the hand reset)
  EpisodeState ep = env->task().episode_state();
  REQUIRE(ep.n == 4);
  CHECK(ep.data[0] == v[0]);
  CHECK(ep.data[1] == v[1]);
  CHECK(std::fabs(ep.data[2] - 0.030) < 0.001);
  CHECK(ep.data[3] < 0);  // the in-place margin waits for the first evaluation
  CHECK(obs[4] == doctest::Approx(v[0]).epsilon(1e-9));
  CHECK(obs[5] == doctest::Approx(v[1]).epsilon(1e-9));
  CHECK(obs[7] == doctest::Approx(1.0).epsilon(1e-6));
  // the mocap floor is 2 cm higher than elsewhere
  CHECK(env->task().spec().mocap_low[2] == 0.07);
  double down[4] = {0, 0, -1, -1};
  StepInfo info;
  for (int t = 0; t < 30; ++t) env->step(down, obs, &info);
  CHECK(s.d->mocap_pos[3 * s.ids.mocap + 2] == doctest::Approx(0.07));
  // the first evaluation fixed the margin at that step's distance
  ep = env->task().episode_state();
  CHECK(ep.data[3] > 0.1);
  const double margin = ep.data[3];
  const double o0[3] = {ep.data[0], ep.data[1], ep.data[2]};

  int cube = s.m->body_jntadr[s.body("obj")];
  auto funnel = [](double r) { return r > 0.03 ? 0.02 * std::log(r - 0.03) + 0.2 : 0.0; };
  int grasped_states = 0;
  struct State {
    double cx, cy, cz, hx, hy, hz, grip;
  };
  // the cube in bin A, lifted in the hand, over bin B; the hand low between the funnels
  const State states[] = {
      {v[0], v[1], 0.03, 0.0, 0.0, 0.15, -1}, {v[0], v[1], 0.03, 0.0, 0.0, 0.033, 1},
      {-0.05, 0.7, 0.09, 0.0, 0.0, 0.033, 1}, {0.0, 0.7, 0.12, 0.0, 0.0, 0.033, 0.6},
      {0.0, 0.7, 0.12, 0.0, 0.0, 0.033, -1},  {0.0, 0.7, 0.12, 0.03, 0.0, -0.08, 0.6},
      {0.12, 0.71, 0.06, 0.0, 0.0, 0.033, 1}};
  for (const State& st : states) {
    double cp[3] = {st.cx, st.cy, st.cz};
    s.set_free_joint_pos(cube, cp);
    s.forward();
    place_hand(*env, st.cx + st.hx, st.cy + st.hy, st.cz + st.hz);
    set_fingers(*env, st.grip);
    double act[4] = {0, 0, 0, st.grip};
    info = observe_and_evaluate(*env, act, obs);
    const double* h = obs;
    const double* p = obs + 4;
    double d = dist(p, g);
    double in_place = ref_tol(d, 0, 0.05, margin);
    double fl = std::min(funnel(std::hypot(h[0] - o0[0], h[1] - o0[1])),
                         funnel(std::hypot(h[0] - g[0], h[1] - g[1])));
    double above = h[2] >= fl ? 1.0 : ref_tol(std::max(fl - h[2], 0.0), 0, 0.01, 0.05);
    double og = ref_caging(s, st.grip, p, o0, 0.015, 0.05, 0.01, 0.01, 0.7, true, false);
    double r = ham(og, in_place);
    bool grasped = dist(p, h) < 0.04 && p[2] - 0.02 > o0[2] && obs[3] >= 0.43;
    if (grasped) r += 1 + 5 * ham(above, in_place);
    if (d < 0.05) r = 10;
    CAPTURE(st.cx);
    CAPTURE(st.cz);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.grasp_reward == doctest::Approx(og).epsilon(1e-9));
    CHECK(info.grasp_success == grasped);
    CHECK(info.near_object == (dist(p, h) < 0.04));
    CHECK(info.success == (d <= 0.05));
    if (grasped) ++grasped_states;
  }
  CHECK(grasped_states > 0);  // the lifted bonus was exercised
  // success within 0.05 of bin B's origin, give or take 1 mm
  for (double side : {-0.001, 0.001}) {
    double cp[3] = {0.12 + 0.04, 0.7, 0.03};
    cp[0] = 0.12 + std::sqrt(0.05 * 0.05 - 0.03 * 0.03) + side;
    s.set_free_joint_pos(cube, cp);
    s.forward();
    double act[4] = {0, 0, 0, -1};
    CHECK(observe_and_evaluate(*env, act, obs).success == (side < 0));
  }
  check_expert("bin-picking", 0.9, 0.8);
}

//---- basketball ----

TEST_CASE("basketball: V2's wrong-index placement (ball never moved, hand displaced), reward") {
  auto env = make_env("basketball");
  Sim& s = env->sim();
  auto vecs = task_vectors("basketball");
  const double* v = vecs[5].data();
  double obs[39];
  env->reset(v, obs);
  const double* g = env->task().target();
  // the basket at v[3:6]; the target is its goal site B + (0, -0.083, 0.25)
  CHECK(g[0] == doctest::Approx(v[3]).epsilon(1e-12));
  CHECK(g[1] == doctest::Approx(v[4] - 0.083).epsilon(1e-12));
  CHECK(g[2] == doctest::Approx(0.25).epsilon(1e-12));
  for (int k = 0; k < 3; ++k) {
    CHECK(g[k] >= env->task().spec().goal_low[k]);
    CHECK(g[k] <= env->task().spec().goal_high[k]);
  }
  // the ball stays at its XML place; o0 = (v0, v1, float32 0.03)
  CHECK(std::fabs(obs[4]) < 1e-3);
  CHECK(std::fabs(obs[5] - 0.6) < 1e-3);
  CHECK(std::fabs(obs[6] - 0.03) < 1e-3);
  EpisodeState ep = env->task().episode_state();
  REQUIRE(ep.n == 3);
  CHECK(ep.data[0] == v[0]);
  CHECK(ep.data[1] == v[1]);
  CHECK(ep.data[2] == (double)0.03f);
  // the hand starts where the genuine arm's lands (x -0.39..-0.49, y 0.81..0.86, z 0.27..0.33)
  CHECK(obs[0] < -0.37);
  CHECK(obs[0] > -0.5);
  CHECK(obs[1] > 0.80);
  CHECK(obs[1] < 0.87);
  CHECK(obs[2] > 0.26);
  CHECK(obs[2] < 0.34);
  // and the weld pulls it back to (0, 0.6, 0.2) within about 40 steps, past the ball
  double still[4] = {0, 0, 0, -1};
  StepInfo info;
  for (int t = 0; t < 40; ++t) env->step(still, obs, &info);
  CHECK(std::fabs(obs[0]) < 0.01);
  CHECK(std::fabs(obs[1] - 0.6) < 0.01);
  CHECK(std::fabs(obs[5] - 0.6) < 1e-3);
  // the genuine scene: the same write hits right_j2..j4, the ball stays too
  const std::string genuine = kPart.genuine();
  if (!genuine.empty()) {
    auto gen = make_env("basketball", genuine);
    double gobs[39];
    gen->reset(v, gobs);
    const mjModel* gm = gen->sim().m;
    int j2 = mj_name2id(gm, mjOBJ_JOINT, "right_j2");
    REQUIRE(j2 >= 0);
    CHECK(gm->jnt_qposadr[j2] == 9);
    CHECK(gen->sim().d->qpos[9] == v[0]);
    CHECK(gen->sim().d->qpos[10] == v[1]);
    CHECK(std::fabs(gobs[5] - 0.6) < 1e-3);
    // our displaced hand within 5 mm of the genuine one
    env->reset(v, obs);
    CHECK(dist(obs, gobs) < 0.005);
  }

  // the reward at placed states: the ball on the table, held low, held high near the hoop
  int ball = s.m->body_jntadr[s.body("bsktball")];
  const double* o0 = ep.data;
  auto scaled = [&](const double* a) {
    return std::sqrt((a[0] - g[0]) * (a[0] - g[0]) + (a[1] - g[1]) * (a[1] - g[1]) +
                     4 * (a[2] - 0.3) * (a[2] - 0.3));
  };
  int lifted_states = 0;
  struct State {
    double bx, by, bz, hz, grip;
  };
  const State states[] = {{0.0, 0.6, 0.03, 0.2, -1},           {0.0, 0.6, 0.03, 0.035, 1},
                          {0.0, 0.6, 0.1, 0.033, -1},          {g[0], g[1] - 0.1, 0.31, 0.033, -1},
                          {g[0], g[1] - 0.05, 0.31, 0.033, 1}, {g[0] + 0.1, g[1], 0.2, 0.1, 1}};
  for (const State& st : states) {
    double bp[3] = {st.bx, st.by, st.bz};
    s.set_free_joint_pos(ball, bp);
    s.forward();
    place_hand(*env, st.bx, st.by, st.bz + st.hz);
    set_fingers(*env, st.grip);
    double act[4] = {0, 0, 0, st.grip};
    info = observe_and_evaluate(*env, act, obs);
    const double* p = obs + 4;
    double tcp[3];
    ref_tcp(s, tcp);
    double d = scaled(p);
    double in_place = ref_tol(d, 0, 0.08, scaled(o0));
    double og = ref_caging(s, st.grip, p, o0, 0.025, 0.06, 0.01, 0.005, 1.0, true, false);
    bool lifted = dist(p, tcp) < 0.035 && obs[3] > 0 && p[2] - 0.01 > o0[2];
    if (lifted) og = 1, ++lifted_states;
    double r = ham(og, in_place) + (lifted ? 1 + 5 * in_place : 0);
    if (d < 0.08) r = 10;
    CAPTURE(st.bz);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.grasp_reward == doctest::Approx(og).epsilon(1e-9));
    CHECK(info.obj_to_target == doctest::Approx(d).epsilon(1e-9));
    CHECK(info.success == (d <= 0.08));
    CHECK(info.grasp_success == (obs[3] > 0 && p[2] - 0.03 > o0[2]));
  }
  CHECK(lifted_states > 0);
  // success: the ellipsoid of 8 cm horizontal, 4 cm vertical semi-axes around (g.x, g.y, 0.3)
  for (double side : {-0.001, 0.001}) {
    double bp[3] = {g[0], g[1], 0.3 + 0.04 + side};
    s.set_free_joint_pos(ball, bp);
    s.forward();
    place_hand(*env, 0.2, 0.5, 0.3);
    double act[4] = {0, 0, 0, -1};
    CHECK(observe_and_evaluate(*env, act, obs).success == (side < 0));
    bp[2] = 0.3, bp[1] = g[1] - 0.08 - side;
    s.set_free_joint_pos(ball, bp);
    s.forward();
    CHECK(observe_and_evaluate(*env, act, obs).success == (side < 0));
  }
  check_expert("basketball", 0.9, 0.9);
}

//---- assembly ----

TEST_CASE("assembly: wrench at the fixed start, peg top at the goal, V2 reward, expert") {
  auto env = make_env("assembly");
  Sim& s = env->sim();
  auto vecs = task_vectors("assembly");
  const double* v = vecs[8].data();
  double obs[39];
  env->reset(v, obs);
  const double* g = env->task().target();
  for (int k = 0; k < 3; ++k) CHECK(g[k] == v[3 + k]);
  CHECK(g[2] == doctest::Approx(0.1).epsilon(1e-7));
  // the wrench's ring centre at v[0:3] = (0, 0.6, 0.02); the handle 0.13 toward +x (observed)
  const double* ring = s.site_pos(s.site("RoundNut"));
  CHECK(ring[0] == doctest::Approx(v[0]).epsilon(1e-9));
  CHECK(ring[1] == doctest::Approx(v[1]).epsilon(1e-9));
  CHECK(obs[4] == doctest::Approx(v[0] + 0.13).epsilon(1e-3));
  CHECK(obs[5] == doctest::Approx(v[1]).epsilon(1e-3));
  CHECK(std::fabs(obs[7] - std::sqrt(0.5)) < 1e-3);
  CHECK(std::fabs(obs[10] - std::sqrt(0.5)) < 1e-3);
  CHECK(s.m->body_mass[s.body("asmbly_peg")] == doctest::Approx(0.22));
  // the peg body 5 cm below the target: its top is the target (physics sees it from the step)
  const double* peg = s.m->body_pos + 3 * s.body("peg");
  CHECK(peg[0] == g[0]);
  CHECK(peg[1] == g[1]);
  CHECK(peg[2] == doctest::Approx(g[2] - 0.05).epsilon(1e-12));

  int nut = s.m->body_jntadr[s.body("RoundNut")];
  const double o0[3] = {v[0], v[1], v[2]};
  // the wrench's pose from its ring centre (yaw +90 deg kept) and a tilt about x
  auto place_wrench = [&](double x, double y, double z, double tilt) {
    double* q = s.d->qpos + s.m->jnt_qposadr[nut];
    q[0] = x, q[1] = y, q[2] = z;
    double yaw[4] = {std::sqrt(0.5), 0, 0, std::sqrt(0.5)};
    double t[4] = {std::cos(tilt / 2), std::sin(tilt / 2), 0, 0};
    mju_mulQuat(q + 3, t, yaw);
    for (int k = 0; k < 6; ++k) s.d->qvel[s.m->jnt_dofadr[nut] + k] = 0;
    s.forward();
  };
  struct State {
    double cx, cy, cz, tilt, hdx, hz, grip;
  };
  // at rest, held by the handle, lifted over the peg, tilted, threaded
  const State states[] = {{v[0], v[1], 0.02, 0, 0.0, 0.2, -1},
                          {v[0], v[1], 0.02, 0, -0.02, 0.045, 1},
                          {v[0], v[1], 0.05, 0.3, 0.005, 0.045, 1},
                          {g[0] + 0.01, g[1], 0.2, 0, 0.0, 0.045, 0.6},
                          {g[0] + 0.05, g[1] + 0.02, 0.15, 0, 0.0, 0.045, 0.6},
                          {g[0] + 0.005, g[1], 0.05, 0, 0.0, 0.2, -1}};
  for (const State& st : states) {
    place_wrench(st.cx, st.cy, st.cz, st.tilt);
    const double* hs = s.site_pos(s.site("RoundNut-8"));
    place_hand(*env, hs[0] + st.hdx, hs[1], hs[2] + st.hz);
    set_fingers(*env, st.grip);
    double act[4] = {0, 0, 0, st.grip};
    StepInfo info = observe_and_evaluate(*env, act, obs);
    const double* h = obs;
    const double* c = s.site_pos(s.site("RoundNut"));
    double e[3] = {g[0] - c[0], g[1] - c[1], g[2] - c[2]};
    double rho = std::hypot(e[0], e[1]);
    bool ok = rho < 0.02 && e[2] > 0;
    double w[3] = {obs[4], obs[5], obs[6]};
    if (std::fabs(w[0] - h[0]) < 0.01) w[0] = h[0];
    double qn = std::sqrt((obs[7] - 0.707) * (obs[7] - 0.707) + obs[8] * obs[8] + obs[9] * obs[9] +
                          (obs[10] - 0.707) * (obs[10] - 0.707));
    double quat = std::max(1 - qn / 0.4, 0.0);
    double grab = ref_caging(s, st.grip, w, o0, 0.015, 0.02, 0.01, 0.01, 1.0, false, true);
    double tau = ok ? 0.02 : 0.01;
    double zs = rho <= tau ? 0 : 0.02 * std::log(rho - tau) + 0.2;
    double d = std::sqrt(e[0] * e[0] + e[1] * e[1] + 9 * (zs - c[2]) * (zs - c[2]));
    double in_place = 0.1 * ((c[2] > 0.02 || rho < tau) ? 1 : 0) + 0.9 * ref_tol(d, 0, 0.02, 0.4);
    double r = ok ? 10 : (2 * grab + 6 * in_place) * quat;
    CAPTURE(st.cz);
    CAPTURE(st.tilt);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.near_object == doctest::Approx(quat).epsilon(1e-12));
    CHECK(info.grasp_reward == doctest::Approx(grab).epsilon(1e-9));
    CHECK(info.in_place_reward == doctest::Approx(in_place).epsilon(1e-9));
    CHECK(info.success == ok);
  }
  // success: the ring centre within 2 cm of the peg axis and below its top
  for (double side : {-0.001, 0.001}) {
    place_wrench(g[0] + 0.02 + side, g[1], 0.05, 0);
    double act[4] = {0, 0, 0, -1};
    CHECK(observe_and_evaluate(*env, act, obs).success == (side < 0));
    place_wrench(g[0], g[1], g[2] + side, 0);
    CHECK(observe_and_evaluate(*env, act, obs).success == (side < 0));
  }
  check_expert("assembly", 0.9, 0.9);
}

//---- box-close ----

TEST_CASE("box-close: box at the goal, the lid dropped at the start, V2 reward, expert") {
  auto env = make_env("box-close");
  Sim& s = env->sim();
  auto vecs = task_vectors("box-close");
  const double* v = vecs[4].data();
  double obs[39];
  env->reset(v, obs);
  const double* g = env->task().target();
  for (int k = 0; k < 3; ++k) CHECK(g[k] == v[3 + k]);
  CHECK(std::hypot(v[0] - v[3], v[1] - v[4]) >= 0.25);
  // the box under the goal on the table; the lid at (v0, v1, 0.02): top_link 7.5 cm above
  const double* box = s.body_pos(s.body("boxbody"));
  CHECK(box[0] == g[0]);
  CHECK(box[1] == g[1]);
  CHECK(box[2] == 0.0);
  CHECK(obs[4] == doctest::Approx(v[0]).epsilon(1e-9));
  CHECK(obs[5] == doctest::Approx(v[1]).epsilon(1e-9));
  CHECK(obs[6] == doctest::Approx((double)0.02f + 0.075).epsilon(1e-9));
  CHECK(std::fabs(obs[7] - std::sqrt(0.5)) < 0.01);
  CHECK(std::fabs(obs[10] - std::sqrt(0.5)) < 0.01);
  CHECK(s.m->body_mass[s.body("top_link")] == doctest::Approx(0.25));
  // it drops onto the table: top_link at rest about z 0.016
  double still[4] = {0, 0, 0, -1};
  StepInfo info;
  for (int t = 0; t < 40; ++t) env->step(still, obs, &info);
  CHECK(std::fabs(obs[6] - 0.016) < 0.002);

  int lid = s.m->body_jntadr[s.body("boxbodytop")];
  // the lid from its top_link position, turned +90 deg about z and tilted about x
  auto place_lid = [&](double x, double y, double z, double tilt) {
    double* q = s.d->qpos + s.m->jnt_qposadr[lid];
    q[0] = x, q[1] = y, q[2] = z - 0.075;
    double yaw[4] = {std::sqrt(0.5), 0, 0, std::sqrt(0.5)};
    double t[4] = {std::cos(tilt / 2), std::sin(tilt / 2), 0, 0};
    mju_mulQuat(q + 3, t, yaw);
    for (int k = 0; k < 6; ++k) s.d->qvel[s.m->jnt_dofadr[lid] + k] = 0;
    s.forward();
  };
  struct State {
    double lx, ly, lz, tilt, hdz, hdy, a3;
  };
  // on the table with the hand high / at the bar; lifted, tilted, near and on the box
  const State states[] = {{v[0], v[1], 0.016, 0, 0.2, 0, -1},
                          {v[0], v[1], 0.016, 0, 0.03, 0, 1},
                          {v[0], v[1], 0.06, 0.1, 0.06, 0.01, 0.5},
                          {g[0], g[1] - 0.1, 0.09, 0, 0.065, 0, 1},
                          {g[0] + 0.03, g[1], 0.0756, 0.05, 0.2, 0.05, -0.3}};
  for (const State& st : states) {
    place_lid(st.lx, st.ly, st.lz, st.tilt);
    place_hand(*env, st.lx, st.ly + st.hdy, st.lz + st.hdz);
    double act[4] = {0, 0, 0, st.a3};
    info = observe_and_evaluate(*env, act, obs);
    const double* h = obs;
    double l[3] = {obs[4], obs[5], obs[6] + 0.02};
    double grab = (std::min(std::max(st.a3, -1.0), 1.0) + 1) / 2;
    double qn = std::sqrt((obs[7] - 0.707) * (obs[7] - 0.707) + obs[8] * obs[8] + obs[9] * obs[9] +
                          (obs[10] - 0.707) * (obs[10] - 0.707));
    double quat = std::max(1 - qn / 0.2, 0.0);
    double rho = std::hypot(h[0] - l[0], h[1] - l[1]);
    double fl = rho <= 0.02 ? 0 : 0.04 * std::log(rho - 0.02) + 0.4;
    double above = h[2] >= fl ? 1 : ref_tol(fl - h[2], 0, 0.01, fl / 2);
    double ready = ham(above, ref_tol(dist(h, l), 0, 0.02, 0.5));
    double e = std::sqrt((g[0] - l[0]) * (g[0] - l[0]) + (g[1] - l[1]) * (g[1] - l[1]) +
                         9 * (g[2] - l[2]) * (g[2] - l[2]));
    double placed = 0.2 * (l[2] > 0.04 ? 1 : 0) + 0.8 * ref_tol(e, 0, 0.05, 0.25);
    bool ok = dist(obs + 4, g) < 0.08;
    double r = (ok ? 10 : 2 * ham(grab, ready) + 8 * placed) * quat;
    CAPTURE(st.lz);
    CAPTURE(st.tilt);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.near_object == doctest::Approx(ready).epsilon(1e-9));
    CHECK(info.in_place_reward == doctest::Approx(placed).epsilon(1e-9));
    CHECK(info.grasp_success == (st.a3 >= 0));
    CHECK(info.success == ok);
  }
  // success under 0.08 from the goal (strict): the lid resting on the box succeeds, and a
  // tilted lid earns less than 10 even then
  place_lid(g[0], g[1], 0.0756, 0.0);
  place_hand(*env, 0.2, 0.5, 0.3);
  double act[4] = {0, 0, 0, -1};
  info = observe_and_evaluate(*env, act, obs);
  CHECK(info.success);
  place_lid(g[0] + 0.05, g[1], 0.0756, 0.1);
  info = observe_and_evaluate(*env, act, obs);
  CHECK(info.success);
  CHECK(info.reward < 10);
  place_lid(g[0] + 0.058, g[1], 0.0756, 0.0);
  CHECK_FALSE(observe_and_evaluate(*env, act, obs).success);
  check_expert("box-close", 0.9, 0.9);
}
