// The hybrid-arm check (test/hybrid_arm_util.h) on the ten MT10 tasks, with the goals of
// MT10(seed=0): our scenes with the genuine arm composed in keep the hand within 5 mm of the
// genuine scenes'. The forty further MT50 tasks: test_env_hybrid_arm_p1..p4. Skipped without
// ../shared/metaworld_v2_assets.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "env/registry.h"
#include "env/task_vectors.h"
#include "hybrid_arm_util.h"

TEST_CASE(
    "MT10: our scenes with the genuine arm keep the hand within 5 mm of the genuine scenes'") {
  const std::vector<double> vecs = env::mt10_task_vectors(0);  // (10 x 50, 6)
  std::vector<std::string> tasks;
  for (int t : env::available_tasks()) tasks.push_back(env::kMT10Names[t]);
  // the button's episode 10 is one where a closed finger rests on the edge of the box's hole:
  // with a box of exact right angles it slipped in where it holds on the genuine box (the hands
  // 2 cm apart); with the spec's -1.57 rad frames they stay within 1 mm
  hybrid_arm::check_tasks(tasks, "mt10", [&](const std::string& name) {
    const size_t row = (size_t)env::mt10_index(name) * env::kGoalsPerTask * 6;
    return std::vector<double>(vecs.begin() + row, vecs.begin() + row + env::kGoalsPerTask * 6);
  });
}
