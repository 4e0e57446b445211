// Helpers of the four MT50 task suites (test_env_mt50_p1..p4): one task instance on our scene or
// the genuine one, the spec's tolerance and Hamacher product written out again (independently of
// reward_utils), hand placement, the MT50(seed=0) task vectors of the CSV beside the spec (fresh
// draws without it), and the scripted expert's success rate.
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "env/registry.h"
#include "env/sawyer.h"
#include "env/task_vectors.h"
#include "genuine_assets.h"

namespace mt50_test {

// one instance of a task on our scene (assets empty) or the genuine one
inline std::unique_ptr<env::SawyerEnv> make_env(const std::string& name,
                                                const std::string& assets = "") {
  auto task = env::make_task(name);
  std::string path = env::scene_path(*task, assets);
  return std::make_unique<env::SawyerEnv>(std::move(task), env::load_model(path), path);
}

//---- the spec's tolerance and Hamacher product, written out again for the checks ----

inline double tol_long_tail(double x, double lo, double hi, double m) {
  if (x >= lo && x <= hi) return 1.0;
  if (m <= 0) return 0.0;
  double d = (x < lo ? lo - x : x - hi) / m;
  return 1.0 / (1.0 + 9.0 * d * d);
}
inline double tol_gaussian(double x, double lo, double hi, double m) {
  if (x >= lo && x <= hi) return 1.0;
  if (m <= 0) return 0.0;
  double d = (x < lo ? lo - x : x - hi) / m;
  return std::pow(0.1, d * d);
}
inline double ham(double a, double b) {
  double den = a + b - a * b;
  return den > 0 ? a * b / den : 0.0;
}
inline double dist(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

//---- hand-set states ----

// our free-floating hand to `pos` (orientation kept), zero velocity
inline void place_hand(env::SawyerEnv& e, const double pos[3]) {
  env::Sim& s = e.sim();
  s.set_free_joint_pos(s.joint("hand_free"), pos);
  s.forward();
}

// observation and task evaluation of the current (hand-set) state
inline env::StepInfo eval_now(env::SawyerEnv& e, const double act[4], double obs[39]) {
  e.sim().forward();
  e.observe(obs);
  return e.task().evaluate(e.sim(), act, obs);
}

//---- task vectors ----

// n task vectors of a task: fresh draws in its bounds (with its rejection rule) from numpy's
// legacy generator seeded with `seed`; (n, 6), unused slots 0
inline std::vector<double> vectors(const std::string& name, int n, uint32_t seed) {
  auto task = env::make_task(name);
  env::NumpyLegacyRng rng(seed);
  std::vector<double> out((size_t)n * 6, 0.0);
  for (int i = 0; i < n; ++i)
    env::draw_task_vector(
        task->spec(), [&] { return rng.next_double(); }, out.data() + 6 * i);
  return out;
}

// the task's MT50(seed=0) vectors 0..n-1 from the CSV beside the spec ((n, 6), empty slots 0),
// or fresh draws (seed 0) when the CSV is absent
inline std::vector<double> mt50_vectors(const std::string& name, int n) {
  std::ifstream f(test_util::shared_dir() + "/spec/mt50_seed0_task_vectors.csv");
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
  REQUIRE(found == std::min(n, env::kGoalsPerTask));
  return out;
}

//---- the scripted experts ----

// share of n expert episodes that succeed within 150 steps (one task instance, resets in a row;
// the MT50(seed=0) vectors up to 50 episodes, fresh draws beyond); every reward in [0, 10];
// mean_first (optional): the mean first-success step over the successful episodes, -1 if none
inline double expert_rate(const std::string& name, const std::string& assets, int n,
                          double* mean_first = nullptr) {
  auto vecs = n <= env::kGoalsPerTask ? mt50_vectors(name, n) : vectors(name, n, 0);
  auto e = make_env(name, assets);
  int wins = 0;
  double first_sum = 0;
  for (int ep = 0; ep < n; ++ep) {
    double obs[39], act[4];
    e->reset(vecs.data() + 6 * ep, obs);
    for (int t = 0; t < 150; ++t) {
      e->task().expert(obs, act);
      env::StepInfo info;
      e->step(act, obs, &info);
      REQUIRE(info.reward >= 0.0);
      REQUIRE(info.reward <= 10.0);
      if (info.success) {
        ++wins;
        first_sum += t + 1;
        break;
      }
    }
  }
  if (mean_first) *mean_first = wins ? first_sum / wins : -1;
  return wins / (double)n;
}

// an idle policy (no motion, gripper open) never succeeds in 150 steps
inline bool idle_succeeds(const std::string& name) {
  auto vecs = vectors(name, 1, 1);
  auto e = make_env(name);
  double obs[39], act[4] = {0, 0, 0, -1};
  e->reset(vecs.data(), obs);
  for (int t = 0; t < 150; ++t) {
    env::StepInfo info;
    e->step(act, obs, &info);
    if (info.success) return true;
  }
  return false;
}

// what differs between the four suites
struct Part {
  const char* episodes_var;   // N in this variable: N expert episodes per task (default 10),
                              // each rate printed (the report's 50-episode numbers)
  const char* genuine_probe;  // a genuine scene of the part: the genuine checks skip without it

  int episodes() const {
    const char* e = std::getenv(episodes_var);
    return e ? std::max(1, std::atoi(e)) : 10;
  }
  // the genuine scenes' folder, or "" (then the genuine checks skip)
  std::string genuine() const { return test_util::genuine_assets(genuine_probe); }
  // expert_rate, printed when episodes_var is set
  double expert_rate(const std::string& name, const std::string& assets, int n) const {
    double rate = mt50_test::expert_rate(name, assets, n);
    if (std::getenv(episodes_var)) {
      const std::string label = name + (assets.empty() ? " ours: " : " genuine: ");
      MESSAGE(label << (int)std::lround(rate * n) << "/" << n);
    }
    return rate;
  }
};

}  // namespace mt50_test
