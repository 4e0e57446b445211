// The trainer on the real MT10 backend (our scenes + PaCo-SAC), tiny sizes: kill -9 after a
// checkpoint, resume, and the learner state at the end is bit-identical to an uninterrupted run.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "app/checkpoint.h"
#include "app/logger.h"

extern char** environ;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int run_wait(const std::vector<std::string>& args, const std::string& dir, bool kill_at_ckpt,
             const std::string& ckpt_latest) {
  std::vector<std::string> all = {PACO_MAIN_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, (dir + "/out.txt").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (dir + "/err.txt").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  pid_t pid;
  REQUIRE(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&fa);
  int st = 0;
  if (kill_at_ckpt) {
    while (!app::file_exists(ckpt_latest)) {
      if (waitpid(pid, &st, WNOHANG) == pid) return -1;  // ended before a checkpoint
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
    return WIFSIGNALED(st) ? -9 : WEXITSTATUS(st);
  }
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

TEST_CASE("mt10 tiny: kill -9 after a checkpoint, resume: bit-identical learner state") {
  std::string d = "/tmp/paco_test_mt10_" + std::to_string(getpid());
  REQUIRE(std::system(("rm -rf '" + d + "'").c_str()) == 0);
  app::make_dirs(d);
  std::vector<std::string> common = {"train", "--profile", "tiny", "--env-steps", "1200",
                                     "--warmup-vec-steps", "20", "--ckpt-every", "300",
                                     "--eval-every", "0", "--log-every", "100", "--threads", "2"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> a = common;
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  REQUIRE(run_wait(with({"--run-dir", d + "/a", "--dump-params", d + "/a.bin"}), d, false, "") == 0);
  int killed = run_wait(with({"--run-dir", d + "/b"}), d, true, d + "/b/ckpt/latest");
  REQUIRE_MESSAGE(killed == -9, slurp(d + "/err.txt"));
  app::CheckpointReader ck(app::read_latest(d + "/b/ckpt"));
  CHECK(ck.header.env_steps < 1200);
  REQUIRE(run_wait({"train", "--resume", d + "/b", "--dump-params", d + "/b.bin"}, d, false, "") == 0);
  std::string pa = slurp(d + "/a.bin"), pb = slurp(d + "/b.bin");
  REQUIRE(pa.size() > 10000);
  CHECK(pa == pb);
  CHECK(slurp(d + "/a/eval.csv") == slurp(d + "/b/eval.csv"));
  std::system(("rm -rf '" + d + "'").c_str());
}
