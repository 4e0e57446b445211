// Tests of the door-open, drawer-open and drawer-close tasks (spec §2.4-§2.6, §5.2): scene facts,
// the observed point and quaternion layout, success thresholds, V2 reward values at hand-set
// states (the formulas re-derived here from the spec, independently of reward_utils), task-vector
// ranges, the scripted experts, the same task code on the genuine Meta-World scenes, and our
// object models on the genuine robot.
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "env/registry.h"
#include "env/sawyer.h"
#include "env/task_vectors.h"

using namespace env;

namespace {

const std::string kShared = std::string(PACO_SOURCE_DIR) + "/../shared";
const std::string kAssets = kShared + "/metaworld_v2_assets";

bool exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

// one instance of a task on our scene (assets empty) or the genuine one
std::unique_ptr<SawyerEnv> make_env(const std::string& name, const std::string& assets = "") {
  auto task = make_task(name);
  std::string path = scene_path(*task, assets);
  return std::make_unique<SawyerEnv>(std::move(task), load_model(path), path);
}

// the spec's tolerance and Hamacher product, written out again for the checks
double tol_long_tail(double x, double lo, double hi, double m) {
  if (x >= lo && x <= hi) return 1.0;
  if (m == 0) return 0.0;
  double d = (x < lo ? lo - x : x - hi) / m;
  return 1.0 / (1.0 + 9.0 * d * d);
}
double tol_gaussian(double x, double lo, double hi, double m) {
  if (x >= lo && x <= hi) return 1.0;
  if (m == 0) return 0.0;
  double d = (x < lo ? lo - x : x - hi) / m;
  return std::pow(0.1, d * d);
}
double ham(double a, double b) {
  double den = a + b - a * b;
  return den > 0 ? a * b / den : 0.0;
}
double norm(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }

// move our free-floating hand to `pos` (orientation kept), then recompute the state
void place_hand(SawyerEnv& e, const double pos[3]) {
  Sim& s = e.sim();
  s.set_free_joint_pos(s.joint("hand_free"), pos);
  s.forward();
}

// observation and task evaluation of the current (hand-set) state
StepInfo eval_now(SawyerEnv& e, const double act[4], double obs[39]) {
  e.sim().forward();
  e.observe(obs);
  return e.task().evaluate(e.sim(), act, obs);
}

// a fixed door position / drawer position inside the ranges
const double kDoor[3] = {0.05, 0.9, 0.15};
const double kDrawer[3] = {0.03, 0.9, 0.0};

// fraction of `episodes` expert episodes (MT10 seed-0 vectors 0..episodes-1) that succeed in
// 150 steps; also the most negative value the task's joint reaches
double expert_success(const std::string& name, const std::string& assets, int episodes,
                      const char* joint, double* min_q = nullptr) {
  auto vecs = mt10_task_vectors(0);
  int ti = mt10_index(name);
  auto e = make_env(name, assets);
  int j = e->sim().joint(joint);
  int wins = 0;
  double lowest = 0;
  for (int ep = 0; ep < episodes; ++ep) {
    double obs[39], act[4];
    e->reset(vecs.data() + (size_t)(ti * kGoalsPerTask + ep) * 6, obs);
    bool ok = false;
    for (int t = 0; t < 150; ++t) {
      e->task().expert(obs, act);
      StepInfo info;
      e->step(act, obs, &info);
      ok = ok || info.success;
      lowest = std::min(lowest, e->sim().joint_qpos(j));
    }
    wins += ok;
  }
  if (min_q) *min_q = lowest;
  return wins / (double)episodes;
}

}  // namespace

//---- scenes ----

TEST_CASE("door scene: cabinet, hinge and the massless handle marker as the spec gives") {
  auto e = make_env("door-open");
  const mjModel* m = e->sim().m;
  int link = e->sim().body("door_link");
  int j = e->sim().joint("doorjoint");
  int h = e->sim().geom("handle");
  // the door's mass comes from the collision geoms only (density 1000): 2.23 kg
  CHECK(m->body_mass[link] == doctest::Approx(2.2298).epsilon(1e-3));
  CHECK(m->jnt_type[j] == mjJNT_HINGE);
  CHECK(m->jnt_limited[j]);
  CHECK(m->jnt_range[2 * j] == -2.0);
  CHECK(m->jnt_range[2 * j + 1] == 0.0);
  CHECK(m->dof_damping[m->jnt_dofadr[j]] == 2.0);
  CHECK(m->dof_armature[m->jnt_dofadr[j]] == 0.001);
  // default limit softness (spec §7): the success of other tasks depends on it
  CHECK(m->jnt_solref[2 * j] == doctest::Approx(0.02));
  CHECK(m->jnt_solimp[5 * j] == doctest::Approx(0.9));
  // the marker does not collide
  CHECK(m->geom_contype[h] == 0);
  CHECK(m->geom_conaffinity[h] == 0);
}

TEST_CASE("drawer scene: slide joint and drawer mass as the spec gives") {
  auto e = make_env("drawer-open");
  const mjModel* m = e->sim().m;
  int link = e->sim().body("drawer_link");
  int j = e->sim().joint("goal_slidey");
  CHECK(m->body_mass[link] == doctest::Approx(0.38).epsilon(1e-9));
  CHECK(m->jnt_type[j] == mjJNT_SLIDE);
  CHECK(m->jnt_limited[j]);
  CHECK(m->jnt_range[2 * j] == doctest::Approx(-0.16));
  CHECK(m->jnt_range[2 * j + 1] == 0.0);
  CHECK(m->dof_damping[m->jnt_dofadr[j]] == 2.0);
  CHECK(m->dof_armature[m->jnt_dofadr[j]] == 0.001);
  CHECK(m->jnt_solref[2 * j] == doctest::Approx(0.02));
  CHECK(m->jnt_solimp[5 * j] == doctest::Approx(0.9));
  // the slide axis is world +y
  CHECK(m->jnt_axis[3 * j + 1] == 1.0);
}

//---- door-open ----

TEST_CASE("door-open: observed handle point, quaternion, target and layout") {
  auto e = make_env("door-open");
  double obs[39];
  e->reset(kDoor, obs);
  // closed: D + (0.1907, -0.2071, 0)
  CHECK(obs[4] == doctest::Approx(kDoor[0] + 0.1907).epsilon(1e-4));
  CHECK(obs[5] == doctest::Approx(kDoor[1] - 0.2071).epsilon(1e-4));
  CHECK(obs[6] == doctest::Approx(kDoor[2]).epsilon(1e-4));
  // (x, y, z, w) of the handle frame, about (0.691, -0.151, 0.691, 0.151) up to sign
  double s = obs[7] < 0 ? -1 : 1;
  CHECK(s * obs[7] == doctest::Approx(0.691).epsilon(0.002));
  CHECK(s * obs[8] == doctest::Approx(-0.151).epsilon(0.002));
  CHECK(s * obs[9] == doctest::Approx(0.691).epsilon(0.002));
  CHECK(s * obs[10] == doctest::Approx(0.151).epsilon(0.002));
  // target D + (-0.3, -0.45, 0) in obs[36:39]; no second object; previous frame = current
  CHECK(obs[36] == doctest::Approx(kDoor[0] - 0.3));
  CHECK(obs[37] == doctest::Approx(kDoor[1] - 0.45));
  CHECK(obs[38] == doctest::Approx(kDoor[2]));
  for (int k = 11; k < 18; ++k) CHECK(obs[k] == 0.0);
  for (int k = 0; k < 18; ++k) CHECK(obs[18 + k] == obs[k]);

  // the point rotates with the door about the hinge line at D + (-0.185, -0.1, 0)
  double q_closed[4] = {obs[7], obs[8], obs[9], obs[10]};
  Sim& sim = e->sim();
  for (double th : {-0.5, -1.2, -1.9}) {
    sim.set_joint_qpos(sim.joint("doorjoint"), th);
    sim.forward();
    e->observe(obs);
    double c = std::cos(th), sn = std::sin(th);
    CHECK(obs[4] == doctest::Approx(kDoor[0] - 0.185 + 0.3757 * c + 0.1071 * sn).epsilon(1e-4));
    CHECK(obs[5] == doctest::Approx(kDoor[1] - 0.1 + 0.3757 * sn - 0.1071 * c).epsilon(1e-4));
    // the frame turns with the door: q(th) = rot_z(th) * q(0), compared up to sign
    double w0 = q_closed[3], x0 = q_closed[0], y0 = q_closed[1], z0 = q_closed[2];
    double cw = std::cos(th / 2), sz = std::sin(th / 2);
    double want[4] = {cw * x0 - sz * y0, cw * y0 + sz * x0, cw * z0 + sz * w0, cw * w0 - sz * z0};
    double sign = want[3] * obs[10] < 0 ? -1 : 1;
    for (int k = 0; k < 4; ++k) CHECK(obs[7 + k] == doctest::Approx(sign * want[k]).epsilon(1e-6));
  }
}

TEST_CASE("door-open: success only inside the angle band of the handle's x") {
  auto e = make_env("door-open");
  double obs[39], act[4] = {0, 0, 0, 1};
  e->reset(kDoor, obs);
  Sim& sim = e->sim();
  int j = sim.joint("doorjoint");
  // measured band with the original model: theta in [-1.815, -1.383]
  struct Case {
    double theta;
    bool success;
  } cases[] = {{0.0, false}, {-1.0, false}, {-1.37, false}, {-1.40, true},
               {-1.6, true}, {-1.80, true}, {-1.83, false}, {-2.0, false}};
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.theta);
    StepInfo info = eval_now(*e, act, obs);
    INFO("theta = " << c.theta);
    CHECK(info.success == c.success);
    CHECK(info.success == (std::fabs(obs[4] - obs[36]) <= 0.08));
    if (c.success) CHECK(info.reward == 10.0);
  }
}

TEST_CASE("door-open: V2 reward at hand-set states matches the spec formula") {
  auto e = make_env("door-open");
  double obs[39];
  e->reset(kDoor, obs);
  Sim& sim = e->sim();
  int j = sim.joint("doorjoint");
  struct Case {
    double theta;
    double hand[3];
    double grip;
  } cases[] = {
      {0.0, {0.0, 0.6, 0.2}, 1.0},      // start: far from the handle, above the floor
      {0.0, {-0.3, 0.45, 0.06}, 0.3},   // far and low: below the log floor
      {0.0, {0.2, 0.7, 0.15}, 1.0},     // at the handle
      {-0.02, {0.25, 0.68, 0.15}, -1},  // door barely moved (> pi/90), gripper open
      {-0.3, {0.1, 0.6, 0.16}, 0.5},    // partly open
      {-1.0, {-0.1, 0.55, 0.2}, 2.0},   // more open, effort clipped to 1
  };
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.theta);
    place_hand(*e, c.hand);
    double act[4] = {0, 0, 0, c.grip};
    StepInfo info = eval_now(*e, act, obs);

    // the spec's formula from the observation and the angle
    double grab = (std::fmin(1.0, std::fmax(-1.0, c.grip)) + 1) / 2;
    double q[3] = {obs[4] - 0.05, obs[5], obs[6]};
    double rho = std::hypot(obs[0] - q[0], obs[1] - q[1]);
    double floor = rho <= 0.12 ? 0.0 : 0.04 * std::log(rho - 0.12) + 0.4;
    double above = obs[2] >= floor ? 1.0 : tol_long_tail(floor - obs[2], 0, 0.01, floor / 2);
    double off = norm(obs[0] - obs[4], obs[1] - obs[5] - 0.03, obs[2] - obs[6] + 0.01);
    double nearv = tol_long_tail(off, 0, 0.06, 0.5);
    double ready = ham(above, nearv);
    double opened = 0.2 * (c.theta < -M_PI / 90) +
                    0.8 * tol_long_tail(2 * M_PI / 3 + c.theta, 0, 0.5, M_PI / 3);
    double r = 2 * ham(ready, grab) + 8 * opened;
    INFO("theta = " << c.theta << " hand = " << c.hand[0] << "," << c.hand[1] << "," << c.hand[2]);
    REQUIRE_FALSE(info.success);
    CHECK(info.reward == doctest::Approx(r).epsilon(1e-12));
    CHECK(info.near_object == doctest::Approx(ready).epsilon(1e-12));
    CHECK(info.grasp_reward == doctest::Approx(grab));
    CHECK(info.grasp_success == (grab >= 0.5 ? 1.0 : 0.0));
    CHECK(info.in_place_reward == doctest::Approx(opened).epsilon(1e-12));
    CHECK(info.obj_to_target == 0.0);
  }
  // the low hand case really exercises the floor branch
  sim.set_joint_qpos(j, 0.0);
  double low[3] = {-0.3, 0.45, 0.06};
  place_hand(*e, low);
  e->observe(obs);
  double rho = std::hypot(obs[0] - obs[4] + 0.05, obs[1] - obs[5]);
  CHECK(0.04 * std::log(rho - 0.12) + 0.4 > obs[2]);
}

//---- drawer-open ----

TEST_CASE("drawer-open: observed point, quaternion and target") {
  auto e = make_env("drawer-open");
  double obs[39];
  e->reset(kDrawer, obs);
  // closed: P + (0, -0.17, 0.09), placed before the first observation (mj_forward)
  CHECK(obs[4] == doctest::Approx(kDrawer[0]).epsilon(1e-6));
  CHECK(obs[5] == doctest::Approx(kDrawer[1] - 0.17).epsilon(1e-4));
  CHECK(obs[6] == doctest::Approx(kDrawer[2] + 0.09).epsilon(1e-4));
  CHECK(obs[7] == doctest::Approx(1.0));
  CHECK(obs[8] == 0.0);
  CHECK(obs[9] == 0.0);
  CHECK(obs[10] == 0.0);
  CHECK(obs[36] == doctest::Approx(kDrawer[0]));
  CHECK(obs[37] == doctest::Approx(kDrawer[1] - 0.36));
  CHECK(obs[38] == doctest::Approx(kDrawer[2] + 0.09));
  // the point follows the slide
  Sim& sim = e->sim();
  sim.set_joint_qpos(sim.joint("goal_slidey"), -0.1);
  sim.forward();
  e->observe(obs);
  CHECK(obs[5] == doctest::Approx(kDrawer[1] - 0.27).epsilon(1e-4));
}

TEST_CASE("drawer-open: success needs the slide at or past its -0.16 limit") {
  auto e = make_env("drawer-open");
  double obs[39], act[4] = {0, 0, 0, -1};
  e->reset(kDrawer, obs);
  Sim& sim = e->sim();
  int j = sim.joint("goal_slidey");
  struct Case {
    double q;
    bool success;
  } cases[] = {{0.0, false},    {-0.15, false}, {-0.1595, false},
               {-0.1605, true}, {-0.2, true},   {-0.2205, false}};
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.q);
    StepInfo info = eval_now(*e, act, obs);
    INFO("q = " << c.q);
    CHECK(info.success == c.success);
    CHECK(info.obj_to_target == doctest::Approx(std::fabs(0.19 + c.q)).epsilon(1e-3));
  }
}

TEST_CASE("drawer-open: V2 reward at hand-set states matches the spec formula") {
  auto e = make_env("drawer-open");
  double obs[39];
  e->reset(kDrawer, obs);
  Sim& sim = e->sim();
  int j = sim.joint("goal_slidey");
  const double* t0 = sim.init_tcp;
  struct Case {
    double q;
    double hand[3];
    double grip;
  } cases[] = {
      {0.0, {0.0, 0.6, 0.2}, -1},       // start
      {0.0, {0.03, 0.73, 0.08}, -1},    // at the handle
      {-0.08, {0.03, 0.64, 0.09}, 1},   // halfway, hand close
      {-0.1, {0.2, 0.5, 0.3}, 0},       // halfway, hand away
      {-0.15, {0.03, 0.58, 0.07}, -1},  // nearly open
  };
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.q);
    place_hand(*e, c.hand);
    double act[4] = {0, 0, 0, c.grip};
    StepInfo info = eval_now(*e, act, obs);
    const double* h = obs;
    const double* k = obs + 4;
    const double* g = obs + 36;
    double err = norm(k[0] - g[0], k[1] - g[1], k[2] - g[2]);
    double open = tol_long_tail(err, 0, 0.02, 0.2);
    double k0[3] = {g[0], g[1] + 0.2, g[2]};
    double cage = tol_long_tail(norm(3 * (k[0] - h[0]), 3 * (k[1] - h[1]), k[2] - h[2]), 0, 0.01,
                                norm(3 * (k0[0] - t0[0]), 3 * (k0[1] - t0[1]), k0[2] - t0[2]));
    INFO("q = " << c.q);
    CHECK(info.reward == doctest::Approx(5 * (cage + open)).epsilon(1e-12));
    CHECK(info.grasp_reward == doctest::Approx(cage).epsilon(1e-12));
    CHECK(info.in_place_reward == doctest::Approx(open).epsilon(1e-12));
    CHECK(info.obj_to_target == doctest::Approx(err).epsilon(1e-12));
    CHECK(info.near_object == (norm(k[0] - h[0], k[1] - h[1], k[2] - h[2]) <= 0.03 ? 1.0 : 0.0));
    CHECK(info.grasp_success == (obs[3] > 0 ? 1.0 : 0.0));
    CHECK_FALSE(info.success);
  }
}

//---- drawer-close ----

TEST_CASE("drawer-close: starts pulled out; observed point, zero quaternion, target") {
  auto e = make_env("drawer-close");
  double obs[39];
  e->reset(kDrawer, obs);
  CHECK(e->sim().joint_qpos(e->sim().joint("goal_slidey")) == doctest::Approx(-0.15));
  // obj_init_pos = (P.x, 0.58, 0.14)
  CHECK(obs[4] == doctest::Approx(kDrawer[0]).epsilon(1e-6));
  CHECK(obs[5] == doctest::Approx(0.58).epsilon(1e-4));
  CHECK(obs[6] == doctest::Approx(0.14).epsilon(1e-4));
  for (int k = 7; k < 11; ++k) CHECK(obs[k] == 0.0);
  CHECK(obs[36] == doctest::Approx(kDrawer[0]));
  CHECK(obs[37] == doctest::Approx(kDrawer[1] - 0.16));
  CHECK(obs[38] == doctest::Approx(kDrawer[2] + 0.09));
}

TEST_CASE("drawer-close: success once the slide is back past -0.0315") {
  auto e = make_env("drawer-close");
  double obs[39], act[4] = {0, 0, 0, 1};
  e->reset(kDrawer, obs);
  Sim& sim = e->sim();
  int j = sim.joint("goal_slidey");
  struct Case {
    double q;
    bool success;
  } cases[] = {{-0.15, false}, {-0.05, false}, {-0.033, false}, {-0.030, true}, {0.0, true}};
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.q);
    StepInfo info = eval_now(*e, act, obs);
    INFO("q = " << c.q);
    CHECK(info.success == c.success);
    CHECK(info.obj_to_target == doctest::Approx(norm(0, c.q - 0.01, 0.05)).epsilon(1e-3));
    if (c.success) CHECK(info.reward == 10.0);
  }
}

TEST_CASE("drawer-close: V2 reward at hand-set states matches the spec formula") {
  auto e = make_env("drawer-close");
  double obs[39];
  e->reset(kDrawer, obs);
  Sim& sim = e->sim();
  int j = sim.joint("goal_slidey");
  double o0[3] = {obs[4], obs[5], obs[6]};
  const double* t0 = sim.init_tcp;
  struct Case {
    double q;
    double hand[3];
    double grip;
  } cases[] = {
      {-0.15, {0.0, 0.6, 0.2}, 1},      // start
      {-0.15, {0.03, 0.58, 0.185}, 1},  // tcp right at the point
      {-0.15, {0.03, 0.57, 0.19}, 0},   // no closing effort: no reach reward
      {-0.1, {0.03, 0.62, 0.2}, 0.4},   // pushing, partial effort
      {-0.05, {0.1, 0.7, 0.3}, 1},      // nearly closed, hand away
  };
  for (const Case& c : cases) {
    sim.set_joint_qpos(j, c.q);
    place_hand(*e, c.hand);
    double act[4] = {0, 0, 0, c.grip};
    StepInfo info = eval_now(*e, act, obs);
    double tcp[3];
    sim.tcp_center(tcp);
    const double* p = obs + 4;
    const double* g = obs + 36;
    double ptg = norm(p[0] - g[0], p[1] - g[1], p[2] - g[2]);
    double o0_to_g = norm(o0[0] - g[0], o0[1] - g[1], o0[2] - g[2]);
    double in_place = tol_long_tail(ptg, 0, 0.05, std::fabs(o0_to_g - 0.05));
    double ptt = norm(p[0] - tcp[0], p[1] - tcp[1], p[2] - tcp[2]);
    double o0_to_t0 = norm(o0[0] - t0[0], o0[1] - t0[1], o0[2] - t0[2]);
    double reach = tol_gaussian(ptt, 0, 0.005, std::fabs(o0_to_t0 - 0.005));
    reach = ham(reach, std::fmin(std::fmax(0.0, c.grip), 1.0));
    INFO("q = " << c.q << " grip = " << c.grip);
    REQUIRE_FALSE(info.success);
    CHECK(info.reward == doctest::Approx(10 * ham(reach, in_place)).epsilon(1e-12));
    CHECK(info.grasp_reward == doctest::Approx(reach).epsilon(1e-12));
    CHECK(info.in_place_reward == doctest::Approx(in_place).epsilon(1e-12));
    CHECK(info.obj_to_target == doctest::Approx(ptg).epsilon(1e-12));
    CHECK(info.near_object == (ptt <= 0.01 ? 1.0 : 0.0));
    CHECK(info.grasp_success == 1.0);
    if (c.grip <= 0) CHECK(info.reward == 0.0);
  }
  // the in-place margin is 0.1176 (spec §2.6)
  CHECK(std::fabs(norm(o0[0] - obs[36], o0[1] - obs[37], o0[2] - obs[38]) - 0.05) ==
        doctest::Approx(0.1176).epsilon(1e-3));
}

//---- task vectors ----

TEST_CASE("door/drawer task specs: ranges, goal spaces and the seed-0 vectors") {
  struct Expect {
    const char* name;
    float low[3], high[3];
  } expect[] = {{"door-open", {0.0f, 0.85f, 0.15f}, {0.1f, 0.95f, 0.15f}},
                {"drawer-open", {-0.1f, 0.9f, 0.0f}, {0.1f, 0.9f, 0.0f}},
                {"drawer-close", {-0.1f, 0.9f, 0.0f}, {0.1f, 0.9f, 0.0f}}};
  auto vecs = mt10_task_vectors(0);
  for (const Expect& x : expect) {
    auto t = make_task(x.name);
    const TaskSpec& s = t->spec();
    int ti = mt10_index(x.name);
    INFO(x.name);
    CHECK(s.vec_dim == 3);
    CHECK(s.reject_min_xy == 0.0);
    CHECK(s.hand_init[0] == 0.0);
    CHECK(s.hand_init[1] == 0.6);
    CHECK(s.hand_init[2] == 0.2);
    for (int k = 0; k < 3; ++k) {
      CHECK(s.vec_low[k] == x.low[k]);
      CHECK(s.vec_high[k] == x.high[k]);
      // the sampling table used to regenerate MT10(seed=0) agrees
      CHECK(kMT10Sampling[ti].low[k] == x.low[k]);
      CHECK(kMT10Sampling[ti].high[k] == x.high[k]);
    }
    // the 50 vectors lie in the range
    for (int i = 0; i < kGoalsPerTask; ++i)
      for (int k = 0; k < 3; ++k) {
        double v = vecs[(size_t)(ti * kGoalsPerTask + i) * 6 + k];
        CHECK(v >= (double)x.low[k]);
        CHECK(v <= (double)x.high[k]);
      }
  }
  // goal spaces: door's thin box, the drawers' hand bounds
  auto door = make_task("door-open");
  CHECK(door->spec().goal_low[0] == -0.3);
  CHECK(door->spec().goal_high[1] == 0.5);
  CHECK(door->spec().goal_low[2] == 0.1499);
  auto drawer = make_task("drawer-close");
  CHECK(drawer->spec().goal_low[1] == 0.40);
  CHECK(drawer->spec().goal_high[2] == 0.5);

  // against the CSV next to the spec (skipped when absent)
  std::ifstream csv(kShared + "/spec/mt10_seed0_task_vectors.csv");
  if (!csv) return;
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string env_name, idx;
    std::getline(ss, env_name, ',');
    std::getline(ss, idx, ',');
    std::string base = env_name.size() > 3 ? env_name.substr(0, env_name.size() - 3) : "";
    if (base != "door-open" && base != "drawer-open" && base != "drawer-close") continue;
    int ti = mt10_index(base), i = std::stoi(idx);
    for (int k = 0; k < 3; ++k) {
      std::string cell;
      std::getline(ss, cell, ',');
      double v = vecs[(size_t)(ti * kGoalsPerTask + i) * 6 + k];
      CHECK(v == doctest::Approx(std::stod(cell)).epsilon(1e-12));
    }
    ++rows;
  }
  CHECK(rows == 150);
}

//---- scripted experts ----

TEST_CASE("scripted experts succeed on our scenes (10 MT10 vectors each)") {
  double min_q = 0;
  CHECK(expert_success("door-open", "", 10, "doorjoint") >= 0.8);
  CHECK(expert_success("drawer-open", "", 10, "goal_slidey", &min_q) >= 0.8);
  // drawer-open succeeds through the soft joint limit (spec §7): q goes past -0.16
  CHECK(min_q < -0.16);
  CHECK(min_q > -0.30);
  CHECK(expert_success("drawer-close", "", 10, "goal_slidey") >= 0.8);
}

TEST_CASE("an idle policy does not succeed (the success tests can fail)") {
  auto vecs = mt10_task_vectors(0);
  for (const char* name : {"door-open", "drawer-open", "drawer-close"}) {
    auto e = make_env(name);
    double obs[39], act[4] = {0, 0, 0, 0};
    e->reset(vecs.data() + (size_t)(mt10_index(name) * kGoalsPerTask) * 6, obs);
    bool any = false;
    for (int t = 0; t < 150; ++t) {
      StepInfo info;
      e->step(act, obs, &info);
      any = any || info.success;
    }
    INFO(name);
    CHECK_FALSE(any);
  }
}

//---- the genuine scenes ----

TEST_CASE("the same task code runs on the genuine Meta-World scenes") {
  if (!exists(kAssets + "/sawyer_xyz/sawyer_door_pull.xml")) {
    MESSAGE("skipped: " << kAssets << " is absent");
    return;
  }
  // door: the genuine mesh handle point and frame agree with our marker, also when the door turns
  auto ours = make_env("door-open");
  auto gen = make_env("door-open", kAssets);
  double oo[39], og[39];
  ours->reset(kDoor, oo);
  gen->reset(kDoor, og);
  for (double th : {0.0, -0.7, -1.5}) {
    for (SawyerEnv* e : {ours.get(), gen.get()}) {
      e->sim().set_joint_qpos(e->sim().joint("doorjoint"), th);
      e->sim().forward();
    }
    ours->observe(oo);
    gen->observe(og);
    INFO("theta = " << th);
    for (int k = 4; k < 7; ++k) CHECK(oo[k] == doctest::Approx(og[k]).epsilon(2e-4));
    for (int k = 7; k < 11; ++k) CHECK(std::fabs(oo[k] - og[k]) < 2e-3);
    for (int k = 36; k < 39; ++k) CHECK(oo[k] == og[k]);
  }
  // drawers: the same observed points and targets
  for (const char* name : {"drawer-open", "drawer-close"}) {
    auto a = make_env(name);
    auto b = make_env(name, kAssets);
    a->reset(kDrawer, oo);
    b->reset(kDrawer, og);
    INFO(name);
    for (int k = 4; k < 11; ++k) CHECK(oo[k] == doctest::Approx(og[k]).epsilon(1e-9));
    for (int k = 36; k < 39; ++k) CHECK(oo[k] == og[k]);
  }
  // the experts succeed there too (3 vectors each)
  CHECK(expert_success("door-open", kAssets, 3, "doorjoint") >= 0.66);
  // and on the far cabinets (y >= 0.85: MT10(seed=0) door vectors 6, 30, 31), where an expert
  // that comes down before it is over the handle catches the handle's end with its fingers
  {
    auto vecs = mt10_task_vectors(0);
    auto e = make_env("door-open", kAssets);
    for (int i : {6, 30, 31}) {
      const double* v = vecs.data() + (size_t)(mt10_index("door-open") * kGoalsPerTask + i) * 6;
      double obs[39], act[4];
      e->reset(v, obs);
      bool ok = false;
      for (int t = 0; t < 150 && !ok; ++t) {
        e->task().expert(obs, act);
        StepInfo info;
        e->step(act, obs, &info);
        ok = info.success;
      }
      CAPTURE(i);
      CHECK(ok);
    }
  }
  double min_q = 0;
  CHECK(expert_success("drawer-open", kAssets, 3, "goal_slidey", &min_q) >= 0.66);
  // the spec measured q of about -0.203 there (soft-limit penetration)
  CHECK(min_q == doctest::Approx(-0.203).epsilon(0.05));
  CHECK(expert_success("drawer-close", kAssets, 3, "goal_slidey") >= 0.66);
}

//---- our objects on the genuine robot ----

namespace {

// a scene folder with the genuine robot, table and includes, but OUR door/drawer object files in
// place of Meta-World's objects (symlinks to ../shared plus two small top files written here), so
// that the object models can be compared without the gripper's differences
std::string make_hybrid_assets() {
  namespace fs = std::filesystem;
  fs::path root = fs::temp_directory_path() / ("paco_hybrid_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "sawyer_xyz");
  fs::create_directories(root / "objects" / "assets");
  fs::path g = fs::path(kAssets);
  fs::create_directory_symlink(g / "scene", root / "scene");
  fs::create_directory_symlink(g / "textures", root / "textures");
  fs::create_directory_symlink(g / "objects" / "meshes", root / "objects" / "meshes");
  for (const auto& f : fs::directory_iterator(g / "objects" / "assets"))
    fs::create_symlink(f.path(), root / "objects" / "assets" / f.path().filename());
  std::string ours = std::string(PACO_SOURCE_DIR) + "/models/objects/";
  fs::create_symlink(ours + "door_cabinet.xml", root / "objects" / "assets" / "paco_door.xml");
  fs::create_symlink(ours + "drawer_cabinet.xml", root / "objects" / "assets" / "paco_drawer.xml");
  // the top files: genuine base includes, our object, the two finger actuators and the weld
  auto write_top = [&](const char* file, const char* object) {
    std::ofstream out(root / "sawyer_xyz" / file);
    out << "<mujoco>\n"
           "  <include file=\"../scene/basic_scene.xml\"/>\n"
           "  <include file=\"../objects/assets/xyz_base_dependencies.xml\"/>\n"
           "  <worldbody><include file=\"../objects/assets/xyz_base.xml\"/></worldbody>\n"
        << "  <include file=\"../objects/assets/" << object << "\"/>\n"
        << "  <actuator>\n"
           "    <position joint=\"r_close\" kp=\"400\" ctrllimited=\"true\" ctrlrange=\"-1 1\"/>\n"
           "    <position joint=\"l_close\" kp=\"400\" ctrllimited=\"true\" ctrlrange=\"-1 1\"/>\n"
           "  </actuator>\n"
           "  <equality><weld body1=\"mocap\" body2=\"hand\" solref=\"0.02 1\"/></equality>\n"
           "</mujoco>\n";
  };
  write_top("sawyer_door_pull.xml", "paco_door.xml");
  write_top("sawyer_drawer.xml", "paco_drawer.xml");
  return root.string();
}

// expert actions recorded on the genuine scene, replayed on the hybrid one: the largest hand
// distance and the largest joint (door angle / drawer slide) difference over an episode
void replay_deviation(const std::string& name, const std::string& hybrid, const double* vec,
                      const char* joint, double* hand_dev, double* joint_dev) {
  auto gen = make_env(name, kAssets);
  auto hyb = make_env(name, hybrid);
  double og[39], oh[39], act[4];
  gen->reset(vec, og);
  hyb->reset(vec, oh);
  int jg = gen->sim().joint(joint), jh = hyb->sim().joint(joint);
  *hand_dev = *joint_dev = 0;
  for (int t = 0; t < 150; ++t) {
    gen->task().expert(og, act);
    StepInfo info;
    gen->step(act, og, &info);
    hyb->step(act, oh, &info);
    *hand_dev = std::max(*hand_dev, norm(og[0] - oh[0], og[1] - oh[1], og[2] - oh[2]));
    *joint_dev =
        std::max(*joint_dev, std::fabs(gen->sim().joint_qpos(jg) - hyb->sim().joint_qpos(jh)));
  }
}

}  // namespace

TEST_CASE("our door and drawer on the genuine robot follow the genuine objects") {
  if (!exists(kAssets + "/objects/assets/xyz_base.xml")) {
    MESSAGE("skipped: " << kAssets << " is absent");
    return;
  }
  std::string hybrid = make_hybrid_assets();
  auto vecs = mt10_task_vectors(0);
  struct Case {
    const char* name;
    const char* joint;
    double hand_tol, joint_tol;  // largest allowed deviation over the episode
  } cases[] = {{"door-open", "doorjoint", 0.03, 0.05},
               {"drawer-open", "goal_slidey", 0.005, 0.005},
               {"drawer-close", "goal_slidey", 0.005, 0.005}};
  for (const Case& c : cases) {
    int ti = mt10_index(c.name);
    double worst_hand = 0, worst_joint = 0;
    // the first five MT10 vectors of the task
    for (int i = 0; i < 5; ++i) {
      double hd, jd;
      replay_deviation(c.name, hybrid, vecs.data() + (size_t)(ti * kGoalsPerTask + i) * 6, c.joint,
                       &hd, &jd);
      worst_hand = std::max(worst_hand, hd);
      worst_joint = std::max(worst_joint, jd);
    }
    INFO(c.name << ": hand " << worst_hand << " m, joint " << worst_joint);
    CHECK(worst_hand < c.hand_tol);
    CHECK(worst_joint < c.joint_tol);
  }
  std::filesystem::remove_all(hybrid);
}
