// The trainer on the real MT10 backend (our scenes + PaCo-SAC), tiny sizes: kill -9 after a
// checkpoint, resume, and the learner state at the end is bit-identical to an uninterrupted run.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run/checkpoint.h"
#include "child_process.h"
#include "run/logger.h"
#include "util/fs.h"

#include <nlohmann/json.hpp>

namespace {

using test_util::slurp;

int run_wait(const std::vector<std::string>& args, const std::string& dir, bool kill_at_ckpt,
             const std::string& ckpt_latest) {
  pid_t pid = test_util::spawn_main(args, dir + "/out.txt", dir + "/err.txt", true);
  int st = 0;
  if (kill_at_ckpt) {
    while (!util::file_exists(ckpt_latest)) {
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

// a fresh folder /tmp/<prefix><pid>, removed however the test case ends
struct ScratchFolder {
  std::string path;
  explicit ScratchFolder(const std::string& prefix) : path(prefix + std::to_string(getpid())) {
    REQUIRE(std::system(("rm -rf '" + path + "'").c_str()) == 0);
    util::make_dirs(path);
  }
  ~ScratchFolder() { (void)std::system(("rm -rf '" + path + "'").c_str()); }
};

}  // namespace

TEST_CASE("mt10 tiny: kill -9 after a checkpoint, resume: bit-identical learner state") {
  std::string d = "/tmp/paco_test_mt10_" + std::to_string(getpid());
  REQUIRE(std::system(("rm -rf '" + d + "'").c_str()) == 0);
  util::make_dirs(d);
  std::vector<std::string> common = {"train", "--profile",          "tiny", "--env-steps",
                                     "1200",  "--warmup-vec-steps", "20",   "--ckpt-every",
                                     "300",   "--eval-every",       "0",    "--log-every",
                                     "100",   "--threads",          "2"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> a = common;
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  REQUIRE(run_wait(with({"--run-dir", d + "/a", "--dump-params", d + "/a.bin"}), d, false, "") ==
          0);
  int killed = run_wait(with({"--run-dir", d + "/b"}), d, true, d + "/b/ckpt/latest");
  REQUIRE_MESSAGE(killed == -9, slurp(d + "/err.txt"));
  app::CheckpointReader ck(app::read_latest(d + "/b/ckpt"));
  CHECK(ck.header.env_steps < 1200);
  REQUIRE(run_wait({"train", "--resume", d + "/b", "--dump-params", d + "/b.bin"}, d, false, "") ==
          0);
  std::string pa = slurp(d + "/a.bin"), pb = slurp(d + "/b.bin");
  REQUIRE(pa.size() > 10000);
  CHECK(pa == pb);
  CHECK(slurp(d + "/a/eval.csv") == slurp(d + "/b/eval.csv"));
  // the final eval record carries the learned task vectors w (10 tasks x K) and their cosines
  {
    std::istringstream ej(slurp(d + "/a/eval.jsonl"));
    std::string line, last;
    while (std::getline(ej, line)) last = line;
    const auto j = nlohmann::json::parse(last);
    REQUIRE(j.contains("task_vectors"));
    const auto& tv = j["task_vectors"];
    const int K = tv["K"].get<int>();
    CHECK(K == 5);
    REQUIRE(tv["w"].size() == 10);
    CHECK(tv["w"]["reach"].size() == (size_t)K);
    CHECK(tv["cosine"]["push"]["push"].get<double>() == doctest::Approx(1.0));
    const double c = tv["cosine"]["push"]["reach"].get<double>();
    CHECK(c == doctest::Approx(tv["cosine"]["reach"]["push"].get<double>()));
    CHECK(std::abs(c) <= 1.0 + 1e-9);
  }
  // a method without w (MT-SAC) has none
  REQUIRE(run_wait({"train", "--preset", "mt-sac", "--profile", "tiny", "--env-steps", "200",
                    "--warmup-vec-steps", "5", "--eval-every", "0", "--eval-episodes", "1",
                    "--run-dir", d + "/m"},
                   d, false, "") == 0);
  {
    std::istringstream ej(slurp(d + "/m/eval.jsonl"));
    std::string line;
    REQUIRE(std::getline(ej, line));
    CHECK_FALSE(nlohmann::json::parse(line).contains("task_vectors"));
  }
  std::system(("rm -rf '" + d + "'").c_str());
}

#include "train/eval.h"
#include "train/trainer.h"
#include "util/error.h"

TEST_CASE("mt10 setup: no-argument defaults are the paper's PaCo settings; presets; sac.* keys") {
  auto s = app::make_setup("mt10", "paco", "paper");
  auto v = [&](const char* k) { return s->table.value_text(k); };
  CHECK(v("sac.K") == "5");
  CHECK(v("sac.hidden") == "400");
  CHECK(v("sac.hidden_layers") == "3");
  CHECK(v("sac.batch_per_task") == "128");  // x 10 tasks = 1280
  CHECK(std::stod(v("sac.actor_lr")) == 3e-4);
  CHECK(std::stod(v("sac.gamma")) == 0.99);
  CHECK(std::stod(v("sac.loss_threshold")) == 3e3);
  CHECK(v("sac.maskout") == "true");
  CHECK(v("sac.reset") == "true");
  CHECK(v("episode_length") == "150");
  CHECK(v("env_steps") == "20000000");
  CHECK(v("variation") == "rand");
  CHECK(s->backend->task_names().size() == 10);
  s->backend->validate();

  auto m = app::make_setup("mt10", "mt-sac", "paper");
  CHECK(m->table.value_text("sac.K") == "1");
  CHECK(m->table.value_text("sac.append_task_id") == "true");
  auto k3 = app::make_setup("mt10", "paco-k3", "small");
  CHECK(k3->table.value_text("sac.K") == "3");
  CHECK(k3->table.value_text("sac.hidden") == "128");
  CHECK(k3->train.note.find("not the paper") != std::string::npos);

  // a learner key with a bad value: one line naming the key
  try {
    s->table.apply_assignment("sac.K=abc");
    FAIL("no error");
  } catch (const util::Error& e) {
    std::string w = e.what();
    CHECK(w.find("'sac.K'") != std::string::npos);
    CHECK(w.find('\n') == std::string::npos);
  }
  // out of range at once; keys that disagree when the learner keys are checked together
  CHECK_THROWS_AS(s->table.apply_assignment("sac.K=0"), util::Error);
  s->table.apply_assignment("sac.w_init=onehot");  // needs K = T
  CHECK_THROWS_AS(s->backend->validate(), util::Error);
  CHECK_THROWS_AS(s->table.apply_assignment("sac.num_tasks=3"), util::Error);  // not exposed
  // the learning hash sees learner keys
  auto a = app::make_setup("mt10", "paco", "paper"), b = app::make_setup("mt10", "paco", "paper");
  CHECK(a->table.learning_hash() == b->table.learning_hash());
  b->table.apply_assignment("sac.gamma=0.98");
  CHECK(a->table.learning_hash() != b->table.learning_hash());
}

// (the learner is refused on its plan, before any of its buffers is allocated or filled)
TEST_CASE("mt10 train: a learner or a replay larger than the machine is one line at start") {
  const ScratchFolder scratch("/tmp/paco_test_memory_");
  const std::string& d = scratch.path;
  struct Case {
    std::vector<std::string> set;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"--set", "sac.replay_capacity=100000000000"},
       "not enough memory: the replay (100000000000 transitions)"},
      {{"--set", "sac.hidden=16384", "--set", "sac.K=256"},
       "not enough memory: this learner needs"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"train", "--profile", "tiny", "--run-dir", d + "/run"};
    args.insert(args.end(), c.set.begin(), c.set.end());
    std::remove((d + "/err.txt").c_str());
    CHECK(run_wait(args, d, false, "") == 2);
    const std::string err = slurp(d + "/err.txt");
    CHECK_MESSAGE(err.find(c.expect) != std::string::npos, err);
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
    (void)std::system(("rm -rf '" + d + "/run'").c_str());
  }
}

TEST_CASE("mt10 eval: episodes in waves give the same episodes as all side by side") {
  auto s = app::make_setup("mt10", "paco", "tiny");
  s->train.eval_episodes = 3;
  auto learner = s->backend->make_learner(s->train);
  // all 30 instances at once, then waves of 2 + 1 and of 1 episode per task
  const app::EvalResult all = app::evaluate(*s->backend, *learner, s->train, 7, 3);
  for (int wave : {2, 1}) {
    const app::EvalResult w = app::evaluate(*s->backend, *learner, s->train, 7, wave);
    CHECK(w.ret == all.ret);
    CHECK(w.success == all.success);
  }
}

TEST_CASE("bench train (tiny): JSON has the agreed shape") {
  std::string d = "/tmp/paco_test_bench_" + std::to_string(getpid());
  util::make_dirs(d);
  REQUIRE(
      run_wait({"bench", "train", "--profile", "tiny", "--env-steps", "50", "--warmup-vec-steps",
                "10", "--no-full-replay", "--threads", "1", "--json", d + "/b.json"},
               d, false, "") == 0);
  auto j = nlohmann::json::parse(slurp(d + "/b.json"));
  CHECK(j["preset"] == "paco");
  CHECK(j["threads"] == 1);
  CHECK(j["env_steps_per_s"].get<double>() > 0);
  CHECK(j["updates_per_s"].get<double>() > 0);
  CHECK(j["measured_env_steps"] == 50);
  for (const char* p : {"act", "env_step", "replay_store", "update", "eval_amortised", "total"})
    CHECK_MESSAGE(j["phases_ms"].contains(p), p);
  CHECK(j["peak_rss_mb"].get<double>() > 1);
  std::system(("rm -rf '" + d + "'").c_str());
}

TEST_CASE("mt10 train: --assets runs the same task code on genuine scenes; a bad dir is one line") {
  const ScratchFolder scratch("/tmp/paco_test_assets_");
  const std::string& base = scratch.path;
  // a folder without the scene files: exit code 2 and one stderr line naming the missing file
  int rc = run_wait(
      {"train", "--profile", "tiny", "--assets", base + "/none", "--run-dir", base + "/bad"}, base,
      false, "");
  CHECK(rc == 2);
  std::string err = slurp(base + "/err.txt");
  CHECK(err.find("sawyer_reach_v2.xml") != std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  // the genuine Meta-World scenes (skipped when ../shared is absent), fresh task vectors
  std::string genuine = std::string(PACO_SOURCE_DIR) + "/../shared/metaworld_v2_assets";
  if (!util::file_exists(genuine + "/sawyer_xyz/sawyer_reach_v2.xml")) return;
  rc = run_wait({"train", "--profile", "tiny", "--assets", genuine, "--variation", "fresh",
                 "--env-steps", "1000", "--run-dir", base + "/genuine"},
                base, false, "");
  CHECK(rc == 0);
  auto cfg = nlohmann::json::parse(slurp(base + "/genuine/config.json"));
  CHECK(cfg["assets"] == genuine);
  CHECK(cfg["variation"] == "fresh");
  CHECK(util::file_exists(base + "/genuine/eval.csv"));
  // a relative folder (from the tests' working directory, the source tree under ctest) is
  // stored absolute
  if (!util::file_exists("../shared/metaworld_v2_assets/sawyer_xyz/sawyer_reach_v2.xml")) return;
  rc = run_wait({"train", "--profile", "tiny", "--assets", "../shared/metaworld_v2_assets",
                 "--env-steps", "100", "--eval-every", "0", "--run-dir", base + "/relative"},
                base, false, "");
  CHECK(rc == 0);
  const std::string stored =
      nlohmann::json::parse(slurp(base + "/relative/config.json"))["assets"].get<std::string>();
  CHECK(stored.front() == '/');
  CHECK(stored.find("..") == std::string::npos);
  CHECK(util::file_exists(stored + "/sawyer_xyz/sawyer_reach_v2.xml"));
  // eval on other scenes than the run's: its own file stays, the other goes beside it
  const std::string g = base + "/genuine";
  CHECK(run_wait({"eval", "--run", g, "--episodes", "2"}, base, false, "") == 0);
  CHECK(run_wait({"eval", "--run", g, "--episodes", "2", "--assets", "ours"}, base, false, "") ==
        0);
  auto own = nlohmann::json::parse(slurp(g + "/eval_final.json"));
  auto ours = nlohmann::json::parse(slurp(g + "/eval_final_ours.json"));
  CHECK(own["assets"] == genuine);
  CHECK(ours["assets"] == "ours");
  CHECK(ours["trained_on_assets"] == genuine);
  // the same checkpoint, actions and goals on other physics: other returns
  CHECK(own["return_mean"].get<double>() != ours["return_mean"].get<double>());
  // a folder without scenes, or an empty value: one line, exit 2 (err.txt collects every call)
  std::remove((base + "/err.txt").c_str());
  CHECK(run_wait({"eval", "--run", g, "--assets", base + "/none"}, base, false, "") == 2);
  err = slurp(base + "/err.txt");
  CHECK(err.find("sawyer_reach_v2.xml") != std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK(run_wait({"eval", "--run", g, "--assets", ""}, base, false, "") == 2);
  CHECK(slurp(base + "/err.txt").find("--assets needs a folder") != std::string::npos);
}

TEST_CASE("mt10 train: a checkpoint resumes only on the scene files it was written on") {
  std::string genuine = std::string(PACO_SOURCE_DIR) + "/../shared/metaworld_v2_assets";
  if (!util::file_exists(genuine + "/sawyer_xyz/sawyer_reach_v2.xml")) {
    MESSAGE("skipped: " << genuine << " is absent");
    return;
  }
  const ScratchFolder scratch("/tmp/paco_test_scenes_");
  const std::string& base = scratch.path;
  // a private copy of the scene files, trained on for 200 env steps
  REQUIRE(std::system(("cp -r '" + genuine + "' '" + base + "/assets'").c_str()) == 0);
  std::vector<std::string> train = {
      "train", "--profile",    "tiny", "--assets",  base + "/assets", "--env-steps",
      "200",   "--eval-every", "0",    "--run-dir", base + "/run"};
  REQUIRE(run_wait(train, base, false, "") == 0);
  // unchanged scenes: the resume goes on
  std::remove((base + "/err.txt").c_str());
  REQUIRE(run_wait({"train", "--resume", base + "/run", "--env-steps", "300"}, base, false, "") ==
          0);
  // one joint's damping edited in the arm's file: refused with one line naming the checkpoint
  const std::string arm = base + "/assets/objects/assets/xyz_base.xml";
  std::string xml = slurp(arm);
  size_t at = xml.find("damping=\"10\"");
  REQUIRE(at != std::string::npos);
  xml.replace(at, 12, "damping=\"11\"");
  std::ofstream(arm) << xml;
  std::remove((base + "/err.txt").c_str());
  CHECK(run_wait({"train", "--resume", base + "/run", "--env-steps", "400"}, base, false, "") == 2);
  std::string err = slurp(base + "/err.txt");
  CHECK(err.find("other scene files") != std::string::npos);
  CHECK(err.find("ckpt-000000000300.bin") != std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
}

TEST_CASE("mt10 train: a diverging learner stops with one line; the last checkpoint stays good") {
  const ScratchFolder scratch("/tmp/paco_test_diverge_");
  const std::string& base = scratch.path;
  // MT-SAC (no loss maskout) with absurd learning rates: its first Adam steps send the weights
  // to 1e8, the next forward overflows. Checkpoints at 100 and 200 env steps, updates from 210.
  const std::string run = base + "/run";
  int rc = run_wait({"train",
                     "--profile",
                     "tiny",
                     "--preset",
                     "mt-sac",
                     "--env-steps",
                     "3000",
                     "--warmup-vec-steps",
                     "20",
                     "--ckpt-every",
                     "100",
                     "--eval-every",
                     "0",
                     "--threads",
                     "1",
                     "--set",
                     "sac.critic_lr=1e8",
                     "--set",
                     "sac.actor_lr=1e8",
                     "--run-dir",
                     run},
                    base, false, "");
  CHECK(rc == 2);
  std::string err = slurp(base + "/err.txt");
  CHECK(err.find("learner diverged") != std::string::npos);
  CHECK(err.find("non-finite") != std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  // no checkpoint of the diverged learner: the latest is the last one before the updates began,
  // and it evaluates
  const std::string latest = app::read_latest(run + "/ckpt");
  CHECK(latest.find("ckpt-000000000200.bin") != std::string::npos);
  CHECK(err.find("ckpt-000000000200.bin") != std::string::npos);
  CHECK(run_wait({"eval", "--run", run, "--episodes", "1"}, base, false, "") == 0);
  // with sane rates the same run trains past that point
  rc = run_wait({"train", "--profile", "tiny", "--preset", "mt-sac", "--env-steps", "400",
                 "--warmup-vec-steps", "20", "--eval-every", "0", "--threads", "1", "--run-dir",
                 base + "/sane"},
                base, false, "");
  CHECK(rc == 0);
}

TEST_CASE("mt10 train: loss-maskout / w-reset events in events.jsonl, cut back on resume") {
  const ScratchFolder scratch("/tmp/paco_test_events_");
  const std::string& base = scratch.path;
  // PaCo with eps = 5: the tiny nets' task losses cross it now and then, so some updates mask
  // and reset a few tasks
  const std::vector<std::string> common = {"train",
                                           "--profile",
                                           "tiny",
                                           "--env-steps",
                                           "1200",
                                           "--warmup-vec-steps",
                                           "20",
                                           "--ckpt-every",
                                           "300",
                                           "--eval-every",
                                           "0",
                                           "--log-every",
                                           "100",
                                           "--threads",
                                           "2",
                                           "--set",
                                           "sac.loss_threshold=5"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> a = common;
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  REQUIRE(run_wait(with({"--run-dir", base + "/a"}), base, false, "") == 0);
  // each line: a task above eps in one update, what was done, the task's w after it
  std::istringstream in(slurp(base + "/a/events.jsonl"));
  std::string line;
  int lines = 0, resets = 0;
  while (std::getline(in, line)) {
    const auto e = nlohmann::json::parse(line);
    ++lines;
    CHECK(e["J"].get<double>() > 5.0);
    CHECK(e["masked"].get<bool>());
    CHECK(e["env_steps"].get<int64_t>() > 200);
    CHECK(e["update"].get<int64_t>() >= 1);
    CHECK(e["task"].is_string());
    CHECK(e["w"].size() == 5);
    resets += e["reset"].get<bool>();
  }
  CHECK(lines > 0);
  CHECK(resets > 0);
  // as many lines as masked task-updates in train.csv (its total_masked column, last row)
  {
    std::istringstream csv(slurp(base + "/a/train.csv"));
    std::string row, last;
    while (std::getline(csv, row)) last = row;
    std::vector<std::string> cells;
    std::stringstream ls(last);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() > 10);
    CHECK(std::stoll(cells[9]) == lines);  // total_masked
  }
  // killed after a checkpoint and resumed: the same events, none lost or repeated
  int killed = run_wait(with({"--run-dir", base + "/b"}), base, true, base + "/b/ckpt/latest");
  REQUIRE(killed == -9);
  REQUIRE(run_wait({"train", "--resume", base + "/b"}, base, false, "") == 0);
  CHECK(slurp(base + "/a/events.jsonl") == slurp(base + "/b/events.jsonl"));
  // stopped at 900, then resumed from the checkpoint at 300: the lines written after 300 are cut
  // and written again, once
  REQUIRE(
      run_wait(with({"--run-dir", base + "/c", "--stop-after", "900", "--keep-checkpoints", "5"}),
               base, false, "") == 0);
  REQUIRE(run_wait({"train", "--resume", base + "/c", "--from-ckpt",
                    base + "/c/ckpt/ckpt-000000000300.bin"},
                   base, false, "") == 0);
  CHECK(slurp(base + "/a/events.jsonl") == slurp(base + "/c/events.jsonl"));

  // one line per task per log window (100 env steps here), the rest summed into a line at the
  // window's end: the same learning, so a's first line of each (task, window) and the sums
  const std::string a_text = slurp(base + "/a/events.jsonl");
  const std::vector<std::string> capped = {"--set", "events_per_window=1", "--ckpt-every", "250"};
  std::vector<std::string> d_args = with({"--run-dir", base + "/d"});
  d_args.insert(d_args.end(), capped.begin(), capped.end());
  REQUIRE(run_wait(d_args, base, false, "") == 0);
  std::istringstream din(slurp(base + "/d/events.jsonl"));
  int d_lines = 0, d_summed_lines = 0;
  int64_t summed = 0;
  std::set<std::pair<std::string, int64_t>> seen;  // (task, window) with a line
  while (std::getline(din, line)) {
    const auto e = nlohmann::json::parse(line);
    if (e.contains("summed_updates")) {
      ++d_summed_lines;
      summed += e["summed_updates"].get<int64_t>();
      CHECK(e["env_steps"].get<int64_t>() % 100 == 0);  // at a window's end
      CHECK(e["J_max"].get<double>() > 5.0);
      CHECK(e["masked_updates"] == e["summed_updates"]);
      continue;
    }
    ++d_lines;
    CHECK(a_text.find(line + "\n") != std::string::npos);  // a's line, unchanged
    const int64_t window = (e["env_steps"].get<int64_t>() + 99) / 100;
    CHECK(seen.insert({e["task"].get<std::string>(), window}).second);
  }
  CHECK(d_summed_lines > 0);
  CHECK(d_lines + summed == lines);  // every event counted once
  // killed after the checkpoint at 250, inside the window (200, 300], and resumed: the window's
  // counts came back with it
  std::vector<std::string> e_args = with({"--run-dir", base + "/e"});
  e_args.insert(e_args.end(), capped.begin(), capped.end());
  REQUIRE(run_wait(e_args, base, true, base + "/e/ckpt/latest") == -9);
  REQUIRE(run_wait({"train", "--resume", base + "/e"}, base, false, "") == 0);
  CHECK(slurp(base + "/d/events.jsonl") == slurp(base + "/e/events.jsonl"));
}
