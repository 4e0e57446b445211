// Helpers for tests that run ./paco_mt10 as a child process (header-only, test code only).
#pragma once
#include <doctest/doctest.h>

#include <fcntl.h>
#include <spawn.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern char** environ;

namespace test_util {

// the whole content of a file ("" if absent)
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// start PACO_MAIN_BINARY with `args` in the background, stdout/stderr to `out_path`/`err_path`
// (appended or truncated)
inline pid_t spawn_main(const std::vector<std::string>& args, const std::string& out_path,
                        const std::string& err_path, bool append) {
  std::vector<std::string> all = {PACO_MAIN_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int mode = O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), mode, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), mode, 0644);
  pid_t pid;
  REQUIRE(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

}  // namespace test_util
