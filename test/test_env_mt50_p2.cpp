// Tests of the MT50 part-2 tasks (MT50 spec P2.1-P2.10): scene facts, the observed points, reset
// placement from a task vector, success thresholds, V2 reward values at hand-set states (the
// formulas written out again here from the spec, independently of reward_utils), and the scripted
// experts on our scenes and on the genuine Meta-World scenes (skipped when those are absent).
// PACO_P2_EPISODES=N runs N expert episodes per task instead of 10 (the report's 50-episode
// numbers) and prints the rates.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "env/registry.h"
#include "env/reward_utils.h"
#include "env/sawyer.h"
#include "env/task_vectors.h"
#include "genuine_assets.h"

using namespace env;

namespace {

// one instance of a task on our scene (assets empty) or the genuine one
std::unique_ptr<SawyerEnv> make_env(const std::string& name, const std::string& assets = "") {
  auto task = make_task(name);
  std::string path = scene_path(*task, assets);
  return std::make_unique<SawyerEnv>(std::move(task), load_model(path), path);
}

// the spec's tolerance and Hamacher product, written out again for the checks
double tol_long_tail(double x, double lo, double hi, double m) {
  if (x >= lo && x <= hi) return 1.0;
  if (m <= 0) return 0.0;
  double d = (x < lo ? lo - x : x - hi) / m;
  return 1.0 / (1.0 + 9.0 * d * d);
}
double tol_gaussian(double x, double lo, double hi, double m) {
  if (x >= lo && x <= hi) return 1.0;
  if (m <= 0) return 0.0;
  double d = (x < lo ? lo - x : x - hi) / m;
  return std::pow(0.1, d * d);
}
double ham(double a, double b) {
  double den = a + b - a * b;
  return den > 0 ? a * b / den : 0.0;
}
double dist(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// our free-floating hand to `pos` (orientation kept), zero velocity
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

// the genuine scenes' folder, or "" (then the genuine checks skip)
std::string genuine() { return test_util::genuine_assets("sawyer_xyz/sawyer_dial.xml"); }

// expert episodes per task (PACO_P2_EPISODES overrides the fast default)
int episodes() {
  const char* e = std::getenv("PACO_P2_EPISODES");
  return e ? std::max(1, std::atoi(e)) : 10;
}

// task vectors of a task: fresh draws in its bounds (with its rejection rule) from numpy's
// legacy generator seeded with `seed`
std::vector<double> vectors(const std::string& name, int n, uint32_t seed) {
  auto task = make_task(name);
  NumpyLegacyRng rng(seed);
  std::vector<double> out((size_t)n * 6, 0.0);
  for (int i = 0; i < n; ++i)
    draw_task_vector(task->spec(), [&] { return rng.next_double(); }, out.data() + 6 * i);
  return out;
}

// share of expert episodes that succeed within 150 steps (one task instance, resets in a row)
double expert_rate(const std::string& name, const std::string& assets, int n) {
  auto vecs = vectors(name, n, 0);
  auto e = make_env(name, assets);
  int wins = 0;
  for (int ep = 0; ep < n; ++ep) {
    double obs[39], act[4];
    e->reset(vecs.data() + 6 * ep, obs);
    bool ok = false;
    for (int t = 0; t < 150 && !ok; ++t) {
      e->task().expert(obs, act);
      StepInfo info;
      e->step(act, obs, &info);
      ok = info.success;
    }
    wins += ok;
  }
  double rate = wins / (double)n;
  if (std::getenv("PACO_P2_EPISODES")) {
    const std::string label = name + (assets.empty() ? " ours: " : " genuine: ");
    MESSAGE(label << wins << "/" << n);
  }
  return rate;
}

// an idle policy (no motion, gripper open) never succeeds in 150 steps
bool idle_succeeds(const std::string& name) {
  auto vecs = vectors(name, 1, 1);
  auto e = make_env(name);
  double obs[39], act[4] = {0, 0, 0, -1};
  e->reset(vecs.data(), obs);
  for (int t = 0; t < 150; ++t) {
    StepInfo info;
    e->step(act, obs, &info);
    if (info.success) return true;
  }
  return false;
}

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

//---- scripted experts (all part-2 tasks) ----

namespace {
// the part-2 tasks with code, and the least expert success the brief asks for on the genuine
// scenes (0.90, or the spec's measured rate for Meta-World's own policy where lower)
struct ExpertCase {
  const char* name;
  double genuine_min;
};
const ExpertCase kExpertCases[] = {
    {"dial-turn", 0.9},  {"door-close", 0.9},   {"door-lock", 0.9},
    {"door-unlock", 0.9}, {"hand-insert", 0.9},  {"faucet-open", 0.9},
    {"faucet-close", 0.9}, {"hammer", 0.9},      {"handle-press-side", 0.9},
};
}  // namespace

TEST_CASE("part-2 experts succeed on our scenes; idle policies do not") {
  for (const ExpertCase& c : kExpertCases) {
    INFO(std::string(c.name));
    CHECK(expert_rate(c.name, "", episodes()) >= 0.9);
    CHECK_FALSE(idle_succeeds(c.name));
  }
}

TEST_CASE("part-2 experts succeed on the genuine scenes") {
  const std::string assets = genuine();
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  for (const ExpertCase& c : kExpertCases) {
    INFO(std::string(c.name));
    CHECK(expert_rate(c.name, assets, episodes()) >= c.genuine_min);
  }
}
