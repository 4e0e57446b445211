// Scratch folders for the test binaries: /tmp/<prefix>_<pid>_<name>, fresh on each call and removed
// when the binary exits (PACO_KEEP_TEST_DIRS=1 keeps them for a look after a failure).
#pragma once
#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "run/logger.h"
#include "util/fs.h"

namespace test_util {

struct ScratchDirs {
  std::vector<std::string> dirs;
  ~ScratchDirs() {
    if (std::getenv("PACO_KEEP_TEST_DIRS")) return;
    for (const auto& d : dirs) (void)std::system(("rm -rf '" + d + "'").c_str());
  }
};

inline std::string scratch_dir(const std::string& prefix, const std::string& name) {
  static ScratchDirs all;
  const std::string d = "/tmp/" + prefix + "_" + std::to_string(getpid()) + "_" + name;
  REQUIRE(std::system(("rm -rf '" + d + "'").c_str()) == 0);
  util::make_dirs(d);
  all.dirs.push_back(d);
  return d;
}

}  // namespace test_util
