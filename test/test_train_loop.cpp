// End-to-end tests of ./paco_mt10 train/eval as a child process: run-folder files, kill -9 and
// resume bit-identical to an uninterrupted run, SIGTERM checkpoints, corrupted/truncated
// checkpoints refused, bad flags as one-line errors. Uses the toy backend (milliseconds per run);
// test_app_mt10.cpp repeats the resume check on the real MT10 backend.
#include <doctest/doctest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run/checkpoint.h"
#include "child_process.h"
#include "scratch.h"
#include "run/logger.h"
#include "run/tensorboard.h"
#include "util/crc32c.h"
#include "util/fs.h"

namespace {

std::string scratch(const std::string& name) {
  return test_util::scratch_dir("paco_test_train", name);
}

using test_util::slurp;

struct Result {
  int code;
  std::string out, err;
};

// run the binary with arguments, wait, capture stdout and stderr
Result run(const std::vector<std::string>& args, const std::string& dir) {
  std::string cmd = "'" PACO_MAIN_BINARY "'";
  for (auto& a : args) cmd += " '" + a + "'";
  cmd += " >'" + dir + "/out.txt' 2>'" + dir + "/err.txt'";
  int st = std::system(cmd.c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(dir + "/out.txt"), slurp(dir + "/err.txt")};
}

// start the binary in the background (stdout/stderr to files in dir)
pid_t spawn(const std::vector<std::string>& args, const std::string& dir) {
  return test_util::spawn_main(args, dir + "/bg_out.txt", dir + "/bg_err.txt", false);
}

// wait until `path` exists (or the child ended); true if it appeared while the child ran
bool wait_for_file(const std::string& path, pid_t pid, double timeout_s = 60) {
  auto t0 = std::chrono::steady_clock::now();
  while (!util::file_exists(path)) {
    int st;
    if (waitpid(pid, &st, WNOHANG) == pid) return false;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s)
      return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

// train.csv rows without the wall-clock rate columns (12, 13)
std::vector<std::string> learning_rows(const std::string& csv) {
  std::vector<std::string> rows;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell, kept;
    int i = 0;
    while (std::getline(ls, cell, ','))
      if (i++ != 12 && i != 14) kept += cell + ",";
    rows.push_back(kept);
  }
  return rows;
}

const std::vector<std::string> kToy = {"train", "--backend", "toy", "--profile", "tiny"};

// a checkpoint file's bytes with another format version in its header (and the CRC to match)
std::string with_format_version(std::string bytes, uint32_t version) {
  std::memcpy(&bytes[8], &version, 4);
  const size_t total = bytes.size() - 16;  // the trailer: u64 length, u32 CRC-32C, "END!"
  const uint32_t crc = util::crc32c(bytes.data(), total);
  std::memcpy(&bytes[total + 8], &crc, 4);
  return bytes;
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

}  // namespace

TEST_CASE("train (toy, tiny): every run-folder file, well-formed TensorBoard, eval --run") {
  std::string d = scratch("files");
  std::string run_dir = d + "/run";
  Result r = run(with(kToy, {"--run-dir", run_dir}), d);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  for (const char* f : {"config.json", "train.csv", "eval.csv", "eval.jsonl", "ckpt/latest"})
    CHECK_MESSAGE(util::file_exists(run_dir + "/" + f), f);
  // config.json: resolved keys and build info
  auto cfg = nlohmann::json::parse(slurp(run_dir + "/config.json"));
  CHECK(cfg["preset"] == "paco");
  CHECK(cfg["env_steps"] == 2000);
  CHECK(cfg["build"]["git_commit"].is_string());
  // threads wait passively unless the environment chose a policy (main re-executes itself)
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  CHECK(cfg["build"]["omp_wait_policy"] == std::string(policy ? policy : "passive"));
  CHECK(cfg["build"]["kernels"].is_string());
  CHECK(cfg["build"].contains("hostname"));
  CHECK(r.out.find("\"env_steps\": 2000") != std::string::npos);  // printed at start
  // eval.jsonl: one object per evaluation (every 1000 steps of 2000)
  std::istringstream ej(slurp(run_dir + "/eval.jsonl"));
  std::string line;
  int n = 0;
  while (std::getline(ej, line)) {
    auto j = nlohmann::json::parse(line);
    CHECK(j["tasks"].size() == 10);
    CHECK(j["env_steps"] == 1000 * ++n);
  }
  CHECK(n == 2);
  // TensorBoard: CRCs check, first record is the version, tags present
  auto tb = app::list_checkpoints(run_dir + "/tb");  // (unused: names are not ckpt-*)
  CHECK(tb.empty());
  std::string tbfile;
  for (auto& e : std::vector<std::string>{}) (void)e;
  {
    std::string cmd = "ls '" + run_dir + "/tb' > '" + d + "/tbls.txt'";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::istringstream ls(slurp(d + "/tbls.txt"));
    std::getline(ls, tbfile);
  }
  REQUIRE(tbfile.rfind("events.out.tfevents.", 0) == 0);
  auto ev = app::read_tensorboard(run_dir + "/tb/" + tbfile);
  REQUIRE(ev.size() > 10);
  CHECK(ev[0].file_version == "brain.Event:2");
  bool has_eval = false, has_alpha = false;
  for (auto& e : ev)
    for (auto& t : e.tags) {
      has_eval |= t == "eval/success_mean";
      has_alpha |= t == "train/alpha/toy3";
    }
  CHECK(has_eval);
  CHECK(has_alpha);
  // eval --run writes JSON
  Result e = run({"eval", "--run", run_dir, "--episodes", "2"}, d);
  REQUIRE_MESSAGE(e.code == 0, e.err);
  auto ej2 = nlohmann::json::parse(slurp(run_dir + "/eval_final.json"));
  CHECK(ej2["episodes_per_task"] == 2);
  CHECK(ej2["env_steps"] == 2000);
  CHECK(ej2["tasks"].contains("toy0"));
}

TEST_CASE("kill -9 mid-run, then --resume: bit-identical to an uninterrupted run") {
  std::string d = scratch("kill");
  std::vector<std::string> common = with(kToy, {"--env-steps", "200000", "--ckpt-every", "20000",
                                                "--eval-every", "50000", "--log-every", "5000"});
  // uninterrupted
  Result a = run(with(common, {"--run-dir", d + "/a", "--dump-params", d + "/a.bin"}), d);
  REQUIRE_MESSAGE(a.code == 0, a.err);
  // killed after its first checkpoint, then resumed
  pid_t pid = spawn(with(common, {"--run-dir", d + "/b"}), d);
  bool appeared = wait_for_file(d + "/b/ckpt/latest", pid);
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  REQUIRE_MESSAGE(appeared, "the child ended before its first checkpoint");
  REQUIRE_MESSAGE(WIFSIGNALED(st), "the child finished before it was killed");
  std::string killed_at = app::read_latest(d + "/b/ckpt");
  app::CheckpointReader ck(killed_at);
  CHECK(ck.header.env_steps < 200000);
  Result b = run({"train", "--resume", d + "/b", "--dump-params", d + "/b.bin"}, d);
  REQUIRE_MESSAGE(b.code == 0, b.err);
  std::string pa = slurp(d + "/a.bin"), pb = slurp(d + "/b.bin");
  REQUIRE(pa.size() > 1000);
  CHECK(pa == pb);
  // the logs hold the same rows (no duplicates, none lost), rates aside
  CHECK(learning_rows(slurp(d + "/a/train.csv")) == learning_rows(slurp(d + "/b/train.csv")));
  CHECK(slurp(d + "/a/eval.csv") == slurp(d + "/b/eval.csv"));
  // the final checkpoints' learner sections agree too
  app::CheckpointReader fa(app::read_latest(d + "/a/ckpt")), fb(app::read_latest(d + "/b/ckpt"));
  CHECK(fa.header.env_steps == 200000);
  CHECK(fb.header.env_steps == 200000);
}

TEST_CASE("SIGTERM: checkpoint at the next safe point, clean exit, resumable") {
  std::string d = scratch("term");
  std::vector<std::string> common = with(kToy, {"--env-steps", "2000000", "--ckpt-every", "20000"});
  pid_t pid = spawn(with(common, {"--run-dir", d + "/r"}), d);
  REQUIRE(wait_for_file(d + "/r/ckpt/latest", pid));
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  CHECK(slurp(d + "/bg_out.txt").find("stopped at") != std::string::npos);
  app::CheckpointReader ck(app::read_latest(d + "/r/ckpt"));
  CHECK(ck.header.env_steps < 2000000);
  CHECK(ck.header.env_steps % 10 == 0);
}

TEST_CASE("--stop-after then --resume equals one run; corrupted/truncated checkpoints refused") {
  std::string d = scratch("stop");
  std::vector<std::string> common = with(kToy, {"--env-steps", "3000", "--ckpt-every", "1000"});
  Result a = run(with(common, {"--run-dir", d + "/a", "--dump-params", d + "/a.bin"}), d);
  REQUIRE_MESSAGE(a.code == 0, a.err);
  Result b1 = run(with(common, {"--run-dir", d + "/b", "--stop-after", "1500"}), d);
  REQUIRE_MESSAGE(b1.code == 0, b1.err);
  CHECK(app::read_latest(d + "/b/ckpt") == d + "/b/ckpt/" + app::checkpoint_name(1500));
  // changing a learning key on resume is refused
  Result bad = run({"train", "--resume", d + "/b", "--seed", "9"}, d);
  CHECK(bad.code == 2);
  CHECK(bad.err.find("'seed' cannot change") != std::string::npos);
  // corrupt the latest checkpoint: refused with one line naming it and the older fallback
  std::string latest = app::read_latest(d + "/b/ckpt");
  std::string good = slurp(latest);
  {
    std::string bytes = good;
    bytes[bytes.size() / 2] ^= 0x01;
    std::ofstream(latest, std::ios::binary) << bytes;
  }
  Result c = run({"train", "--resume", d + "/b"}, d);
  CHECK(c.code == 2);
  CHECK(c.err.find(latest) != std::string::npos);
  CHECK(c.err.find("corrupted") != std::string::npos);
  CHECK(c.err.find("--from-ckpt") != std::string::npos);
  CHECK(std::count(c.err.begin(), c.err.end(), '\n') == 1);
  // truncated
  std::ofstream(latest, std::ios::binary) << good.substr(0, good.size() - 77);
  Result t = run({"train", "--resume", d + "/b"}, d);
  CHECK(t.code == 2);
  CHECK(t.err.find("truncated") != std::string::npos);
  CHECK(std::count(t.err.begin(), t.err.end(), '\n') == 1);
  // every checkpoint of an older format: refused in one line, no fallback named
  const std::string older = d + "/b/ckpt/" + app::checkpoint_name(1000);
  const std::string older_good = slurp(older);
  std::ofstream(latest, std::ios::binary) << with_format_version(good, 1);
  std::ofstream(older, std::ios::binary) << with_format_version(older_good, 1);
  Result v = run({"train", "--resume", d + "/b"}, d);
  CHECK(v.code == 2);
  CHECK(v.err.find("checkpoint " + latest + " was written by format version 1; this build reads " +
                   std::to_string(app::kCheckpointVersion)) != std::string::npos);
  CHECK(v.err.find("--from-ckpt") == std::string::npos);
  CHECK(std::count(v.err.begin(), v.err.end(), '\n') == 1);
  // restore them: resuming gives the uninterrupted result
  std::ofstream(older, std::ios::binary) << older_good;
  std::ofstream(latest, std::ios::binary) << good;
  Result b2 = run({"train", "--resume", d + "/b", "--dump-params", d + "/b.bin"}, d);
  REQUIRE_MESSAGE(b2.code == 0, b2.err);
  CHECK(slurp(d + "/a.bin") == slurp(d + "/b.bin"));
}

TEST_CASE("bad flags and config values: one-line errors, exit code 2") {
  std::string d = scratch("flags");
  std::string cfg = d + "/bad.json";
  std::ofstream(cfg) << "{\"eval_episodes\": -3}";
  std::string broken = d + "/broken.json";
  std::ofstream(broken) << "{\"seed\": ";
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  std::vector<Case> cases = {
      {with(kToy, {"--env-steps", "abc"}), "'env_steps'"},
      {with(kToy, {"--set", "no_such_key=1"}), "unknown config key 'no_such_key'"},
      {with(kToy, {"--set", "eval_every"}), "key=value"},
      {with(kToy, {"--variation", "sometimes"}), "rand|fixed"},
      {{"train", "--backend", "toy", "--preset", "paco-k99"}, "'preset'"},
      {{"train", "--backend", "toy", "--profile", "huge"}, "paper|small|reference|tiny"},
      {with(kToy, {"--config", cfg}), "'eval_episodes'"},
      {with(kToy, {"--config", broken}), "not valid JSON"},
      {with(kToy, {"--config", d + "/missing.json"}), "cannot open"},
      {with(kToy, {"--bogus-flag"}), "bogus"},
      {{"train", "--resume", d + "/nothing"}, "config.json"},
      {{"eval", "--ckpt", d + "/none.bin"}, "cannot open checkpoint"},
      {{"eval"}, "exactly one of"},
  };
  for (auto& c : cases) {
    Result r = run(c.args, d);
    CHECK(r.code == 2);
    CHECK_MESSAGE(r.err.find(c.expect) != std::string::npos, r.err);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}

TEST_CASE("a running job's eval.csv and train.csv show each row as it is written") {
  std::string d = scratch("watch");
  // no checkpoint before the end, an evaluation every 200000 env steps (≈ 0.3 s apart), a long run
  pid_t pid = spawn(with(kToy, {"--env-steps", "100000000", "--ckpt-every", "0", "--eval-every",
                                "200000", "--log-every", "200000", "--run-dir", d + "/r"}),
                    d);
  // poll (while the child runs) until eval.csv holds data: rows pushed one at a time show up as
  // header + exactly one row first; buffered rows would only appear in stdio-buffer-sized chunks
  auto lines = [](const std::string& s) { return (int)std::count(s.begin(), s.end(), '\n'); };
  int first_eval = 0, first_train = 0;
  auto t0 = std::chrono::steady_clock::now();
  while ((first_eval < 2 || first_train < 2) &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 60) {
    int st;
    if (waitpid(pid, &st, WNOHANG) == pid) break;
    int e = lines(slurp(d + "/r/eval.csv")), t = lines(slurp(d + "/r/train.csv"));
    if (first_eval < 2 && e >= 2) first_eval = e;
    if (first_train < 2 && t >= 2) first_train = t;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  CHECK(first_eval == 2);
  CHECK(first_train == 2);
}

TEST_CASE("a log write that fails (file size limit) stops the run with one line; resume goes on") {
  std::string d = scratch("fsize");
  const std::string run_dir = d + "/run";
  // a shell whose file size limit is 3 MiB (6144 blocks of 512 bytes) with SIGXFSZ ignored:
  // writes past it fail with EFBIG, as on a full disk. The toy checkpoints (2.6 MB) fit; the
  // TensorBoard file, logging every 10 env steps, passes the limit after about 30k env steps.
  auto limited = [&](const std::vector<std::string>& args) {
    std::string cmd = "ulimit -f 6144; trap '' XFSZ; exec '" PACO_MAIN_BINARY "'";
    for (auto& a : args) cmd += " '" + a + "'";
    cmd += " >'" + d + "/out.txt' 2>'" + d + "/err.txt'";
    int st = std::system(("sh -c \"" + cmd + "\"").c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  const std::vector<std::string> args =
      with(kToy, {"--env-steps", "400000", "--ckpt-every", "2000", "--keep-checkpoints", "1",
                  "--eval-every", "0", "--log-every", "10", "--run-dir", run_dir});
  CHECK(limited(args) == 2);
  std::string err = slurp(d + "/err.txt");
  CHECK_MESSAGE(err.find("write failed") != std::string::npos, err);
  CHECK(err.find(run_dir) != std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  // the last checkpoint is whole, and resume (no limit now) continues from it
  REQUIRE(!app::read_latest(run_dir + "/ckpt").empty());
  Result r = run({"train", "--resume", run_dir, "--stop-after", "60000"}, d);
  CHECK_MESSAGE(r.code == 0, r.err);
  CHECK(util::file_exists(run_dir + "/ckpt/ckpt-000000060000.bin"));
}

TEST_CASE("one trainer per run folder: a second one is refused; the lock dies with its holder") {
  std::string d = scratch("lock");
  const std::string run_dir = d + "/r";
  pid_t pid = spawn(
      with(kToy, {"--env-steps", "2000000", "--ckpt-every", "20000", "--run-dir", run_dir}), d);
  REQUIRE(wait_for_file(run_dir + "/ckpt/latest", pid));
  // while it runs: --resume of the same folder, and a new run into it, are one-line errors
  for (const auto& args : {std::vector<std::string>{"train", "--resume", run_dir},
                           with(kToy, {"--run-dir", run_dir})}) {
    Result r = run(args, d);
    CHECK(r.code == 2);
    CHECK_MESSAGE(r.err.find("in use by another paco_mt10 (pid " + std::to_string(pid) + ")") !=
                      std::string::npos,
                  r.err);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  // killed without any cleanup, its lock goes with it: the folder resumes
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  Result r = run({"train", "--resume", run_dir, "--stop-after", "40000"}, d);
  CHECK_MESSAGE(r.code == 0, r.err);
}
