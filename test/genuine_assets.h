// The genuine Meta-World V2 scenes beside the checkout (../shared/metaworld_v2_assets, reference
// data; never copied into the project), for the tests that compare against them and skip without.
#pragma once
#include <fstream>
#include <string>

namespace test_util {

// the folder when `probe` (a path inside it) exists, else ""
inline std::string genuine_assets(const std::string& probe = "sawyer_xyz/sawyer_reach_v2.xml") {
  const std::string dir = std::string(PACO_SOURCE_DIR) + "/../shared/metaworld_v2_assets";
  std::ifstream f(dir + "/" + probe);
  return f.good() ? dir : std::string();
}

}  // namespace test_util
