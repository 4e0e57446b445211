// The genuine Meta-World V2 scenes beside the checkout (../shared/metaworld_v2_assets, reference
// data; never copied into the project), for the tests that compare against them and skip without.
#pragma once
#include <cstdlib>
#include <fstream>
#include <string>

namespace test_util {

// the shared reference folder: ../shared beside the checkout, or $PACO_SHARED where that has no
// spec/ (a checkout elsewhere, e.g. a git worktree without the link)
inline std::string shared_dir() {
  const std::string beside = std::string(PACO_SOURCE_DIR) + "/../shared";
  std::ifstream f(beside + "/spec/mt50_seed0_task_vectors.csv");
  const char* env = std::getenv("PACO_SHARED");
  return f.good() || !env ? beside : std::string(env);
}

// the folder when `probe` (a path inside it) exists, else ""
inline std::string genuine_assets(const std::string& probe = "sawyer_xyz/sawyer_reach_v2.xml") {
  const std::string dir = shared_dir() + "/metaworld_v2_assets";
  std::ifstream f(dir + "/" + probe);
  return f.good() ? dir : std::string();
}

}  // namespace test_util
