// Helpers for tests that run ./paco_mt10 as a child process (header-only, test code only).
#pragma once
#include <doctest/doctest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>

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

// run PACO_MAIN_BINARY with `args` (or, program = false, `args` as a shell command) and wait;
// its exit code, stdout and stderr together in *out
inline int run_cli(const std::string& args, std::string* out, bool program = true) {
  const std::string cmd = (program ? std::string(PACO_MAIN_BINARY) + " " : "") + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  out->clear();
  while (size_t n = fread(buf, 1, sizeof(buf), p)) out->append(buf, n);
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// the program's output is exactly one error line
inline bool one_line_error(const std::string& out) {
  return out.rfind("paco_mt10: error: ", 0) == 0 && out.find('\n') == out.size() - 1;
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
