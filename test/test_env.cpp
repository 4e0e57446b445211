// Tests of src/env (base, reward helpers, reach/push/pick-place, task vectors, VecEnv).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "env/benchmark.h"
#include "env/registry.h"
#include "env/reward_utils.h"
#include "env/sawyer.h"
#include "env/task_vectors.h"
#include "env/vec_env.h"
#include "scratch.h"
#include "seed0_vectors.h"
#include "util/error.h"
#include "util/rng.h"
#include "util/fs.h"

namespace {

const std::string kShared = std::string(PACO_SOURCE_DIR) + "/../shared";
const std::string kAssets = kShared + "/metaworld_v2_assets";

// one instance of a task on our scene
std::unique_ptr<env::SawyerEnv> make_env(const std::string& name, const std::string& assets = "") {
  std::unique_ptr<env::Task> t = env::make_task(name);
  std::string path = env::scene_path(*t, assets);
  return std::make_unique<env::SawyerEnv>(std::move(t), env::load_model(path), path);
}

// put the (free) hand at pos with the fingers at (r, l), the puck at obj; mj_forward
void place(env::SawyerEnv& e, const double hand[3], double r_close, double l_close,
           const double* obj) {
  env::Sim& s = e.sim();
  int hj = s.m->body_jntadr[s.ids.hand];
  REQUIRE(s.m->jnt_type[hj] == mjJNT_FREE);
  double* q = s.d->qpos + s.m->jnt_qposadr[hj];
  q[0] = hand[0], q[1] = hand[1], q[2] = hand[2];
  q[3] = std::sqrt(0.5), q[4] = 0, q[5] = std::sqrt(0.5), q[6] = 0;
  s.set_joint_qpos(s.ids.r_close, r_close);
  s.set_joint_qpos(s.ids.l_close, l_close);
  if (obj) s.set_free_joint_pos(s.joint("objjoint"), obj);
  s.forward();
}

double dist(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

//---- reward helpers ----

TEST_CASE("tolerance: inside, long_tail and gaussian at the margin, step when margin is 0") {
  using env::Sigmoid;
  CHECK(env::tolerance(0.3, 0.0, 0.5, 1.0, Sigmoid::long_tail) == 1.0);
  CHECK(env::tolerance(0.0, 0.0, 0.5, 1.0, Sigmoid::gaussian) == 1.0);
  // one margin outside: value 0.1 for both kinds
  CHECK(env::tolerance(1.5, 0.0, 0.5, 1.0, Sigmoid::long_tail) == doctest::Approx(0.1));
  CHECK(env::tolerance(-1.0, 0.0, 0.5, 1.0, Sigmoid::gaussian) == doctest::Approx(0.1));
  // half a margin: 1/(1 + 9/4) and 0.1^(1/4)
  CHECK(env::tolerance(0.7, 0.0, 0.5, 0.4, Sigmoid::long_tail) ==
        doctest::Approx(1.0 / (1.0 + 9.0 * 0.25)));
  CHECK(env::tolerance(0.7, 0.0, 0.5, 0.4, Sigmoid::gaussian) ==
        doctest::Approx(std::pow(0.1, 0.25)));
  CHECK(env::tolerance(0.51, 0.0, 0.5, 0.0, Sigmoid::long_tail) == 0.0);
}

TEST_CASE("hamacher product and rect_prism_tol") {
  CHECK(env::hamacher(0.5, 0.5) == doctest::Approx(0.25 / 0.75));
  CHECK(env::hamacher(1.0, 0.3) == doctest::Approx(0.3));
  CHECK(env::hamacher(0.0, 0.0) == 0.0);
  double zero[3] = {0, 0, 0}, one[3] = {1, 2, 4};
  double in[3] = {0.5, 1.0, 1.0}, out[3] = {0.5, 3.0, 1.0};
  CHECK(env::rect_prism_tol(in, zero, one) == doctest::Approx(0.5 * 0.5 * 0.25));
  CHECK(env::rect_prism_tol(out, zero, one) == 1.0);
  // corners in reverse order along an axis (peg prisms have one.y < zero.y)
  double z2[3] = {0, 1, 0}, o2[3] = {1, -1, 1}, c2[3] = {0.5, 0.5, 0.5};
  CHECK(env::rect_prism_tol(c2, z2, o2) == doctest::Approx(0.5 * 0.25 * 0.5));
}

TEST_CASE("base caging reward matches the spec formula at a hand-placed state") {
  auto e = make_env("push");
  const double* v = seed0_vector(1, 0);
  double obs[39];
  e->reset(v, obs);
  // hand 5 cm above and 1 cm beside the puck, fingers half closed
  double puck[3] = {0.02, 0.65, 0.02};
  double hand[3] = {0.03, 0.66, 0.07};
  place(*e, hand, 0.01, -0.01, puck);
  env::Sim& s = e->sim();
  double act[4] = {0, 0, 0, 0.6};
  double o0[3] = {v[0], v[1], 0.02};
  double r = env::gripper_caging(s, act, puck, o0, {0.015, 0.05, 0.01, 0.005, true, false});
  // by hand: long_tail = 1/(1 + 9 d^2) with d = distance outside the band / margin
  auto lt = [](double x, double lo, double hi, double m) {
    if (x >= lo && x <= hi) return 1.0;
    double d = (x < lo ? lo - x : x - hi) / m;
    return 1.0 / (1.0 + 9.0 * d * d);
  };
  auto H = [](double a, double b) { return a + b - a * b > 0 ? a * b / (a + b - a * b) : 0.0; };
  const double* lp = s.body_pos(s.ids.leftpad);
  const double* rp = s.body_pos(s.ids.rightpad);
  double cl =
      lt(std::fabs(lp[1] - puck[1]), 0.015, 0.05, std::fabs(std::fabs(lp[1] - o0[1]) - 0.05));
  double cr =
      lt(std::fabs(rp[1] - puck[1]), 0.015, 0.05, std::fabs(std::fabs(rp[1] - o0[1]) - 0.05));
  double tcp[3];
  s.tcp_center(tcp);
  double xz = std::hypot(tcp[0] - puck[0], tcp[2] - puck[2]);
  double xz_m = std::hypot(o0[0] - s.init_tcp[0], o0[2] - s.init_tcp[2]) - 0.005;
  double cage = H(H(cl, cr), lt(xz, 0, 0.005, xz_m));
  double grip = cage > 0.97 ? 0.6 : 0.0;
  CHECK(r == doctest::Approx((H(cage, grip) + cage) / 2).epsilon(1e-12));
  CHECK(r > 0);
  CHECK(r < 1);
}

//---- task vectors ----

TEST_CASE("numpy legacy generator: first seed-0 double") {
  env::NumpyLegacyRng g(0);
  CHECK(g.next_double() == 0.5488135039273248);
}

TEST_CASE("MT10(seed=0) vectors equal the spec's CSV") {
  std::string path = kShared + "/spec/mt10_seed0_task_vectors.csv";
  if (!util::file_exists(path)) {
    MESSAGE("skipped: " << path << " is absent");
    return;
  }
  std::vector<double> v = env::mt10_task_vectors(0);
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);  // header
  int rows = 0, mismatches = 0;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string name, cell;
    std::getline(ss, name, ',');
    std::getline(ss, cell, ',');
    int idx = std::stoi(cell);
    int t = env::mt10_index(name);
    REQUIRE(t >= 0);
    for (int k = 0; k < 6; ++k) {
      if (!std::getline(ss, cell, ',') || cell.empty()) continue;
      double want = std::stod(cell);
      if (v[((size_t)t * 50 + idx) * 6 + k] != want) ++mismatches;
    }
    ++rows;
  }
  CHECK(rows == 500);
  CHECK(mismatches == 0);
}

TEST_CASE("each available task's TaskSpec agrees with the MT10 sampling table") {
  for (int t : env::available_tasks()) {
    auto task = env::make_task(t);
    const env::TaskSpec& s = task->spec();
    const env::SamplingSpec& row = env::kMT10Sampling[t];
    CHECK(std::string(s.name) == row.name);
    CHECK(s.vec_dim == row.vec_dim);
    CHECK(s.reject_min_xy == row.reject_min_xy);
    for (int k = 0; k < s.vec_dim; ++k) {
      CHECK(s.vec_low[k] == row.low[k]);
      CHECK(s.vec_high[k] == row.high[k]);
    }
  }
}

TEST_CASE("fresh vectors lie in the float32 bounds and respect the rejection rule") {
  auto task = env::make_task("push");
  util::Rng rng = util::Rng::stream(3, "fresh");
  for (int i = 0; i < 200; ++i) {
    double v[6];
    env::fresh_task_vector(task->spec(), rng, v);
    for (int k = 0; k < 6; ++k) {
      CHECK(v[k] >= (double)task->spec().vec_low[k]);
      CHECK(v[k] <= (double)task->spec().vec_high[k]);
    }
    CHECK(std::hypot(v[0] - v[3], v[1] - v[4]) >= 0.15);
  }
}

//---- base env ----

TEST_CASE("registry: MT10 order and name lookup") {
  CHECK(env::mt10_index("reach") == 0);
  CHECK(env::mt10_index("pick-place-v2") == 2);
  CHECK(env::mt10_index("window-close") == 9);
  CHECK(env::mt10_index("assembly") == -1);
  CHECK_THROWS_AS(env::make_task("nope"), util::Error);
}

TEST_CASE("observation layout at reset and after a step") {
  auto e = make_env("reach");
  const double* v = seed0_vector(0, 0);
  double obs[39];
  e->reset(v, obs);
  const env::Sim& s = e->sim();
  // hand body, open gripper, puck position and (x,y,z,w) quaternion, zeros, stack, goal
  for (int k = 0; k < 3; ++k) CHECK(obs[k] == s.hand_pos()[k]);
  CHECK(obs[3] == doctest::Approx(1.0));
  for (int k = 0; k < 3; ++k) CHECK(obs[4 + k] == doctest::Approx(v[k]).epsilon(1e-3));
  CHECK(obs[7] == doctest::Approx(0).epsilon(1e-6));
  CHECK(obs[10] == doctest::Approx(1).epsilon(1e-6));
  for (int k = 11; k < 18; ++k) CHECK(obs[k] == 0);
  for (int k = 0; k < 18; ++k) CHECK(obs[18 + k] == obs[k]);
  for (int k = 0; k < 3; ++k) CHECK(obs[36 + k] == v[3 + k]);
  // the hand ends near hand_init after the 50-step hold, tcp 4.5 cm below it
  CHECK(std::fabs(obs[1] - 0.6) < 0.005);
  CHECK(std::fabs(obs[2] - 0.2) < 0.01);
  CHECK(s.init_tcp[2] == doctest::Approx(obs[2] - 0.045).epsilon(1e-2));

  // one step: previous-frame half = the frame before
  double before[18];
  std::memcpy(before, obs, sizeof(before));
  double act[4] = {1, 0, 0, 1};
  env::StepInfo info;
  e->step(act, obs, &info);
  for (int k = 0; k < 18; ++k) CHECK(obs[18 + k] == before[k]);
  CHECK(obs[0] > before[0]);  // moved toward +x
}

TEST_CASE("gripper: closing and opening reach the spec's openness values") {
  auto e = make_env("reach");
  double obs[39];
  e->reset(seed0_vector(0, 0), obs);
  double close[4] = {0, 0, 0, 1}, open[4] = {0, 0, 0, -1};
  env::StepInfo info;
  for (int i = 0; i < 25; ++i) e->step(close, obs, &info);
  CHECK(obs[3] == doctest::Approx(0.3).epsilon(0.03));  // fully closed on nothing
  for (int i = 0; i < 25; ++i) e->step(open, obs, &info);
  CHECK(obs[3] == doctest::Approx(1.0));
}

TEST_CASE("hand: rest sag, full-speed lag and settling as spec section 3 measures them") {
  auto e = make_env("reach");
  double obs[39];
  e->reset(seed0_vector(0, 0), obs);
  const double* mp = e->sim().d->mocap_pos + 3 * e->sim().ids.mocap;
  // at rest after the reset hold the hand sags 0.4-0.6 cm below the mocap (the arm's weight)
  double sag = mp[2] - obs[2];
  CHECK(sag > 0.0035);
  CHECK(sag < 0.006);
  // after 15 steps at full speed along +x the hand lags by about 3.4 cm
  double fast[4] = {1, 0, 0, -1}, idle[4] = {0, 0, 0, -1};
  env::StepInfo info;
  for (int i = 0; i < 15; ++i) e->step(fast, obs, &info);
  double lag = mp[0] - obs[0];
  CHECK(lag > 0.029);
  CHECK(lag < 0.040);
  // 30 idle steps later it is within 1 mm of the mocap in x and y
  for (int i = 0; i < 30; ++i) e->step(idle, obs, &info);
  CHECK(std::fabs(mp[0] - obs[0]) < 0.001);
  CHECK(std::fabs(mp[1] - obs[1]) < 0.001);
}

TEST_CASE("hand: the arm's reach stops it short of a mocap at the far edge of the workspace") {
  auto e = make_env("reach");
  double obs[39];
  e->reset(seed0_vector(0, 0), obs);
  const double* mp = e->sim().d->mocap_pos + 3 * e->sim().ids.mocap;
  // full speed toward +y: the mocap reaches the workspace edge y = 1 at step 40
  double out[4] = {0, 1, 0, -1}, idle[4] = {0, 0, 0, -1};
  env::StepInfo info;
  double y20 = 0;
  for (int i = 0; i < 40; ++i) {
    e->step(out, obs, &info);
    if (i == 19) y20 = obs[1];
  }
  CHECK(mp[1] == 1.0);
  // nearing the edge it slows: at mocap y = 0.8 (step 20) it lags more than the 3.2 cm of open
  // space (genuine arm: 5.7 cm)
  CHECK(0.8 - y20 > 0.04);
  CHECK(0.8 - y20 < 0.08);
  // at the edge it stays 6-9 cm short after 60 idle steps (genuine arm: 8.8 cm after 60)
  for (int i = 0; i < 60; ++i) e->step(idle, obs, &info);
  CHECK(mp[1] - obs[1] > 0.06);
  CHECK(mp[1] - obs[1] < 0.09);
}

TEST_CASE("mocap moves by clipped action x 0.01 and stays inside the workspace") {
  auto e = make_env("reach");
  double obs[39];
  e->reset(seed0_vector(0, 0), obs);
  const double* mp = e->sim().d->mocap_pos + 3 * e->sim().ids.mocap;
  double start[3] = {mp[0], mp[1], mp[2]};
  double act[4] = {5, -0.5, 0, 0};
  env::StepInfo info;
  e->step(act, obs, &info);
  CHECK(mp[0] == doctest::Approx(start[0] + 0.01));
  CHECK(mp[1] == doctest::Approx(start[1] - 0.005));
  double down[4] = {0, 0, -1, 0};
  for (int i = 0; i < 40; ++i) e->step(down, obs, &info);
  CHECK(mp[2] == 0.05);
}

//---- rewards and success at hand-computed states ----

TEST_CASE("reach: reward and success at placed tcp positions") {
  auto e = make_env("reach");
  const double* v = seed0_vector(0, 0);
  double obs[39];
  e->reset(v, obs);
  const double* g = e->task().target();
  double act[4] = {0, 0, 0, 0};
  for (double off : {0.0, 0.04, 0.06, 0.2}) {
    // the open tcp is 4.5 cm below the hand
    double hand[3] = {g[0] + off, g[1], g[2] + 0.045};
    place(*e, hand, 0, 0, nullptr);
    e->observe(obs);
    env::StepInfo info = e->task().evaluate(e->sim(), act, obs);
    double tcp[3];
    e->sim().tcp_center(tcp);
    double d = dist(tcp, g);
    double m = dist(e->sim().hand_init, g);
    double x = d <= 0.05 ? 0.0 : (d - 0.05) / m;
    CHECK(info.reward == doctest::Approx(10.0 / (1.0 + 9.0 * x * x)).epsilon(1e-12));
    CHECK(info.success == (d <= 0.05));
    CHECK(info.obj_to_target == doctest::Approx(d));
  }
}

TEST_CASE("push: success within 5 cm, reward 10 there, 2 x caging far from the puck") {
  auto e = make_env("push");
  const double* v = seed0_vector(1, 3);
  double obs[39];
  e->reset(v, obs);
  const double* g = e->task().target();
  double act[4] = {0, 0, 0, 0};
  double hand_far[3] = {-0.2, 0.5, 0.3};
  // puck 4.5 cm from the goal: success, R = 10
  double p1[3] = {g[0] + 0.045, g[1], g[2]};
  place(*e, hand_far, 0, 0, p1);
  e->observe(obs);
  env::StepInfo i1 = e->task().evaluate(e->sim(), act, obs);
  CHECK(i1.success);
  CHECK(i1.reward == 10.0);
  // puck 6 cm from the goal, hand far: no success, R = 2 og
  double p2[3] = {g[0] + 0.06, g[1], g[2]};
  place(*e, hand_far, 0, 0, p2);
  e->observe(obs);
  env::StepInfo i2 = e->task().evaluate(e->sim(), act, obs);
  CHECK_FALSE(i2.success);
  const double* o0 = e->task().episode_state().data;
  double og =
      env::gripper_caging(e->sim(), act, obs + 4, o0, {0.015, 0.05, 0.01, 0.005, true, false});
  CHECK(i2.reward == doctest::Approx(2 * og).epsilon(1e-12));
  CHECK(i2.grasp_reward == doctest::Approx(og));
  // in_place by hand: long_tail with margin |o0 - g|
  double x = (0.06 - 0.05) / dist(o0, g);
  CHECK(i2.in_place_reward == doctest::Approx(1.0 / (1.0 + 9.0 * x * x)).epsilon(1e-6));
}

TEST_CASE("pick-place erratum: the caging margins use the current pads, not the reset's") {
  auto e = make_env("pick-place");
  const double* v = seed0_vector(2, 5);
  double obs[39];
  e->reset(v, obs);
  env::Sim& s = e->sim();
  // the pads of the reset (what the reward used before the erratum)
  double l0[3], r0[3];
  std::memcpy(l0, s.body_pos(s.ids.leftpad), sizeof(l0));
  std::memcpy(r0, s.body_pos(s.ids.rightpad), sizeof(r0));
  // the hand moved 3 cm to +y and 4 cm above the puck, fingers partly closed: pads elsewhere
  const double o0[3] = {v[0], v[1], v[2]};
  double hand[3] = {v[0], v[1] + 0.03, 0.06};
  place(*e, hand, 0.01, -0.01, o0);
  e->observe(obs);
  const double* lp = s.body_pos(s.ids.leftpad);
  const double* rp = s.body_pos(s.ids.rightpad);
  REQUIRE(std::fabs(lp[1] - l0[1]) > 0.02);
  const double act[4] = {0, 0, 0, 0.7};
  env::StepInfo info = e->task().evaluate(s, act, obs);
  // MT10 spec §2.3 steps 1-8 by hand, with pads (L0, R0) given
  auto lt = [](double x, double lo, double hi, double m) {
    if (x >= lo && x <= hi) return 1.0;
    if (m <= 0) return 0.0;
    double d = (x < lo ? lo - x : x - hi) / m;
    return 1.0 / (1.0 + 9.0 * d * d);
  };
  auto H = [](double a, double b) { return a + b - a * b > 0 ? a * b / (a + b - a * b) : 0.0; };
  const double* p = obs + 4;
  const double* g = e->task().target();
  double tcp[3];
  s.tcp_center(tcp);
  auto grasp = [&](const double* L0, const double* R0) {
    double ml = std::fabs(std::fabs(p[1] - L0[1]) - 0.05);
    double mr = std::fabs(std::fabs(p[1] - R0[1]) - 0.05);
    double y_cage = H(lt(lp[1] - p[1], 0.015, 0.05, ml), lt(p[1] - rp[1], 0.015, 0.05, mr));
    double xz_m = std::hypot(o0[0] - s.init_tcp[0], o0[2] - s.init_tcp[2]) - 0.005;
    double xz = lt(std::hypot(tcp[0] - p[0], tcp[2] - p[2]), 0, 0.005, xz_m);
    double cage = H(y_cage, xz);
    double grip = cage > 0.97 ? 0.7 : 0.0;
    return (H(cage, grip) + cage) / 2;
  };
  const double og_now = grasp(lp, rp), og_reset = grasp(l0, r0);
  const double in_place = lt(dist(p, g), 0, 0.05, dist(o0, g));
  CHECK(info.grasp_reward == doctest::Approx(og_now).epsilon(1e-12));
  CHECK(info.reward == doctest::Approx(H(og_now, in_place)).epsilon(1e-12));
  // the old reading (pads of the reset) gives another value at this state
  CHECK(std::fabs(og_now - og_reset) > 1e-3);
  CHECK(std::fabs(info.reward - H(og_reset, in_place)) > 1e-4);
}

TEST_CASE("pick-place: success at 7 cm, reward saturates at 5 cm") {
  auto e = make_env("pick-place");
  const double* v = seed0_vector(2, 5);
  double obs[39];
  e->reset(v, obs);
  const double* g = e->task().target();
  double act[4] = {0, 0, 0, 0};
  double hand_far[3] = {0.3, 0.45, 0.4};
  // puck held in the air 6 cm from the goal (no gravity effect: mj_forward only)
  double p[3] = {g[0], g[1] - 0.06, g[2]};
  place(*e, hand_far, 0, 0, p);
  e->observe(obs);
  env::StepInfo info = e->task().evaluate(e->sim(), act, obs);
  CHECK(info.success);
  CHECK(info.reward < 10.0);
  const double* o0 = e->task().episode_state().data;
  double x = (0.06 - 0.05) / dist(o0, g);
  double in_place = 1.0 / (1.0 + 9.0 * x * x);
  CHECK(info.in_place_reward == doctest::Approx(in_place).epsilon(1e-6));
  // far from the puck the pick-place caging is small but the product is H(og, in_place)
  CHECK(info.reward == doctest::Approx(env::hamacher(info.grasp_reward, in_place)).epsilon(1e-9));
  double p2[3] = {g[0], g[1] - 0.075, g[2]};
  place(*e, hand_far, 0, 0, p2);
  e->observe(obs);
  CHECK_FALSE(e->task().evaluate(e->sim(), act, obs).success);
  double p3[3] = {g[0], g[1] - 0.04, g[2]};
  place(*e, hand_far, 0, 0, p3);
  e->observe(obs);
  CHECK(e->task().evaluate(e->sim(), act, obs).reward == 10.0);
}

//---- bad input ----

TEST_CASE("model files: missing, malformed, and missing a required name give one-line errors") {
  auto one_line_error = [](auto&& fn, const std::string& must_contain) {
    try {
      fn();
      FAIL("no error thrown");
    } catch (const util::Error& e) {
      std::string msg = e.what();
      CHECK(msg.find('\n') == std::string::npos);
      CHECK(msg.find(must_contain) != std::string::npos);
    }
  };
  one_line_error([] { mj_deleteModel(env::load_model("/nonexistent/scene.xml")); },
                 "/nonexistent/scene.xml");
  const std::string dir = test_util::scratch_dir("paco_test_env", "errors");
  std::string bad = dir + "/malformed.xml";
  { std::ofstream(bad) << "<mujoco><worldbody><body name='a'><geom size='1'/></body>\n"; }
  one_line_error([&] { mj_deleteModel(env::load_model(bad)); }, bad);
  std::string noname = dir + "/nogripper.xml";
  {
    std::ofstream(noname) << "<mujoco><worldbody><body name='hand'><freejoint/>"
                             "<geom size='0.1'/></body></worldbody></mujoco>\n";
  }
  one_line_error(
      [&] { env::SawyerEnv e(env::make_task("reach"), env::load_model(noname), noname); },
      "leftpad");
  std::remove(bad.c_str());
  std::remove(noname.c_str());
  env::VecEnvConfig cfg;
  cfg.assets = "/nonexistent_assets";
  one_line_error([&] { env::VecEnv v(cfg); }, "/nonexistent_assets");
  cfg.assets = "";
  cfg.max_steps = 0;
  one_line_error([&] { env::VecEnv v(cfg); }, "max steps");
}

//---- VecEnv ----

namespace {

// run a VecEnv with random actions from its own stream; return all obs+reward as one vector
std::vector<float> rollout(uint64_t seed, int threads, int steps, env::Variation var) {
  env::VecEnvConfig cfg;
  cfg.seed = seed;
  cfg.threads = threads;
  cfg.max_steps = 40;
  cfg.variation = var;
  env::VecEnv venv(cfg);
  util::Rng r = util::Rng::stream(99, "actions");
  std::vector<float> act((size_t)venv.size() * 4), out;
  for (int s = 0; s < steps; ++s) {
    for (auto& a : act) a = (float)r.uniform(-1, 1);
    venv.step(act.data());
    out.insert(out.end(), venv.obs(), venv.obs() + venv.size() * 39);
    out.insert(out.end(), venv.reward(), venv.reward() + venv.size());
  }
  return out;
}

}  // namespace

TEST_CASE("VecEnv determinism: same seed identical, other seed differs, 1 vs 2 threads identical") {
  auto a = rollout(5, 1, 100, env::Variation::mt10_rand);
  auto b = rollout(5, 1, 100, env::Variation::mt10_rand);
  auto c = rollout(6, 1, 100, env::Variation::mt10_rand);
  auto d = rollout(5, 2, 100, env::Variation::mt10_rand);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(a.data(), d.data(), a.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(a.data(), c.data(), a.size() * sizeof(float)) != 0);
  auto f1 = rollout(5, 1, 50, env::Variation::fresh);
  auto f2 = rollout(5, 2, 50, env::Variation::fresh);
  CHECK(std::memcmp(f1.data(), f2.data(), f1.size() * sizeof(float)) == 0);
}

TEST_CASE(
    "VecEnv schedules: MT50's 50 instances give the same bits at 1 and 2 threads, both splits") {
  const env::Benchmark mt50 = env::Benchmark::parse("mt50");
  if (!mt50.unavailable().empty()) {
    MESSAGE("skipped: not every MT50 task is in this build");
    return;
  }
  // 40 steps with a 15-step limit: two auto-resets per instance inside the compared stretch
  auto run = [&](int threads, env::Schedule schedule, std::vector<double>* cost) {
    env::VecEnvConfig cfg;
    cfg.benchmark = mt50;
    cfg.seed = 3;
    cfg.threads = threads;
    cfg.max_steps = 15;
    env::VecEnv venv(cfg);
    venv.set_schedule(schedule);
    const int n = venv.size();
    util::Rng r = util::Rng::stream(7, "actions");
    std::vector<float> act((size_t)n * 4), out;
    for (int s = 0; s < 40; ++s) {
      for (auto& a : act) a = (float)r.uniform(-1, 1);
      venv.step(act.data());
      out.insert(out.end(), venv.obs(), venv.obs() + n * 39);
      out.insert(out.end(), venv.next_obs(), venv.next_obs() + n * 39);
      out.insert(out.end(), venv.reward(), venv.reward() + n);
      for (int i = 0; i < n; ++i) out.push_back(venv.success()[i] + 2.f * venv.truncated()[i]);
    }
    if (cost) cost->assign(venv.step_cost(), venv.step_cost() + n);
    // the summed step seconds restart at clear_step_seconds()
    CHECK(venv.step_seconds()[0] > 0.0);
    venv.clear_step_seconds();
    CHECK(venv.step_seconds()[n - 1] == 0.0);
    return out;
  };
  std::vector<double> cost;
  const auto one = run(1, env::Schedule::balanced, nullptr);
  const auto balanced = run(2, env::Schedule::balanced, &cost);
  const auto round_robin = run(2, env::Schedule::round_robin, nullptr);
  REQUIRE(one.size() == (size_t)40 * 50 * (2 * 39 + 2));
  CHECK(std::memcmp(one.data(), balanced.data(), one.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(one.data(), round_robin.data(), one.size() * sizeof(float)) == 0);
  // every instance has a measured cost to be ordered by
  CHECK(std::all_of(cost.begin(), cost.end(), [](double c) { return c > 0.0; }));
}

TEST_CASE("VecEnv: time limit, auto-reset, episode bookkeeping, variation modes") {
  env::VecEnvConfig cfg;
  cfg.max_steps = 10;
  cfg.variation = env::Variation::mt10_fixed;
  env::VecEnv venv(cfg);
  int n = venv.size();
  std::vector<float> act((size_t)n * 4, 0.f);
  std::vector<double> first_vec(venv.task_vector(0), venv.task_vector(0) + 6);
  for (int s = 1; s <= 10; ++s) {
    venv.step(act.data());
    for (int i = 0; i < n; ++i) {
      CHECK(venv.terminated()[i] == 0);
      CHECK(venv.truncated()[i] == (s == 10));
      CHECK(venv.episode_length()[i] == s);
      CHECK(venv.task_index()[i] == env::available_tasks()[i]);
    }
  }
  // after the limit: obs is a fresh first observation (stack = frame), next_obs is the last one
  for (int k = 0; k < 18; ++k) CHECK(venv.obs()[18 + k] == venv.obs()[k]);
  CHECK(std::memcmp(venv.obs(), venv.next_obs(), 39 * sizeof(float)) != 0);
  // mt10_fixed keeps the vector
  CHECK(std::equal(first_vec.begin(), first_vec.end(), venv.task_vector(0)));
  venv.step(act.data());
  CHECK(venv.episode_length()[0] == 1);
  CHECK(venv.stats(0).episodes == 1);
}

TEST_CASE("VecEnv: NaN/inf actions are sanitised and counted; output stays finite") {
  env::VecEnvConfig cfg;
  env::VecEnv venv(cfg);
  int n = venv.size();
  std::vector<float> act((size_t)n * 4, 0.3f);
  act[0] = NAN;
  act[4 * (n - 1) + 3] = INFINITY;
  for (int s = 0; s < 5; ++s) venv.step(act.data());
  CHECK(venv.stats(0).nan_action_steps == 5);
  CHECK(venv.stats(n - 1).nan_action_steps == 5);
  if (n > 2) CHECK(venv.stats(1).nan_action_steps == 0);
  for (int k = 0; k < n * 39; ++k) CHECK(std::isfinite(venv.obs()[k]));
  for (int i = 0; i < n; ++i) CHECK(venv.stats(i).divergences == 0);
}

TEST_CASE("VecEnv: a diverging instance is reset and counted, no NaN leaves step()") {
  env::VecEnvConfig cfg;
  env::VecEnv venv(cfg);
  int n = venv.size();
  std::vector<float> act((size_t)n * 4, 0.f);
  venv.step(act.data());
  // corrupt instance 0's state
  env::Sim& s = venv.instance(0).sim();
  s.d->qvel[0] = NAN;
  venv.step(act.data());
  CHECK(venv.stats(0).divergences == 1);
  CHECK(venv.truncated()[0] == 1);
  CHECK(venv.reward()[0] == 0.f);
  for (int k = 0; k < n * 39; ++k) {
    CHECK(std::isfinite(venv.obs()[k]));
    CHECK(std::isfinite(venv.next_obs()[k]));
  }
  venv.step(act.data());
  CHECK(venv.episode_length()[0] == 1);
  CHECK(venv.stats(0).divergences == 1);
}

TEST_CASE("VecEnv save_state/load_state gives a bit-identical continuation") {
  env::VecEnvConfig cfg;
  cfg.seed = 11;
  cfg.max_steps = 30;
  env::VecEnv a(cfg), b(cfg);
  int n = a.size();
  util::Rng r = util::Rng::stream(4, "actions");
  std::vector<float> act((size_t)n * 4);
  for (int s = 0; s < 45; ++s) {
    for (auto& x : act) x = (float)r.uniform(-1, 1);
    a.step(act.data());
  }
  // b: fresh env, restored from a; both continue with the same actions (across a reset)
  util::ByteWriter saved;
  a.save_state(saved);
  const std::vector<uint8_t>& state = saved.bytes();
  util::ByteReader in(state.data(), state.size(), "env state");
  b.load_state(in);
  in.expect_done();
  CHECK(std::memcmp(a.obs(), b.obs(), (size_t)n * 39 * sizeof(float)) == 0);
  for (int s = 0; s < 40; ++s) {
    for (auto& x : act) x = (float)r.uniform(-1, 1);
    a.step(act.data());
    b.step(act.data());
    REQUIRE(std::memcmp(a.obs(), b.obs(), (size_t)n * 39 * sizeof(float)) == 0);
    REQUIRE(std::memcmp(a.reward(), b.reward(), (size_t)n * sizeof(float)) == 0);
    REQUIRE(std::memcmp(a.episode_return(), b.episode_return(), (size_t)n * sizeof(double)) == 0);
  }
  // a truncated or foreign state is rejected with an error
  util::ByteReader half(state.data(), state.size() / 2, "env state");
  CHECK_THROWS_AS(b.load_state(half), util::Error);
  env::VecEnvConfig two = cfg;
  two.tasks = {"reach", "push"};
  env::VecEnv other(two);
  util::ByteReader foreign(state.data(), state.size(), "env state");
  CHECK_THROWS_AS(other.load_state(foreign), util::Error);
}

//---- scripted experts ----

TEST_CASE("scripted experts succeed on our scenes (>= 0.8 over 10 episodes per task)") {
  env::VecEnvConfig cfg;
  cfg.seed = 3;
  cfg.max_steps = 150;
  env::VecEnv venv(cfg);
  int n = venv.size();
  std::vector<float> act((size_t)n * 4);
  std::vector<int> succ(n, 0), eps(n, 0);
  while (eps[0] < 10) {
    for (int i = 0; i < n; ++i) {
      double a[4];
      venv.instance(i).task().expert(venv.obs_double(i), a);
      for (int k = 0; k < 4; ++k) act[(size_t)i * 4 + k] = (float)a[k];
    }
    venv.step(act.data());
    for (int i = 0; i < n; ++i)
      if (venv.episode_done()[i]) ++eps[i], succ[i] += venv.episode_success()[i];
  }
  for (int i = 0; i < n; ++i) {
    INFO(env::kMT10Names[venv.task_index()[i]]);
    CHECK(succ[i] >= 8);
  }
}

//---- genuine scenes ----

TEST_CASE("genuine Meta-World V2 scenes load and run with the same task code") {
  if (!util::file_exists(kAssets + "/sawyer_xyz/sawyer_reach_v2.xml")) {
    MESSAGE("skipped: " << kAssets << " is absent");
    return;
  }
  for (int t : env::available_tasks()) {
    auto e = make_env(env::kMT10Names[t], kAssets);
    double obs[39];
    e->reset(seed0_vector(t, 0), obs);
    // spec §1.5 (measured on the original): hand (0.0062, 0.6003, 0.1944) after the hold
    CHECK(obs[0] == doctest::Approx(0.0062).epsilon(0.3));
    CHECK(obs[2] == doctest::Approx(0.1944).epsilon(0.01));
    CHECK(e->sim().init_tcp[2] == doctest::Approx(0.1494).epsilon(0.01));
    double act[4] = {0.5, 0.5, 0, 1};
    env::StepInfo info;
    for (int s = 0; s < 20; ++s) e->step(act, obs, &info);
    for (int k = 0; k < 39; ++k) CHECK(std::isfinite(obs[k]));
    CHECK(obs[3] == doctest::Approx(0.297).epsilon(0.05));
  }
}

TEST_CASE("cached hand hold: resets equal the full mj_resetData + 50-step hold, bit for bit") {
  for (const char* name : {"reach", "push", "pick-place"}) {
    auto cached = make_env(name), full = make_env(name);
    full->set_cache_hold(false);
    int t = env::mt10_index(name);
    std::vector<double> vecs = env::mt10_task_vectors(0);
    double oc[39], of[39], act[4] = {0.7, -0.4, -0.9, 0.5};
    env::StepInfo ic, inf;
    for (int ep = 0; ep < 3; ++ep) {
      const double* v = &vecs[((size_t)t * 50 + ep) * 6];
      cached->reset(v, oc);
      full->reset(v, of);
      CHECK(std::memcmp(oc, of, sizeof(oc)) == 0);
      for (int s = 0; s < 30; ++s) {
        cached->step(act, oc, &ic);
        full->step(act, of, &inf);
      }
      CHECK(std::memcmp(oc, of, sizeof(oc)) == 0);
      CHECK(ic.reward == inf.reward);
      const mjModel* m = cached->sim().m;
      CHECK(std::memcmp(cached->sim().d->qpos, full->sim().d->qpos, sizeof(double) * m->nq) == 0);
    }
  }
}

TEST_CASE("VecEnv: any mix of tasks with copies; copies draw their own vectors") {
  env::VecEnvConfig cfg;
  cfg.tasks = {"push", "reach", "push", "push"};
  cfg.variation = env::Variation::fresh;
  env::VecEnv venv(cfg);
  REQUIRE(venv.size() == 4);
  CHECK(venv.task_index()[0] == 1);
  CHECK(venv.task_index()[1] == 0);
  CHECK(venv.task_index()[3] == 1);
  CHECK(std::memcmp(venv.task_vector(0), venv.task_vector(2), 6 * sizeof(double)) != 0);
  CHECK(std::memcmp(venv.task_vector(2), venv.task_vector(3), 6 * sizeof(double)) != 0);
  cfg.tasks = {"reach", "not-a-task"};
  CHECK_THROWS_AS(env::VecEnv bad(cfg), util::Error);
}

TEST_CASE(
    "VecEnv scene hash: equal for the same scenes, different for other tasks or scene files") {
  env::VecEnvConfig cfg;
  cfg.seed = 3;
  env::VecEnv a(cfg), b(cfg);
  CHECK(a.scene_hash() != 0);
  CHECK(a.scene_hash() == b.scene_hash());
  // stepping and resets edit the model (body positions): the hash is of the scene as loaded
  std::vector<float> act((size_t)a.size() * 4, 0.5f);
  for (int s = 0; s < 3; ++s) a.step(act.data());
  CHECK(a.scene_hash() == b.scene_hash());
  // another task mix is another scene list
  env::VecEnvConfig other = cfg;
  other.tasks = {"reach", "push"};
  env::VecEnv c(other);
  CHECK(c.scene_hash() != a.scene_hash());
  // the genuine scene files of the same tasks
  std::string genuine = std::string(PACO_SOURCE_DIR) + "/../shared/metaworld_v2_assets";
  if (std::ifstream(genuine + "/sawyer_xyz/sawyer_reach_v2.xml").good()) {
    env::VecEnvConfig g = cfg;
    g.assets = genuine;
    env::VecEnv d(g);
    CHECK(d.scene_hash() != a.scene_hash());
  }
}
