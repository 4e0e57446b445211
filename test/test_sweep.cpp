// Sweeps (src/sweep, `paco_mt10 sweep`): the plan checked whole with the trainer's one-line
// errors, point names and order, the sbatch script; and the local launcher end to end on tiny
// MT10 runs: 2 presets x 2 seeds killed in the middle (SIGTERM to the sweep) and started again
// finish without repeating finished points; CARE's stop-relaunch relaunches a point with the
// next reserved seed at most R times, and a point whose first try passes epsilon and whose relaunch
// does not finishes as that relaunch; a Slurm element's signal step (sweep --relay-term-to)
// relays SIGTERM to its element and ends on SIGUSR1 or when the element is gone. The Slurm
// launcher's own tests: test/sweep_slurm*_test.sh.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "run/checkpoint.h"
#include "scratch.h"
#include "sweep/plan.h"
#include "sweep/point_state.h"
#include "sweep/slurm.h"
#include "util/error.h"
#include "util/fs.h"

namespace {

using test_util::slurp;

std::string scratch(const std::string& name) {
  return test_util::scratch_dir("paco_test_sweep", name);
}

// a plan file in dir with the given JSON
std::string write_plan(const std::string& dir, const std::string& name, const nlohmann::json& j) {
  const std::string path = dir + "/" + name;
  const std::string text = j.dump(1) + "\n";
  util::write_file_atomic(path, text.data(), text.size());
  return path;
}

// the one-line error load_plan gives for a plan (empty if it loads)
std::string plan_error(const std::string& dir, const nlohmann::json& j) {
  try {
    sweep::load_plan(write_plan(dir, "bad.json", j));
  } catch (const util::Error& e) {
    return e.what();
  }
  return "";
}

struct Result {
  int code;
  std::string out, err;
};

// run the binary to its end, stdout and stderr captured
Result run(const std::vector<std::string>& args, const std::string& dir) {
  const pid_t pid = test_util::spawn_main(args, dir + "/out.txt", dir + "/err.txt", false);
  int st = 0;
  waitpid(pid, &st, 0);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(dir + "/out.txt"), slurp(dir + "/err.txt")};
}

nlohmann::json point_json(const std::string& sweep_dir, const std::string& point) {
  const std::string text = slurp(sweep_dir + "/runs/" + point + "/point.json");
  REQUIRE_MESSAGE(!text.empty(), point);
  return nlohmann::json::parse(text);
}

// the env_steps column of an eval.csv
std::vector<long long> eval_steps(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  std::vector<long long> steps;
  std::getline(in, line);  // header
  while (std::getline(in, line)) steps.push_back(std::stoll(line.substr(0, line.find(','))));
  return steps;
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// wait until pred() holds or the child ends (then false); a 120 s guard so a bug never hangs
template <typename Pred>
bool wait_until(Pred pred, pid_t pid) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!pred()) {
    int st;
    if (waitpid(pid, &st, WNOHANG) == pid) return false;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(120)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// the tiny 2 presets x 2 seeds grid of the launcher tests
nlohmann::json tiny_grid(const std::string& sweep_dir) {
  return {{"dir", sweep_dir},
          {"base", {{"profile", "tiny"}, {"ckpt_every", 200}, {"eval_every", 1000}}},
          {"grid",
           {{"preset", nlohmann::json::array({"paco", "mt-sac"})},
            {"seed", nlohmann::json::array({1, 2})}}}};
}

}  // namespace

TEST_CASE("sweep plan: points in order, names, every key through the trainer's table") {
  const std::string d = scratch("plan");
  const sweep::Plan plan = sweep::load_plan(write_plan(d, "p.json", tiny_grid(d + "/s")));
  CHECK(plan.dir == d + "/s");
  REQUIRE(plan.points.size() == 4);
  // the preset slowest, the seed fastest, in the plan's value order
  const std::vector<std::string> names = {"paco-s1", "paco-s2", "mt-sac-s1", "mt-sac-s2"};
  for (int i = 0; i < 4; ++i) {
    const sweep::Point& p = plan.points[i];
    CHECK(p.index == i);
    CHECK(p.name == names[i]);
    CHECK(p.method == (i < 2 ? "paco" : "mt-sac"));
    CHECK(p.seed == 1 + i % 2);
    CHECK(p.profile == "tiny");
    CHECK(p.env_steps == 2000);                  // the tiny profile's
    CHECK(p.planned_bytes > 20000u * 84u * 4u);  // at least the tiny replay
  }
  CHECK(!plan.stop_relaunch.enabled);
  // other grid keys join the name (alphabetically, after the preset); base keys do not
  const sweep::Plan k =
      sweep::load_plan(write_plan(d, "k.json",
                                  {{"dir", d + "/k"},
                                   {"base", {{"profile", "tiny"}, {"sac.hidden", 16}}},
                                   {"grid",
                                    {{"sac.K", nlohmann::json::array({3, 8})},
                                     {"preset", nlohmann::json::array({"paco"})},
                                     {"variation", nlohmann::json::array({"fixed"})},
                                     {"seed", nlohmann::json::array({7})}}}}));
  REQUIRE(k.points.size() == 2);
  CHECK(k.points[0].name == "paco-sac.K=3-variation=fixed-s7");
  CHECK(k.points[1].name == "paco-sac.K=8-variation=fixed-s7");
  CHECK(k.points[1].method == "paco-sac.K=8-variation=fixed");
  CHECK(k.points[1].keys["sac.K"] == 8);
  CHECK(k.points[1].keys["sac.hidden"] == 16);
  // the learner's memory plan follows the keys (K = 8 holds more parameter sets than K = 3)
  CHECK(k.points[1].planned_bytes > k.points[0].planned_bytes);
  // what train is run with: preset and profile as flags, every other key as --set, the seed
  const std::vector<std::string> fresh = sweep::train_args(k, k.points[1], 7, false, 3);
  const std::string joined = [&] {
    std::string s;
    for (auto& a : fresh) s += a + " ";
    return s;
  }();
  CHECK(joined == "train --backend mt10 --preset paco --profile tiny --run-dir " + d +
                      "/k/runs/paco-sac.K=8-variation=fixed-s7 --threads 3 --seed 7 --set sac.K=8 "
                      "--set sac.hidden=16 --set variation=fixed ");
  const std::vector<std::string> resume = sweep::train_args(k, k.points[1], 7, true, 2);
  CHECK(resume == std::vector<std::string>{"train", "--resume",
                                           d + "/k/runs/paco-sac.K=8-variation=fixed-s7",
                                           "--threads", "2"});
}

// the plans committed in run/sweeps/ (the results in run/results/ name them) load whole, with
// the grids their READMEs describe
TEST_CASE("sweep plan: the committed plans of run/sweeps/ load") {
  const sweep::Plan grid = sweep::load_plan("run/sweeps/stability_k_small.json");
  CHECK(grid.points.size() == 24);
  CHECK(grid.stop_relaunch.enabled);
  CHECK(grid.stop_relaunch.max_relaunches == 3);
  const sweep::Plan ref = sweep::load_plan("run/sweeps/reference_small.json");
  REQUIRE(ref.points.size() == 3);
  CHECK(ref.points[0].name == "paco-reference-s1");
  const sweep::Plan base = sweep::load_plan("run/sweeps/baselines_no_relaunch_small.json");
  REQUIRE(base.points.size() == 6);
  CHECK(!base.stop_relaunch.enabled);
  CHECK(base.points[3].name == "mh-sac-s1");
  // all three on one base: small profile, 1M env steps, MT10-rand
  for (const sweep::Plan* p : {&grid, &ref, &base}) {
    CHECK(p->points[0].profile == "small");
    CHECK(p->points[0].env_steps == 1000000);
    CHECK(p->points[0].keys["variation"] == "rand");
  }
}

TEST_CASE("sweep plan: a bad plan is one line naming the point, as train words it") {
  const std::string d = scratch("bad");
  auto with_base = [&](const nlohmann::json& base) {
    nlohmann::json j = tiny_grid(d + "/s");
    for (auto it = base.begin(); it != base.end(); ++it) j["base"][it.key()] = *it;
    return j;
  };
  // train's own line for the same value
  const Result t = run({"train", "--profile", "tiny", "--set", "sac.K=0", "--print-config"}, d);
  CHECK(t.code == 2);
  const std::string train_says = t.err.substr(t.err.find("config key"));
  std::string e = plan_error(d, with_base({{"sac.K", 0}}));
  CHECK(e == d + "/bad.json: point paco-s1 (base): " + train_says.substr(0, train_says.size() - 1));
  e = plan_error(d, with_base({{"sac.kk", 3}}));
  CHECK(e.find("point paco-s1 (base): unknown config key 'sac.kk' (did you mean: sac.K") !=
        std::string::npos);
  // a value only one point has: that point is named
  nlohmann::json j = tiny_grid(d + "/s");
  j["grid"]["preset"] = nlohmann::json::array({"paco", "pac0"});
  e = plan_error(d, j);
  CHECK(e.find("point pac0-s1: --preset: config key 'preset' = 'pac0': expected one of paco|") !=
        std::string::npos);
  // keys checked together, as train does (one-hot w needs K = T)
  e = plan_error(d, with_base({{"sac.w_init", "onehot"}}));
  CHECK(e.find("point paco-s1: learner keys (sac.*): config: w_init=onehot needs K = num_tasks") !=
        std::string::npos);
  j = tiny_grid(d + "/s");
  j["grid"]["sac.K"] = nlohmann::json::array({3, 0});
  e = plan_error(d, j);
  CHECK(e.find("point paco-sac.K=0-s1 (grid): config key 'sac.K' = '0'") != std::string::npos);
  // the plan's own shape
  CHECK(plan_error(d, with_base({{"seed", 3}})).find("'seed' is in both base and grid") !=
        std::string::npos);
  CHECK(plan_error(d, with_base({{"threads", 2}})).find("'threads' cannot be set in a plan") !=
        std::string::npos);
  CHECK(plan_error(d, with_base({{"run_dir", "x"}})).find("'run_dir' cannot be set") !=
        std::string::npos);
  j = tiny_grid(d + "/s");
  j["grid"]["seed"] = nlohmann::json::array();
  CHECK(plan_error(d, j).find("grid: 'seed' must be a non-empty list") != std::string::npos);
  j = tiny_grid(d + "/s");
  j["grid"]["seed"] = nlohmann::json::array({1, 1});
  CHECK(plan_error(d, j).find("two points are named paco-s1") != std::string::npos);
  j = tiny_grid(d + "/s");
  j["grids"] = nlohmann::json::object();
  CHECK(plan_error(d, j).find("unknown plan key 'grids'") != std::string::npos);
  j = tiny_grid(d + "/s");
  j.erase("dir");
  CHECK(plan_error(d, j).find("\"dir\" (the sweep folder) is missing") != std::string::npos);
  j = tiny_grid(d + "/s");
  j["stop_relaunch"] = {{"max_relaunches", 2}, {"seed_offset", 2}};
  CHECK(plan_error(d, j).find("seed 2 of point paco-s2 is not below seed_offset 2") !=
        std::string::npos);
  j["stop_relaunch"] = {{"max_relaunches", 0}};
  CHECK(
      plan_error(d, j).find("stop_relaunch.max_relaunches = 0: expected an integer in [1, 100]") !=
      std::string::npos);
  j = tiny_grid(d + "/s");
  j["slurm"] = {{"mem", "4 GB"}};
  CHECK(plan_error(d, j).find("slurm.mem '4 GB'") != std::string::npos);
  j["slurm"] = {{"partition", "a\nb"}};
  CHECK(plan_error(d, j).find("slurm.partition") != std::string::npos);
  j["slurm"] = {{"qos", "x"}};
  CHECK(plan_error(d, j).find("slurm: unknown key 'qos'") != std::string::npos);
  {
    std::ofstream(d + "/broken.json") << "{\"dir\": ";
    std::string m;
    try {
      sweep::load_plan(d + "/broken.json");
    } catch (const util::Error& err) {
      m = err.what();
    }
    CHECK(m.find("broken.json: not valid JSON") != std::string::npos);
  }
  // every message is one line
  for (auto& msg : {e, train_says.substr(0, train_says.size() - 1)})
    CHECK(msg.find('\n') == std::string::npos);
  // through the program: exit code 2 and one line; nothing written
  const std::string bad = write_plan(d, "bad2.json", with_base({{"sac.K", 0}}));
  const Result r = run({"sweep", "--plan", bad}, d);
  CHECK(r.code == 2);
  CHECK(count(r.err, "\n") == 1);
  CHECK(r.err.find("point paco-s1 (base)") != std::string::npos);
  CHECK(!util::file_exists(d + "/s"));
  // a folder that holds another plan is refused
  const std::string good = write_plan(d, "good.json", tiny_grid(d + "/s"));
  REQUIRE(run({"sweep", "--plan", good, "--launcher", "slurm", "--no-submit"}, d).code == 0);
  nlohmann::json other = tiny_grid(d + "/s");
  other["grid"]["seed"] = nlohmann::json::array({1, 2, 3});
  const Result o = run({"sweep", "--plan", write_plan(d, "other.json", other)}, d);
  CHECK(o.code == 2);
  CHECK(o.err.find("holds another plan than") != std::string::npos);
  CHECK(run({"sweep", "--plan", good, "--dir", d + "/s"}, d).code == 2);
  CHECK(run({"sweep", "--dir", d + "/s", "--point", "4"}, d)
            .err.find("--point 4: the plan has points 0 to 3") != std::string::npos);
}

TEST_CASE("sweep slurm: the array script (resources, requeue, signal) without submitting") {
  const std::string d = scratch("slurm");
  nlohmann::json j = tiny_grid(d + "/s");
  j["slurm"] = {{"cpus_per_task", 3},   {"time", "01:30:00"},
                {"partition", "short"}, {"account", "lab"},
                {"signal_s", 120},      {"extra", nlohmann::json::array({"--qos=low"})}};
  const sweep::Plan plan = sweep::load_plan(write_plan(d, "p.json", j));
  CHECK(sweep::array_spec({0, 1, 2, 5, 7, 8}, 0) == "0-2,5,7-8");
  CHECK(sweep::array_spec({3}, 2) == "3%2");
  // the memory: the largest point's learner plan and the process beside it
  const int64_t mib = sweep::element_memory_mib(plan, {0, 1, 2, 3});
  CHECK(plan.points[0].process_bytes ==
        plan.points[0].planned_bytes + sweep::process_overhead_bytes(1));
  CHECK(sweep::process_overhead_bytes(1) == (74u + 66u) << 20);    // the tiny profile's 1 episode
  CHECK(sweep::process_overhead_bytes(50) == (74u + 660u) << 20);  // a wave is at most 10
  CHECK(mib == (int64_t)std::ceil(plan.points[0].process_bytes / 1048576.0 * 1.1));
  const std::string s =
      sweep::sbatch_script(plan, plan.slurm, {1, 2, 3}, "/opt/paco_mt10", "/work");
  for (const std::string& line : std::vector<std::string>{
           "#!/bin/bash\n", "#SBATCH --array=1-3\n", "#SBATCH --cpus-per-task=3\n",
           "#SBATCH --mem=" + std::to_string(sweep::element_memory_mib(plan, {1, 2, 3})) + "M\n",
           "#SBATCH --time=01:30:00\n", "#SBATCH --partition=short\n", "#SBATCH --account=lab\n",
           "#SBATCH --requeue\n", "#SBATCH --signal=B:TERM@120\n", "#SBATCH --open-mode=append\n",
           "#SBATCH --output=" + d + "/s/slurm/%A_%a.out\n", "#SBATCH --chdir=/work\n",
           "#SBATCH --qos=low\n",
           "exec '/opt/paco_mt10' sweep --dir '" + d +
               "/s' --point \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-3}\"\n"})
    CHECK_MESSAGE(s.find(line) != std::string::npos, line);
  // through the program, flags over the plan's values; the folder gets plan.json and the points
  const Result r = run({"sweep", "--plan", d + "/p.json", "--launcher", "slurm", "--no-submit",
                        "--mem", "3G", "--cpus-per-task", "2"},
                       d);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const std::string written = slurp(d + "/s/slurm/sweep.sbatch");
  CHECK(written.find("#SBATCH --mem=3G\n") != std::string::npos);
  CHECK(written.find("#SBATCH --array=0-3\n") != std::string::npos);
  CHECK(written.find("#SBATCH --cpus-per-task=2\n") != std::string::npos);
  CHECK(slurp(d + "/s/plan.json") == slurp(d + "/p.json"));
  CHECK(point_json(d + "/s", "mt-sac-s2")["state"] == "pending");
  CHECK(point_json(d + "/s", "mt-sac-s2")["method"] == "mt-sac");
  CHECK(point_json(d + "/s", "mt-sac-s2")["seeds_tried"] == nlohmann::json::array({2}));
  // sbatch where there is none: one line (PATH without Slurm's commands)
  if (!util::file_exists("/usr/bin/sbatch")) {
    const Result n = run({"sweep", "--dir", d + "/s", "--launcher", "slurm"}, d);
    CHECK(n.code == 2);
    CHECK(n.err.find("sbatch not found") != std::string::npos);
  }
}

TEST_CASE("sweep local: killed in the middle and started again, finished points are not repeated") {
  const std::string d = scratch("local");
  const std::string s = d + "/s";
  const std::string plan = write_plan(d, "p.json", tiny_grid(s));
  const std::vector<std::string> cmd = {"sweep",      "--plan", plan,        "--launcher", "local",
                                        "--parallel", "1",      "--threads", "1"};
  // stopped (SIGTERM to the sweep) while the second point runs, after its first checkpoint
  const pid_t pid = test_util::spawn_main(cmd, d + "/out1.txt", d + "/err1.txt", false);
  const bool caught = wait_until(
      [&] {
        return util::file_exists(s + "/runs/paco-s2/ckpt/latest") &&
               slurp(s + "/runs/paco-s1/point.json").find("\"finished\"") != std::string::npos;
      },
      pid);
  REQUIRE_MESSAGE(caught, (slurp(d + "/out1.txt") + slurp(d + "/err1.txt")));
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 128 + SIGTERM);
  const std::string out1 = slurp(d + "/out1.txt");
  CHECK(out1.find("paco-s1: finished at 2000 env steps") != std::string::npos);
  // the stopped point checkpointed on its way out and waits to be resumed; the others never ran
  const nlohmann::json p2 = point_json(s, "paco-s2");
  CHECK(p2["state"] == "pending");
  CHECK(p2["reason"].get<std::string>().find("stopped by a signal") != std::string::npos);
  const int64_t stopped_at = sweep::checkpoint_steps(s + "/runs/paco-s2");
  CHECK(stopped_at > 0);
  CHECK(stopped_at < 2000);
  CHECK(p2["env_steps"] == stopped_at);
  CHECK(point_json(s, "mt-sac-s1")["state"] == "pending");
  CHECK(!util::file_exists(s + "/runs/mt-sac-s1/config.json"));
  const Result status1 = run({"sweep", "--status", "--dir", s}, d);
  CHECK(status1.code == 0);
  CHECK(status1.out.find("4 points: 1 finished, 3 pending") != std::string::npos);
  CHECK(status1.out.find(util::fmt("paco-s2    pending (resumes at %lld of 2000 env steps)",
                                   (long long)stopped_at)) != std::string::npos);
  const std::string log1 = slurp(s + "/runs/paco-s1/output.log");
  const std::string eval1 = slurp(s + "/runs/paco-s1/eval.csv");

  // the same command again: the finished point is skipped, the stopped one resumed
  const Result r2 = run(cmd, d);
  REQUIRE_MESSAGE(r2.code == 0, (r2.out + r2.err));
  CHECK(r2.out.find("paco-s1: finished at 2000 env steps: skipped") != std::string::npos);
  CHECK(r2.out.find(util::fmt("paco-s2: resuming at %lld env steps", (long long)stopped_at)) !=
        std::string::npos);
  CHECK(r2.out.find("4 finished, 0 failed") != std::string::npos);
  CHECK(slurp(s + "/runs/paco-s1/output.log") == log1);  // not run again
  CHECK(slurp(s + "/runs/paco-s1/eval.csv") == eval1);
  // one resumed attempt (the sweep heads each attempt's part of the log with its command)
  CHECK(count(slurp(s + "/runs/paco-s2/output.log"), "\n[sweep] ") == 1);
  CHECK(count(slurp(s + "/runs/paco-s2/output.log"),
              "train --resume " + s + "/runs/paco-s2 --threads 1\n") == 1);
  CHECK(count(slurp(s + "/runs/paco-s1/output.log"), "[sweep] ") == 1);
  for (const std::string p : {"paco-s1", "paco-s2", "mt-sac-s1", "mt-sac-s2"}) {
    INFO(p);
    const nlohmann::json j = point_json(s, p);
    CHECK(j["state"] == "finished");
    CHECK(j["env_steps"] == 2000);
    CHECK(j["relaunches"] == 0);
    CHECK(j["reason"] == "");
    // one evaluation row per evaluation, none repeated by the resume
    CHECK(eval_steps(s + "/runs/" + p + "/eval.csv") == std::vector<long long>{1000, 2000});
  }
  CHECK(point_json(s, "mt-sac-s2")["seed"] == 2);
  CHECK(nlohmann::json::parse(slurp(s + "/runs/mt-sac-s2/config.json"))["seed"] == 2);
  CHECK(nlohmann::json::parse(slurp(s + "/runs/mt-sac-s2/config.json"))["sac.layout"] == "shared");
  // a third time: nothing to do
  const Result r3 = run(cmd, d);
  CHECK(r3.code == 0);
  CHECK(count(r3.out, ": skipped") == 4);
  const Result status = run({"sweep", "--status", "--dir", s}, d);
  CHECK(status.out.find("4 points: 4 finished") != std::string::npos);
  CHECK(status.out.find("mt-sac-s1  finished at 2000 env steps") != std::string::npos);
}

TEST_CASE(
    "sweep stop-relaunch: a task loss past epsilon relaunches the point with the next seed, at "
    "most R times") {
  const std::string d = scratch("relaunch");
  const std::string s = d + "/s";
  // epsilon 1e-9: every MT-SAC update passes it (its detector is on); PaCo's maskout masks
  // instead and the run goes on (its preset has no detector)
  const nlohmann::json j = {
      {"dir", s},
      {"base",
       {{"profile", "tiny"}, {"env_steps", 400}, {"eval_every", 0}, {"sac.loss_threshold", 1e-9}}},
      {"grid",
       {{"preset", nlohmann::json::array({"mt-sac", "paco"})},
        {"seed", nlohmann::json::array({1})}}},
      {"stop_relaunch", {{"max_relaunches", 2}, {"seed_offset", 100}}}};
  const Result r = run({"sweep", "--plan", write_plan(d, "p.json", j), "--threads", "1"}, d);
  CHECK(r.code == 1);  // a point failed
  const nlohmann::json m = point_json(s, "mt-sac-s1");
  CHECK(m["state"] == "failed");
  CHECK(m["relaunches"] == 2);
  CHECK(m["seed"] == 1);
  CHECK(m["seeds_tried"] == nlohmann::json::array({1, 101, 201}));
  const std::string reason = m["reason"];
  CHECK(reason.find("stop-relaunch: a task loss passed epsilon 1e-09") != std::string::npos);
  CHECK(reason.find("with seed 201") != std::string::npos);
  CHECK(reason.find("after 2 relaunches") != std::string::npos);
  // each discarded try kept aside with its own seed; the last one in the point's folder
  for (int seed : {1, 101}) {
    const std::string t = s + "/discarded/mt-sac-s1-seed" + std::to_string(seed);
    INFO(t);
    CHECK(nlohmann::json::parse(slurp(t + "/config.json"))["seed"] == seed);
    CHECK(nlohmann::json::parse(slurp(t + "/stop_relaunch.json"))["seed"] == seed);
    CHECK(!util::file_exists(t + "/ckpt/latest"));  // ended without a checkpoint
  }
  CHECK(nlohmann::json::parse(slurp(s + "/runs/mt-sac-s1/config.json"))["seed"] == 201);
  CHECK(nlohmann::json::parse(slurp(s + "/runs/mt-sac-s1/config.json"))["stop_relaunch_exit"] ==
        true);
  CHECK(slurp(s + "/runs/mt-sac-s1/output.log").find("stop-relaunch: the loss of") !=
        std::string::npos);
  const nlohmann::json p = point_json(s, "paco-s1");
  CHECK(p["state"] == "finished");
  CHECK(p["relaunches"] == 0);
  CHECK(p["seeds_tried"] == nlohmann::json::array({1}));
  const Result status = run({"sweep", "--status", "--dir", s}, d);
  CHECK(status.out.find("mt-sac-s1  failed: stop-relaunch:") != std::string::npos);
  CHECK(status.out.find("[relaunched 2 x; seeds 1, 101, 201]") != std::string::npos);
  // a failed point stays failed when the sweep runs again, unless asked
  const Result again = run({"sweep", "--dir", s, "--threads", "1"}, d);
  CHECK(again.code == 1);
  CHECK(again.out.find("mt-sac-s1: failed earlier") != std::string::npos);
  // the trainer without stop_relaunch_exit only reports (exit 0 at the end), with it ends (exit 3)
  const std::vector<std::string> train = {"train",
                                          "--preset",
                                          "mt-sac",
                                          "--profile",
                                          "tiny",
                                          "--env-steps",
                                          "300",
                                          "--eval-every",
                                          "0",
                                          "--threads",
                                          "1",
                                          "--set",
                                          "sac.loss_threshold=1e-9"};
  std::vector<std::string> a = train, b = train;
  a.insert(a.end(), {"--run-dir", d + "/a"});
  b.insert(b.end(), {"--run-dir", d + "/b", "--set", "stop_relaunch_exit=true"});
  CHECK(run(a, d).code == 0);
  CHECK(run(b, d).code == 3);
  CHECK(util::file_exists(d + "/b/stop_relaunch.json"));
  CHECK(!util::file_exists(d + "/a/stop_relaunch.json"));
}

TEST_CASE(
    "sweep stop-relaunch: a point whose first try passes epsilon and whose relaunch does not "
    "finishes as the relaunch, counted once") {
  const std::string d = scratch("relaunch_ok");
  const std::string s = d + "/s";
  // a real crossing, no test hook: MT-SAC's task loss J on the tiny profile is set by the seed's
  // initial nets and warm-up data. Measured (--threads 1, every update's J logged with a tiny
  // epsilon): seed 3's first update has a J of 24.1 (reach), while seed 13 stays at or below
  // 14.0 over the 20 updates of a 400-step run. Epsilon 19 is far from both, so seed 3 ends at
  // its first update and its relaunch (3 + 1 x 10) runs to the end.
  const nlohmann::json j = {
      {"dir", s},
      {"base",
       {{"profile", "tiny"}, {"env_steps", 400}, {"eval_every", 0}, {"sac.loss_threshold", 19}}},
      {"grid",
       {{"preset", nlohmann::json::array({"mt-sac"})}, {"seed", nlohmann::json::array({3})}}},
      {"stop_relaunch", {{"max_relaunches", 2}, {"seed_offset", 10}}}};
  const Result r = run({"sweep", "--plan", write_plan(d, "p.json", j), "--threads", "1"}, d);
  REQUIRE_MESSAGE(r.code == 0, (r.out + r.err));
  CHECK(r.out.find("mt-sac-s3: a task loss passed epsilon 19 at 210 env steps with seed 3") !=
        std::string::npos);
  CHECK(r.out.find("relaunch 1 of 2 with seed 13") != std::string::npos);
  CHECK(r.out.find("mt-sac-s3: finished at 400 env steps") != std::string::npos);
  const nlohmann::json m = point_json(s, "mt-sac-s3");
  CHECK(m["state"] == "finished");
  CHECK(m["relaunches"] == 1);
  CHECK(m["seed"] == 3);
  CHECK(m["seeds_tried"] == nlohmann::json::array({3, 13}));
  CHECK(m["env_steps"] == 400);
  CHECK(m["reason"] == "");
  // the finished run folder is the relaunch's: its config, checkpoint and log say seed 13
  const std::string run_dir = s + "/runs/mt-sac-s3";
  const nlohmann::json config = nlohmann::json::parse(slurp(run_dir + "/config.json"));
  CHECK(config["seed"] == 13);
  CHECK(config["stop_relaunch_exit"] == true);
  CHECK(sweep::checkpoint_steps(run_dir) == 400);
  CHECK(eval_steps(run_dir + "/eval.csv") == std::vector<long long>{400});
  CHECK(!util::file_exists(run_dir + "/stop_relaunch.json"));
  const std::string log = slurp(run_dir + "/output.log");
  CHECK(count(log, "\n[sweep] ") + (log.rfind("[sweep] ", 0) == 0) == 1);  // one attempt here
  CHECK(log.find(" --seed 13 ") != std::string::npos);
  CHECK(log.find("stop-relaunch:") == std::string::npos);
  // the first try is kept as it ended: seed 3, its crossing recorded, no checkpoint
  const std::string first = s + "/discarded/mt-sac-s3-seed3";
  CHECK(nlohmann::json::parse(slurp(first + "/config.json"))["seed"] == 3);
  const nlohmann::json crossing = nlohmann::json::parse(slurp(first + "/stop_relaunch.json"));
  CHECK(crossing["seed"] == 3);
  CHECK(crossing["env_steps"] == 210);
  CHECK(crossing["J"]["reach"].get<double>() > 19);
  CHECK(!util::file_exists(first + "/ckpt/latest"));
  CHECK(slurp(first + "/output.log").find(" --seed 3 ") != std::string::npos);
  CHECK(!util::file_exists(s + "/discarded/mt-sac-s3-seed13"));
  // status and summary count the one relaunch
  const Result status = run({"sweep", "--status", "--dir", s}, d);
  CHECK(status.code == 0);
  CHECK(status.out.find("1 points: 1 finished") != std::string::npos);
  CHECK(status.out.find("mt-sac-s3  finished at 400 env steps [relaunched 1 x; seeds 3, 13]") !=
        std::string::npos);
  const Result sum = run({"summarize", s, "--out", d + "/summary"}, d);
  REQUIRE_MESSAGE(sum.code == 0, (sum.out + sum.err));
  const nlohmann::json summary = nlohmann::json::parse(slurp(d + "/summary/summary.json"));
  const nlohmann::json method = summary["methods"]["mt-sac"];
  CHECK(method["runs"] == 1);
  CHECK(method["finished"] == 1);
  CHECK(method["relaunches"] == 1);
  CHECK(summary["methods"].size() == 1);
}

namespace {

// the signal step's first line: it has blocked the signals it waits for
const std::string kListening =
    "[sweep] signal step: listening for the SIGTERM Slurm sends the job's steps\n";

// a stand-in for a Slurm element: a child that waits for signals (SIGTERM ends it, with the
// default action, not doctest's handler); returns once the child is ready
pid_t start_element() {
  int ready[2];
  REQUIRE(pipe(ready) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    signal(SIGTERM, SIG_DFL);
    const char byte = 1;
    if (write(ready[1], &byte, 1) != 1) _exit(1);
    for (;;) pause();
  }
  char byte = 0;
  REQUIRE(read(ready[0], &byte, 1) == 1);
  close(ready[0]);
  close(ready[1]);
  return pid;
}

// wait for pid's end (a 60 s guard: SIGKILL, then false); its wait status in *st
bool reap(pid_t pid, int* st) {
  for (int i = 0; i < 60000; ++i) {
    if (waitpid(pid, st, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  waitpid(pid, st, 0);
  return false;
}

}  // namespace

TEST_CASE("sweep signal step: relays SIGTERM to the element, ends on SIGUSR1 or without it") {
  const std::string d = scratch("relay");
  int st = 0;
  // a signal step for `element`, its stdout in out<n>.txt, started and listening
  auto start_relay = [&](pid_t element, int n) {
    const std::string out = util::fmt("%s/out%d.txt", d.c_str(), n);
    const pid_t relay = test_util::spawn_main({"sweep", "--relay-term-to", std::to_string(element)},
                                              out, util::fmt("%s/err%d.txt", d.c_str(), n), false);
    REQUIRE(wait_until([&] { return slurp(out) == kListening; }, relay));
    return relay;
  };
  // SIGTERM to the signal step (what Slurm sends the job's steps) reaches the element
  {
    const pid_t element = start_element();
    const pid_t relay = start_relay(element, 1);
    kill(relay, SIGTERM);
    REQUIRE(reap(relay, &st));
    CHECK((WIFEXITED(st) && WEXITSTATUS(st) == 0));
    CHECK(slurp(d + "/out1.txt") ==
          kListening +
              util::fmt("[sweep] signal step: SIGTERM to the job's steps: relayed to the element "
                        "(pid %d)\n",
                        (int)element));
    REQUIRE(reap(element, &st));
    CHECK((WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM));
  }
  // SIGUSR1 (the element's "done", forwarded by srun) ends it quietly; the element is untouched
  {
    const pid_t element = start_element();
    const pid_t relay = start_relay(element, 2);
    kill(relay, SIGUSR1);
    REQUIRE(reap(relay, &st));
    CHECK((WIFEXITED(st) && WEXITSTATUS(st) == 0));
    CHECK(slurp(d + "/out2.txt") == kListening);
    CHECK(waitpid(element, &st, WNOHANG) == 0);  // still running
    kill(element, SIGKILL);
    waitpid(element, &st, 0);
  }
  // the element gone (ended and reaped): the signal step ends by itself
  {
    const pid_t element = start_element();
    const pid_t relay = start_relay(element, 3);
    kill(element, SIGKILL);
    waitpid(element, &st, 0);
    REQUIRE(reap(relay, &st));
    CHECK((WIFEXITED(st) && WEXITSTATUS(st) == 0));
    CHECK(slurp(d + "/out3.txt") == kListening);
  }
  // a pid that cannot be an element's: one line
  std::string out;
  CHECK(test_util::run_cli("sweep --relay-term-to 1", &out) != 0);
  CHECK(test_util::one_line_error(out));
  CHECK(out.find("--relay-term-to 1: expected the pid of a sweep element") != std::string::npos);
  CHECK(test_util::run_cli("sweep --relay-term-to x", &out) != 0);
  CHECK(test_util::one_line_error(out));
}
