// Tests of button-press-topdown, peg-insert-side, window-open and window-close: task facts,
// observation layout, V2 rewards at hand-placed states against formulas written out here
// (independently of reward_utils), success thresholds, the scripted experts, and the same task
// code on the genuine Meta-World scenes (skipped when ../shared/metaworld_v2_assets is absent).
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "env/sawyer.h"
#include "env/task_vectors.h"
#include "seed0_vectors.h"

using namespace env;

namespace {

constexpr int kButton = 6, kPeg = 7, kWindowOpen = 8, kWindowClose = 9;

const std::string kGenuine = std::string(PACO_SOURCE_DIR) + "/../shared/metaworld_v2_assets";

bool genuine_present() {
  struct stat st;
  return stat((kGenuine + "/sawyer_xyz").c_str(), &st) == 0;
}

std::unique_ptr<SawyerEnv> make_env(int task_index, const std::string& assets = "") {
  auto task = make_task(task_index);
  std::string path = scene_path(*task, assets);
  return std::make_unique<SawyerEnv>(std::move(task), load_model(path), path);
}

// the MT10(seed=0) vector #i of a task
std::vector<double> mt10_vector(int task_index, int i) {
  const double* v = seed0_vector(task_index, i);
  return std::vector<double>(v, v + 6);
}

// our scene and the genuine one of a task, both reset with the same MT10 vector
struct ScenePair {
  std::unique_ptr<SawyerEnv> ours, genuine;
  double a[39], b[39];  // (39,) first observation of each
};
ScenePair reset_pair(int task_index, int vector_index) {
  ScenePair p;
  p.ours = make_env(task_index);
  p.genuine = make_env(task_index, kGenuine);
  std::vector<double> v = mt10_vector(task_index, vector_index);
  p.ours->reset(v.data(), p.a);
  p.genuine->reset(v.data(), p.b);
  return p;
}

//---- the reward formulas of spec §1.9, written out again for the checks ----

double ref_tol(double x, double lo, double hi, double margin, bool gaussian) {
  if (x >= lo && x <= hi) return 1.0;
  if (margin == 0) return 0.0;
  double d = (x < lo ? lo - x : x - hi) / margin;
  return gaussian ? std::pow(0.1, d * d) : 1.0 / (1.0 + 9.0 * d * d);
}

double ref_ham(double a, double b) {
  double den = a + b - a * b;
  return den > 0 ? a * b / den : 0.0;
}

double ref_prism(const double c[3], const double zero[3], const double one[3]) {
  double out = 1;
  for (int k = 0; k < 3; ++k) {
    double lo = std::min(zero[k], one[k]), hi = std::max(zero[k], one[k]);
    if (c[k] < lo || c[k] > hi) return 1.0;
    out *= (c[k] - zero[k]) / (one[k] - zero[k]);
  }
  return out;
}

double ref_dist(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

void ref_tcp(const Sim& s, double out[3]) {
  const double* r = s.site_pos(s.site("rightEndEffector"));
  const double* l = s.site_pos(s.site("leftEndEffector"));
  for (int k = 0; k < 3; ++k) out[k] = (r[k] + l[k]) / 2;
}

// put our free-floating hand (and the mocap) at a position, fingers open, and recompute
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

// observation and evaluation of the current (hand-placed) state
StepInfo observe_and_evaluate(SawyerEnv& env, const double act[4], double obs[39]) {
  env.observe(obs);
  return env.task().evaluate(env.sim(), act, obs);
}

// first success step of the expert within 150 steps (-1: none)
int run_expert(SawyerEnv& env, const double* vec) {
  double obs[39], act[4];
  StepInfo info;
  env.reset(vec, obs);
  for (int t = 0; t < 150; ++t) {
    env.task().expert(obs, act);
    env.step(act, obs, &info);
    for (int k = 0; k < 39; ++k) REQUIRE(std::isfinite(obs[k]));
    REQUIRE(info.reward >= 0.0);
    REQUIRE(info.reward <= 10.0);
    if (info.success) return t + 1;
  }
  return -1;
}

}  // namespace

TEST_CASE("tasks c: specs carry the spec's ranges, hand start and goal space") {
  struct Expect {
    int index;
    const char* name;
    double hand_init[3];
    int dim;
    double low[6], high[6];
    double goal_low[3], goal_high[3];
  };
  const Expect expect[4] = {
      {kButton,
       "button-press-topdown",
       {0, 0.4, 0.2},
       3,
       {-0.1, 0.8, 0.115},
       {0.1, 0.9, 0.115},
       {-0.5, 0.4, 0.05},
       {0.5, 1, 0.5}},
      {kPeg,
       "peg-insert-side",
       {0, 0.6, 0.2},
       6,
       {0, 0.5, 0.02, -0.35, 0.4, -0.001},
       {0.2, 0.7, 0.02, -0.25, 0.7, 0.001},
       {-0.32, 0.4, 0.129},
       {-0.22, 0.7, 0.131}},
      {kWindowOpen,
       "window-open",
       {0, 0.4, 0.2},
       3,
       {-0.1, 0.7, 0.16},
       {0.1, 0.9, 0.16},
       {-0.5, 0.4, 0.05},
       {0.5, 1, 0.5}},
      {kWindowClose,
       "window-close",
       {0, 0.4, 0.2},
       3,
       {0, 0.75, 0.2},
       {0, 0.9, 0.2},
       {-0.5, 0.4, 0.05},
       {0.5, 1, 0.5}},
  };
  for (const Expect& e : expect) {
    CAPTURE(e.name);
    auto task = make_task(e.index);
    const TaskSpec& s = task->spec();
    CHECK(std::string(s.name) == e.name);
    CHECK(mt10_index(e.name) == e.index);
    CHECK(s.vec_dim == e.dim);
    for (int k = 0; k < 3; ++k) {
      CHECK(s.hand_init[k] == e.hand_init[k]);
      CHECK(s.goal_low[k] == e.goal_low[k]);
      CHECK(s.goal_high[k] == e.goal_high[k]);
    }
    // float32 bounds as gym stores them, equal to the shared sampling table
    const SamplingSpec& row = kMT10Sampling[e.index];
    CHECK(std::string(row.name) == e.name);
    CHECK(row.vec_dim == s.vec_dim);
    CHECK(row.reject_min_xy == s.reject_min_xy);
    for (int k = 0; k < e.dim; ++k) {
      CHECK(s.vec_low[k] == (float)e.low[k]);
      CHECK(s.vec_high[k] == (float)e.high[k]);
      CHECK(row.low[k] == s.vec_low[k]);
      CHECK(row.high[k] == s.vec_high[k]);
    }
    // the 50 MT10 vectors lie in the ranges; the peg's rejection rule holds
    for (int i = 0; i < kGoalsPerTask; ++i) {
      std::vector<double> v = mt10_vector(e.index, i);
      for (int k = 0; k < e.dim; ++k) {
        CHECK(v[k] >= (double)s.vec_low[k]);
        CHECK(v[k] <= (double)s.vec_high[k]);
      }
      if (e.index == kPeg) CHECK(std::hypot(v[0] - v[3], v[1] - v[4]) >= 0.1);
    }
  }
  CHECK(make_task(kPeg)->spec().reject_min_xy == 0.1);
}

TEST_CASE("button-press-topdown: reset layout, observation and the V2 reward") {
  auto env = make_env(kButton);
  Sim& s = env->sim();
  std::vector<double> v = mt10_vector(kButton, 3);
  double obs[39];
  env->reset(v.data(), obs);

  // target = hole site = B + R (0, -0.10, 0) with R the box's -1.57 rad turn about x (spec 2.7:
  // not exactly -pi/2, so the hole sits 0.08 mm toward -y; 0.215 up, read after forward);
  // point ~ B + (0,0,0.193)
  const double turn = -1.57;
  const double* g = env->task().target();
  CHECK(g[0] == doctest::Approx(v[0]).epsilon(1e-9));
  CHECK(g[1] == doctest::Approx(v[1] - 0.10 * std::cos(turn)).epsilon(1e-12));
  CHECK(std::fabs(g[1] - v[1]) > 7e-5);
  CHECK(g[2] == doctest::Approx(v[2] - 0.10 * std::sin(turn)).epsilon(1e-12));
  CHECK(std::fabs(g[2] - 0.215) < 1e-6);
  CHECK(obs[4] == doctest::Approx(v[0]).epsilon(1e-6));
  CHECK(obs[5] == doctest::Approx(v[1]).epsilon(1e-6));
  CHECK(std::fabs(obs[6] - (v[2] + 0.193)) < 0.002);
  // observed quaternion: the button body's (w, x, y, z), a -1.57 turn about x
  CHECK(obs[7] == doctest::Approx(std::cos(-0.785)).epsilon(1e-6));
  CHECK(obs[8] == doctest::Approx(std::sin(-0.785)).epsilon(1e-6));
  CHECK(obs[9] == 0.0);
  CHECK(obs[10] == 0.0);
  // hand, zeros of the second object, previous frame = current frame, goal
  const double* hand = s.body_pos(s.body("hand"));
  for (int k = 0; k < 3; ++k) CHECK(obs[k] == hand[k]);
  for (int k = 11; k < 18; ++k) CHECK(obs[k] == 0.0);
  for (int k = 0; k < 18; ++k) CHECK(obs[18 + k] == obs[k]);
  for (int k = 0; k < 3; ++k) CHECK(obs[36 + k] == g[k]);
  EpisodeState ep = env->task().episode_state();
  REQUIRE(ep.n == 4);
  // |hole.z - buttonStart.z|: the sites 0.0935 apart along the box's turned local y
  const double init_to_target = -0.0935 * std::sin(turn);
  CHECK(ep.data[3] == doctest::Approx(init_to_target).epsilon(1e-12));

  // hand-placed states: far above, on the point (pressing), and with the button pressed in
  int btn = s.joint("btnbox_joint");
  struct State {
    double q, hx, hy, hz_above_point;
    double grip;
  };
  const State states[] = {{0.0, 0.05, 0.6, 0.2, 1.0},
                          {0.0, 0.0, 0.0, 0.045, 1.0},
                          {-0.04, 0.0, 0.0, 0.05, -1.0},
                          {-0.08, 0.005, -0.01, 0.045, 0.5}};
  for (const State& st : states) {
    s.set_joint_qpos(btn, st.q);
    s.forward();
    double p[3] = {s.body_pos(s.body("button"))[0], s.body_pos(s.body("button"))[1],
                   s.body_pos(s.body("button"))[2] + 0.193};
    place_hand(*env, p[0] + st.hx, p[1] + st.hy, p[2] + st.hz_above_point);
    double act[4] = {0, 0, 0, st.grip};
    StepInfo info = observe_and_evaluate(*env, act, obs);
    double tcp[3];
    ref_tcp(s, tcp);
    CHECK(obs[6] == doctest::Approx(p[2]).epsilon(1e-12));
    double tcp_to_obj = ref_dist(p, tcp);
    double obj_to_target = std::fabs(g[2] - p[2]);
    double near = ref_tol(tcp_to_obj, 0, 0.01, ref_dist(p, s.init_tcp), false);
    double pressed = ref_tol(obj_to_target, 0, 0.005, init_to_target, false);
    double r = 5 * ref_ham(1 - obs[3], near) + (tcp_to_obj <= 0.03 ? 5 * pressed : 0);
    CAPTURE(st.q);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.grasp_reward == doctest::Approx(near).epsilon(1e-9));
    CHECK(info.in_place_reward == doctest::Approx(pressed).epsilon(1e-9));
    CHECK(info.obj_to_target == doctest::Approx(obj_to_target).epsilon(1e-9));
    CHECK(info.near_object == (tcp_to_obj <= 0.05 ? 1.0 : 0.0));
    CHECK(info.success == (obj_to_target <= 0.02));
  }

  // success threshold: the point 0.02 above the target, give or take 1 mm
  for (double side : {-0.001, 0.001}) {
    double q = g[2] + 0.02 + side - 0.193 - v[2];
    s.set_joint_qpos(btn, q);
    s.forward();
    double act[4] = {0, 0, 0, 1};
    StepInfo info = observe_and_evaluate(*env, act, obs);
    CHECK(std::fabs(obs[6] - (g[2] + 0.02 + side)) < 1e-6);  // the axis is turned 1.57, not pi/2
    CHECK(info.success == (side < 0));
  }
}

TEST_CASE("peg-insert-side: reset layout, observation and the V2 reward") {
  auto env = make_env(kPeg);
  Sim& s = env->sim();
  std::vector<double> v = mt10_vector(kPeg, 5);
  double obs[39];
  env->reset(v.data(), obs);
  const double Q[3] = {v[3], v[4], v[5]};

  // target = Q + (0.03, 0, 0.13); the point is pegGrasp = peg + (0.03, 0, 0.01); quat (x,y,z,w)
  const double* g = env->task().target();
  CHECK(g[0] == doctest::Approx(Q[0] + 0.03).epsilon(1e-12));
  CHECK(g[1] == doctest::Approx(Q[1]).epsilon(1e-12));
  CHECK(g[2] == doctest::Approx(Q[2] + 0.13).epsilon(1e-12));
  CHECK(obs[4] == doctest::Approx(v[0] + 0.03).epsilon(1e-9));
  CHECK(obs[5] == doctest::Approx(v[1]).epsilon(1e-9));
  CHECK(obs[6] == doctest::Approx(v[2] + 0.01).epsilon(1e-9));
  CHECK(std::fabs(obs[7]) < 1e-9);
  CHECK(std::fabs(obs[8]) < 1e-9);
  CHECK(std::fabs(obs[9]) < 1e-9);
  CHECK(obs[10] == doctest::Approx(1.0).epsilon(1e-12));
  for (int k = 11; k < 18; ++k) CHECK(obs[k] == 0.0);
  for (int k = 0; k < 3; ++k) CHECK(obs[36 + k] == g[k]);
  // hole site at the entrance Q + (0.096, 0, 0.13)
  const double* hole = s.site_pos(s.site("hole"));
  CHECK(hole[0] == doctest::Approx(Q[0] + 0.096).epsilon(1e-9));
  CHECK(hole[2] == doctest::Approx(Q[2] + 0.13).epsilon(1e-9));
  // V2's peg_head_pos_init: the head of the peg resting at its XML place, about (-0.1, 0.6, 0.015)
  EpisodeState ep = env->task().episode_state();
  REQUIRE(ep.n == 6);
  const double* head0 = ep.data + 3;
  CHECK(std::fabs(head0[0] + 0.1) < 0.005);
  CHECK(std::fabs(head0[1] - 0.6) < 0.005);
  CHECK(std::fabs(head0[2] - 0.015) < 0.003);

  int peg_joint = s.m->body_jntadr[s.body("peg")];
  auto place_head = [&](double x, double y, double z) {
    double body[3] = {x + 0.1, y, z};
    s.set_free_joint_pos(peg_joint, body);
    s.forward();
  };
  const double zero1[3] = {Q[0] + 0.11, Q[1] + 0.1, Q[2] + 0.01};
  const double one1[3] = {Q[0] + 0.15, Q[1] - 0.1, Q[2] + 0.096};
  const double zero2[3] = {Q[0] + 0.11, Q[1] + 0.1, Q[2] + 0.16};
  const double one2[3] = {Q[0] + 0.17, Q[1] - 0.1, Q[2] + 0.19};

  // head positions: on the table (reset), inside the lower prism, in front of the hole, and in
  // it; the hand on the grasp site or away
  struct State {
    double head[3];
    bool hand_on_peg;
    double grip;
  };
  const State states[] = {
      {{v[0] - 0.1, v[1], v[2]}, false, 0.0},
      {{v[0] - 0.1, v[1], v[2]}, true, 1.0},
      {{Q[0] + 0.13, Q[1] + 0.02, Q[2] + 0.05}, true, 1.0},
      {{Q[0] + 0.16, Q[1] - 0.01, Q[2] + 0.17}, false, 0.3},
      {{Q[0] + 0.14, Q[1], Q[2] + 0.13}, true, 1.0},
      {{Q[0] + 0.05, Q[1], Q[2] + 0.13}, true, 1.0},
  };
  for (const State& st : states) {
    place_head(st.head[0], st.head[1], st.head[2]);
    const double* grasp = s.site_pos(s.site("pegGrasp"));
    if (st.hand_on_peg)
      place_hand(*env, grasp[0], grasp[1] + 0.003, grasp[2] + 0.045);
    else
      place_hand(*env, 0.1, 0.55, 0.25);
    double act[4] = {0.2, -0.1, 0.3, st.grip};
    StepInfo info = observe_and_evaluate(*env, act, obs);

    const double* p = obs + 4;
    const double* head = s.site_pos(s.site("pegHead"));
    CHECK(head[0] == doctest::Approx(st.head[0]).epsilon(1e-9));
    double tcp[3];
    ref_tcp(s, tcp);
    auto scaled = [](const double* a, const double* b) {
      return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + 4 * (a[1] - b[1]) * (a[1] - b[1]) +
                       4 * (a[2] - b[2]) * (a[2] - b[2]));
    };
    double d = scaled(head, g);
    double ip = ref_tol(d, 0, 0.07, scaled(head0, g), false);
    ip = ref_ham(ip, ref_ham(ref_prism(head, zero2, one2), ref_prism(head, zero1, one1)));
    // the base caging reward, high density (r 0.0075, s 0.03, xi 0.005), o0 = v[0:3]
    const double* lp = s.body_pos(s.body("leftpad"));
    const double* rp = s.body_pos(s.body("rightpad"));
    double cl = ref_tol(std::fabs(lp[1] - p[1]), 0.0075, 0.03,
                        std::fabs(std::fabs(lp[1] - v[1]) - 0.03), false);
    double cr = ref_tol(std::fabs(rp[1] - p[1]), 0.0075, 0.03,
                        std::fabs(std::fabs(rp[1] - v[1]) - 0.03), false);
    double xz = std::hypot(tcp[0] - p[0], tcp[2] - p[2]);
    double xz_margin = std::hypot(v[0] - s.init_tcp[0], v[2] - s.init_tcp[2]) - 0.005;
    double caging = ref_ham(ref_ham(cl, cr), ref_tol(xz, 0, 0.005, xz_margin, false));
    double gripping = caging > 0.97 ? std::min(std::max(0.0, st.grip), 1.0) : 0.0;
    double og = (ref_ham(caging, gripping) + caging) / 2;
    double tcp_to_obj = ref_dist(p, tcp);
    bool lifted = tcp_to_obj < 0.08 && obs[3] > 0 && p[2] - 0.01 > v[2];
    if (lifted) og = 1;
    double r = ref_ham(og, ip) + (lifted ? 1 + 5 * ip : 0);
    if (d <= 0.07) r = 10;
    CAPTURE(st.head[0] - Q[0]);
    CAPTURE(st.head[2] - Q[2]);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-9));
    CHECK(info.grasp_reward == doctest::Approx(og).epsilon(1e-9));
    CHECK(info.in_place_reward == doctest::Approx(ip).epsilon(1e-9));
    CHECK(info.obj_to_target == doctest::Approx(d).epsilon(1e-9));
    CHECK(info.success == (d <= 0.07));
    CHECK(info.near_object == (tcp_to_obj <= 0.03 ? 1.0 : 0.0));
  }
  // the states above cover both prisms, the lifted bonus and the in-hole reward of 10
  place_head(Q[0] + 0.13, Q[1] + 0.02, Q[2] + 0.05);
  CHECK(ref_prism(s.site_pos(s.site("pegHead")), zero1, one1) < 1.0);

  // success threshold: head on the axis, 0.07 from the target in x, give or take 1 mm
  for (double side : {-0.001, 0.001}) {
    place_head(g[0] + 0.07 + side, g[1], g[2]);
    double act[4] = {0, 0, 0, 1};
    StepInfo info = observe_and_evaluate(*env, act, obs);
    CHECK(info.success == (side < 0));
    CHECK((info.reward == 10.0) == (side < 0));
  }
  // y counts double: 0.036 off the axis at the target fails, 0.034 passes
  for (double dy : {0.034, 0.036}) {
    place_head(g[0], g[1] + dy, g[2]);
    double act[4] = {0, 0, 0, 1};
    CHECK(observe_and_evaluate(*env, act, obs).success == (dy < 0.035));
  }
}

TEST_CASE("window-open and window-close: reset layout, observation and the V2 reward") {
  for (int index : {kWindowOpen, kWindowClose}) {
    bool open = index == kWindowOpen;
    CAPTURE(open);
    auto env = make_env(index);
    Sim& s = env->sim();
    std::vector<double> v = mt10_vector(index, 7);
    double obs[39];
    env->reset(v.data(), obs);
    int slide = s.joint("window_slide");

    // open: pane closed, target W + (0.2, 0, 0); close: pane open (0.2), target W
    CHECK(s.joint_qpos(slide) == (open ? 0.0 : 0.2));
    const double* g = env->task().target();
    CHECK(g[0] == doctest::Approx(v[0] + (open ? 0.2 : 0.0)).epsilon(1e-12));
    CHECK(g[1] == v[1]);
    CHECK(g[2] == v[2]);
    // the point: handleOpenStart = W + (-0.04 + q, -0.095, 0), handleCloseStart = W + (0.01 + q,
    // ..)
    double q0 = s.joint_qpos(slide);
    CHECK(obs[4] == doctest::Approx(v[0] + (open ? -0.04 : 0.01) + q0).epsilon(1e-9));
    CHECK(obs[5] == doctest::Approx(v[1] - 0.095).epsilon(1e-9));
    CHECK(obs[6] == doctest::Approx(v[2]).epsilon(1e-9));
    for (int k = 7; k < 18; ++k) CHECK(obs[k] == 0.0);
    for (int k = 0; k < 18; ++k) CHECK(obs[18 + k] == obs[k]);
    // handle_init, read after forward (our decision on V2's stale read)
    double handle_init[3] = {v[0] + (open ? -0.04 : 0.21), v[1] - 0.095, v[2]};

    struct State {
      double q, hx, hy, hz;
    };
    const State states[] = {{0.0, 0.0, 0.4, 0.2},
                            {0.05, -0.03, -0.03, -0.08},
                            {0.12, 0.01, 0.0, 0.045},
                            {0.2, 0.0, -0.02, 0.0},
                            {0.195, -0.05, 0.2, 0.1}};
    for (const State& st : states) {
      s.set_joint_qpos(slide, st.q);
      s.forward();
      const double* site = s.site_pos(s.site(open ? "handleOpenStart" : "handleCloseStart"));
      double p[3] = {site[0], site[1], site[2]};
      if (st.hy == 0.4)
        place_hand(*env, 0.0, 0.4, 0.2);
      else
        place_hand(*env, p[0] + st.hx, p[1] + st.hy, p[2] + st.hz);
      double act[4] = {0, 0, 0, 1};
      StepInfo info = observe_and_evaluate(*env, act, obs);
      double tcp[3];
      ref_tcp(s, tcp);
      double obj_to_target = std::fabs(p[0] - g[0]);
      double in_place = ref_tol(obj_to_target, 0, 0.05, open ? 0.15 : 0.16, false);
      double reach = ref_tol(ref_dist(p, tcp), 0, 0.02,
                             std::fabs(ref_dist(handle_init, s.init_tcp) - 0.02), !open);
      CAPTURE(st.q);
      CHECK(info.reward == doctest::Approx(10 * ref_ham(reach, in_place)).epsilon(1e-9));
      CHECK(info.grasp_reward == doctest::Approx(reach).epsilon(1e-9));
      CHECK(info.in_place_reward == doctest::Approx(in_place).epsilon(1e-9));
      CHECK(info.obj_to_target == doctest::Approx(obj_to_target).epsilon(1e-9));
      CHECK(info.success == (obj_to_target <= 0.05));
      CHECK(info.grasp_success == 1.0);
    }

    // success thresholds: open needs q >= 0.19, close q <= 0.04
    const double edge = open ? 0.19 : 0.04;
    for (double side : {-0.001, 0.001}) {
      s.set_joint_qpos(slide, edge + side);
      s.forward();
      double act[4] = {0, 0, 0, 1};
      StepInfo info = observe_and_evaluate(*env, act, obs);
      CHECK(info.success == (open ? side > 0 : side < 0));
    }
  }
}

TEST_CASE("tasks c: scripted experts succeed on our scenes (10 MT10 vectors each)") {
  for (int index : {kButton, kPeg, kWindowOpen, kWindowClose}) {
    auto env = make_env(index);
    int wins = 0;
    for (int i = 0; i < 10; ++i) {
      std::vector<double> v = mt10_vector(index, i);
      if (run_expert(*env, v.data()) > 0) ++wins;
    }
    CAPTURE(kMT10Names[index]);
    CHECK(wins >= 8);
  }
}

TEST_CASE("tasks c: the button is pressed beyond its 6 cm joint range by the expert") {
  // success needs the cap point 7.3 cm down; check the expert gets the joint past -0.073
  auto env = make_env(kButton);
  Sim& s = env->sim();
  int btn = s.joint("btnbox_joint");
  std::vector<double> v = mt10_vector(kButton, 0);
  double obs[39], act[4], lowest = 0;
  StepInfo info;
  env->reset(v.data(), obs);
  CHECK(std::fabs(s.joint_qpos(btn)) < 0.002);
  for (int t = 0; t < 150; ++t) {
    env->task().expert(obs, act);
    env->step(act, obs, &info);
    lowest = std::min(lowest, s.joint_qpos(btn));
  }
  CHECK(lowest < -0.073);
  // and the cap stops near the genuine scene's depth under the same expert (q -0.091), not
  // 10 cm down (q -0.164 with the earlier 1 kg hand, whose weld pressed 4x harder)
  CHECK(lowest > -0.11);
}

TEST_CASE("tasks c: our hand's weld force scale and rest sag match the genuine arm's") {
  if (!genuine_present()) {
    MESSAGE("skipped: " << kGenuine << " is absent");
    return;
  }
  // MuJoCo scales a soft constraint's force by its approximate inverse inertia: with the same
  // value the same weld stretch gives the same force on what the hand touches
  auto weld_mass = [](SawyerEnv& e) {
    const mjData* d = e.sim().d;
    for (int i = 0; i < d->nefc; ++i)
      if (d->efc_type[i] == mjCNSTR_EQUALITY) return 1.0 / d->efc_diagApprox[i];
    return 0.0;
  };
  ScenePair p = reset_pair(kButton, 0);
  SawyerEnv& ours = *p.ours;
  SawyerEnv& genuine = *p.genuine;
  const double* a = p.a;
  const double* b = p.b;
  double mo = weld_mass(ours), mg = weld_mass(genuine);
  CAPTURE(mo);
  CAPTURE(mg);
  CHECK(mg > 0);
  CHECK(mo == doctest::Approx(mg).epsilon(0.03));
  // the hand hangs below the mocap by the same 4-6 mm after the reset hold
  const double* po = ours.sim().d->mocap_pos;
  const double* pg = genuine.sim().d->mocap_pos;
  CHECK(std::fabs((po[2] - a[2]) - (pg[2] - b[2])) < 0.0015);
}

TEST_CASE("tasks c: the same task code runs on the genuine Meta-World scenes") {
  if (!genuine_present()) {
    MESSAGE("skipped: " << kGenuine << " is absent");
    return;
  }
  for (int index : {kButton, kPeg, kWindowOpen, kWindowClose}) {
    CAPTURE(kMT10Names[index]);
    // the reset layout agrees: goal and object point (the button point to 2 mm, it rests on its
    // soft limit), quaternion convention
    ScenePair p = reset_pair(index, 1);
    auto& genuine = p.genuine;
    const double* a = p.a;
    const double* b = p.b;
    for (int k = 36; k < 39; ++k) CHECK(a[k] == doctest::Approx(b[k]).epsilon(1e-3));
    for (int k = 4; k < 7; ++k) CHECK(std::fabs(a[k] - b[k]) < 0.002);
    for (int k = 7; k < 11; ++k) CHECK(std::fabs(a[k] - b[k]) < 1e-3);
    // the expert solves it there too (3 vectors)
    int wins = 0;
    for (int i = 0; i < 3; ++i) {
      std::vector<double> w = mt10_vector(index, i);
      if (run_expert(*genuine, w.data()) > 0) ++wins;
    }
    CHECK(wins >= 2);
  }
}
