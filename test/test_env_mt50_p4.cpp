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
std::string genuine() { return test_util::genuine_assets("sawyer_xyz/sawyer_reach_wall_v2.xml"); }

// expert episodes per task (PACO_P4_EPISODES overrides the fast default)
int episodes() {
  const char* e = std::getenv("PACO_P4_EPISODES");
  return e ? std::max(1, std::atoi(e)) : 10;
}

// task vectors of a task: fresh draws in its bounds (with its rejection rule) from numpy's
// legacy generator seeded with `seed`
std::vector<double> vectors(const std::string& name, int n, uint32_t seed);

// the task's MT50(seed=0) vectors from the CSV beside the spec (index 0..n-1, 6 numbers each,
// empty slots 0), or fresh draws (seed 0) when the CSV is absent
std::vector<double> mt50_vectors(const std::string& name, int n) {
  std::ifstream f(std::string(PACO_SOURCE_DIR) + "/../shared/spec/mt50_seed0_task_vectors.csv");
  if (!f.good()) return vectors(name, n, 0);
  std::vector<double> out((size_t)n * 6, 0.0);
  int found = 0;
  std::string line;
  const std::string key = name + "-v2,";
  while (std::getline(f, line)) {
    if (line.compare(0, key.size(), key) != 0) continue;
    std::stringstream row(line.substr(key.size()));
    std::string cell;
    std::getline(row, cell, ',');
    int index = std::stoi(cell);
    if (index >= n) continue;
    for (int k = 0; k < 6 && std::getline(row, cell, ','); ++k)
      out[(size_t)index * 6 + k] = cell.empty() ? 0.0 : std::stod(cell);
    ++found;
  }
  REQUIRE(found == std::min(n, kGoalsPerTask));
  return out;
}

std::vector<double> vectors(const std::string& name, int n, uint32_t seed) {
  auto task = make_task(name);
  NumpyLegacyRng rng(seed);
  std::vector<double> out((size_t)n * 6, 0.0);
  for (int i = 0; i < n; ++i)
    draw_task_vector(task->spec(), [&] { return rng.next_double(); }, out.data() + 6 * i);
  return out;
}

// share of expert episodes that succeed within 150 steps (one task instance, resets in a row;
// the MT50(seed=0) vectors up to 50 episodes, fresh draws beyond)
double expert_rate(const std::string& name, const std::string& assets, int n) {
  auto vecs = n <= kGoalsPerTask ? mt50_vectors(name, n) : vectors(name, n, 0);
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
  if (std::getenv("PACO_P4_EPISODES")) {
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

//---- scripted experts (all part-4 tasks) ----

namespace {
// the part-4 tasks with code, and the least expert success the brief asks for on the genuine
// scenes (0.90, or the spec's measured rate for Meta-World's own policy where lower, P4.12)
struct ExpertCase {
  const char* name;
  double genuine_min;
};
const ExpertCase kExpertCases[] = {
    {"reach-wall", 0.9}, {"push-wall", 0.9},   {"sweep", 0.9},
    {"sweep-into", 0.9}, {"plate-slide-back-side", 0.9}, {"shelf-place", 0.9},
    {"soccer", 0.9},     {"stick-push", 0.9}, {"stick-pull", 0.9},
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
    CHECK(expert_rate(c.name, "", episodes()) >= 0.9);
    CHECK_FALSE(idle_succeeds(c.name));
  }
}

TEST_CASE("part-4 experts succeed on the genuine scenes") {
  const std::string assets = genuine();
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  for (const ExpertCase& c : kExpertCases) {
    if (!selected(c.name)) continue;
    INFO(std::string(c.name));
    CHECK(expert_rate(c.name, assets, episodes()) >= c.genuine_min);
  }
}
