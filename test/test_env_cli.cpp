// Tests of the env subcommands through the built binary: scripted's JSON interface and its
// one-line errors.
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "env/registry.h"
#include "genuine_assets.h"
#include "scratch.h"
#include "util/stats.h"

namespace {

// run the main binary with arguments; returns the exit code, stderr+stdout in *out
int run(const std::string& args, std::string* out) {
  std::string cmd = std::string(PACO_MAIN_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  out->clear();
  while (size_t n = fread(buf, 1, sizeof(buf), p)) out->append(buf, n);
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// run the main binary with arguments that end in "--json PATH" and read the JSON it wrote (the
// file is removed before and after)
nlohmann::json run_json(const std::string& args, const std::string& path) {
  std::string out;
  std::remove(path.c_str());
  REQUIRE(run(args + " --json " + path, &out) == 0);
  std::ifstream f(path);
  REQUIRE(f.good());
  nlohmann::json j = nlohmann::json::parse(f);
  std::remove(path.c_str());
  return j;
}

using test_util::genuine_assets;

// a path in this binary's scratch folder (unique per process, removed at exit)
std::string scratch(const std::string& name) {
  static const std::string dir = test_util::scratch_dir("paco_test_env_cli", "files");
  return dir + "/" + name;
}

}  // namespace

TEST_CASE("scripted --episodes N --json FILE writes the per-task success JSON") {
  nlohmann::json j = run_json("scripted --episodes 2 --max-steps 120", scratch("scripted.json"));
  CHECK(j["episodes"] == 2);
  CHECK(j["assets"] == "ours");
  for (int t : env::available_tasks()) {
    const auto& r = j["tasks"][env::kMT10Names[t]];
    REQUIRE(r.is_object());
    CHECK(r["success"].get<double>() >= 0.0);
    CHECK(r["success"].get<double>() <= 1.0);
    CHECK(r.contains("mean_first_success_step"));
  }
}

TEST_CASE("scripted --benchmark: the listed tasks only, in the JSON's shape; bad names exit 2") {
  nlohmann::json j = run_json("scripted --benchmark reach,push --episodes 1 --max-steps 100",
                              scratch("scripted_bench.json"));
  CHECK(j["benchmark"] == "reach,push");
  REQUIRE(j["tasks"].size() == 2);
  CHECK(j["tasks"].contains("reach"));
  CHECK(j["tasks"].contains("push"));
  CHECK(j["tasks"]["reach"]["success"].get<double>() >= 0.0);
  std::string out;
  CHECK(run("scripted --episodes 1 --benchmark mt1:reahc", &out) == 2);
  CHECK(out.find("did you mean: reach") != std::string::npos);
  CHECK(out.find('\n') == out.size() - 1);
  CHECK(run("scripted --episodes 1 --benchmark push,reach,push", &out) == 2);
  CHECK(out.find("listed twice") != std::string::npos);
}

TEST_CASE("tasks --benchmark B --vectors F writes the spec's CSV format (mt50: the spec's bytes)") {
  const std::string path = scratch("tasks_vectors.csv");
  std::string out;
  std::remove(path.c_str());
  REQUIRE(run("tasks --benchmark mt50 --vectors " + path, &out) == 0);
  CHECK(out.find("benchmark mt50: 50 task(s), goals of MT50(seed=0)") != std::string::npos);
  std::ifstream got_f(path, std::ios::binary);
  REQUIRE(got_f.good());
  std::stringstream got;
  got << got_f.rdbuf();
  const std::string spec = std::string(PACO_SOURCE_DIR) + "/../shared/spec";
  std::ifstream want_f(spec + "/mt50_seed0_task_vectors.csv", std::ios::binary);
  if (want_f.good()) {
    std::stringstream want;
    want << want_f.rdbuf();
    CHECK(got.str() == want.str());
  } else {
    MESSAGE("skipped the byte comparison: " << spec << " is absent");
  }
  // a list: its header and 50 rows per task in the given order
  REQUIRE(run("tasks --benchmark door-open,reach --vectors " + path, &out) == 0);
  std::ifstream list_f(path);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(list_f, line)) lines.push_back(line);
  REQUIRE(lines.size() == 101u);
  CHECK(lines[0] == "env,index,v0,v1,v2,v3,v4,v5");
  CHECK(lines[1].rfind("door-open-v2,0,", 0) == 0);
  CHECK(lines[1].size() > 3);
  CHECK(lines[1].substr(lines[1].size() - 3) == ",,,");
  CHECK(lines[51].rfind("reach-v2,0,", 0) == 0);
  std::remove(path.c_str());
  // bad input: one line, exit 2
  CHECK(run("tasks --benchmark mt51", &out) == 2);
  CHECK(out.find("mt50") != std::string::npos);
  CHECK(out.find('\n') == out.size() - 1);
  CHECK(run("tasks --vectors /nonexistent_dir_paco/v.csv", &out) == 2);
  CHECK(out.find("/nonexistent_dir_paco") != std::string::npos);
}

TEST_CASE("bench env --json FILE writes both thread counts, their rounds and the raw bound") {
  nlohmann::json j = run_json("bench env --steps 10 --rounds 3", scratch("bench_env.json"));
  CHECK(j["rounds"] == 3);
  CHECK(j["assets"] == "ours");
  REQUIRE(j["results"].size() == 2);
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json& r = j["results"][i];
    CHECK(r["threads"] == i + 1);
    CHECK(r["env_steps_per_s"].get<double>() > 0.0);
    CHECK(r["raw_bound_env_steps_per_s"].get<double>() > 0.0);
    CHECK(r["env_steps_per_s_rounds"].size() == 3);
    CHECK(r["raw_bound_env_steps_per_s_rounds"].size() == 3);
  }
  CHECK(j["speedup_2_threads"].get<double>() > 0.0);
  std::string out;
  CHECK(run("bench env --rounds 0", &out) == 2);
  CHECK(out.find("--rounds") != std::string::npos);
}

TEST_CASE(
    "bench env --benchmark B --copies C: the instances, the split comparison, the cost table") {
  nlohmann::json j =
      run_json("bench env --benchmark reach,push --copies 2 --steps 10 --rounds 2",
               "/tmp/paco_test_bench_env_list_" + std::to_string(getpid()) + ".json");
  CHECK(j["benchmark"] == "reach,push");
  CHECK(j["instances"] == 4);
  CHECK(j["copies"] == 2);
  CHECK(j["schedule"] == "balanced");
  REQUIRE(j["results"].size() == 2);
  const nlohmann::json& two = j["results"][1];
  CHECK(two["round_robin_env_steps_per_s_rounds"].size() == 2);
  CHECK(two["balanced_vs_round_robin"].get<double>() > 0.0);
  // one row per task, costliest first, each relative to the mean instance
  REQUIRE(j["task_costs"].size() == 2);
  double mean_rel = 0;
  for (const auto& row : j["task_costs"]) {
    CHECK(row["env_step_us"].get<double>() > 0.0);
    CHECK(row["raw_step_us"].get<double>() > 0.0);
    CHECK(row["mj_step_us"].get<double>() == doctest::Approx(row["raw_step_us"].get<double>() / 5));
    mean_rel += row["relative_to_mean"].get<double>() / 2;
  }
  CHECK(mean_rel == doctest::Approx(1.0));
  CHECK(j["task_costs"][0]["env_step_us"].get<double>() >=
        j["task_costs"][1]["env_step_us"].get<double>());
  const double rr = j["cost_summary"]["round_robin_balance_2_threads"].get<double>();
  CHECK(rr > 0.0);
  CHECK(rr <= 1.0);
  CHECK(j["cost_summary"]["costliest_first_balance_2_threads"].get<double>() <= 1.0);
  std::string out;
  CHECK(run("bench env --copies 0", &out) == 2);
  CHECK(out.find("--copies") != std::string::npos);
  CHECK(run("bench env --benchmark mt1:reahc", &out) == 2);
  CHECK(out.find("reach") != std::string::npos);
  CHECK(out.find('\n') == out.size() - 1);
}

TEST_CASE("scripted: bad flags and missing assets give one-line errors and exit 2") {
  std::string out;
  CHECK(run("scripted --episodes 0", &out) == 2);
  CHECK(out.find("--episodes") != std::string::npos);
  CHECK(run("scripted --episodes 1 --assets /nonexistent_assets_dir", &out) == 2);
  CHECK(out.find("/nonexistent_assets_dir") != std::string::npos);
  CHECK(out.find('\n') == out.size() - 1);
  CHECK(run("scripted --align --episodes 1", &out) == 2);
  CHECK(run("scripted --max-steps 900", &out) == 2);
  // --trace belongs to --align, and an unwritable trace path fails before any simulation
  CHECK(run("scripted --episodes 1 --trace " + scratch("trace_unused.csv"), &out) == 2);
  CHECK(out.find("--trace") != std::string::npos);
  const std::string bad_trace = "--trace /nonexistent_dir/t.csv";
  CHECK(run("scripted --align --episodes 1 --assets /tmp " + bad_trace, &out) == 2);
  CHECK(out.find("/nonexistent_dir/t.csv") != std::string::npos);
  CHECK(run("scripted --episodes 1 --threads 0", &out) == 2);
  CHECK(out.find("--threads") != std::string::npos);
  CHECK(out.find('\n') == out.size() - 1);
}

TEST_CASE("bench update --json FILE: the issue's shape, plus the FMA peak of the same run") {
  nlohmann::json j = run_json("bench update --updates 1 --warmup 0 --presets mt-sac --threads 1",
                              scratch("bench_update.json"));
  REQUIRE(j["results"].size() == 1);
  const nlohmann::json& r = j["results"][0];
  CHECK(r["preset"] == "mt-sac");
  CHECK(r["threads"] == 1);
  CHECK(j["benchmark"] == "mt10");
  CHECK(r["K"] == 1);
  CHECK(r["batch_rows"] == 1280);
  for (const char* key :
       {"updates_per_s", "gemm_gflop_per_update", "achieved_gflops", "sgemm_probe_gflops",
        "peak_rss_mb", "fma_peak_gflops", "cpu_ms_per_update", "fraction_of_fma_peak_cpu_time"}) {
    CAPTURE(key);
    CHECK(r[key].get<double>() > 0);
  }
  for (const char* phase : {"compose", "critic", "actor", "alpha", "target", "reset"})
    CHECK(r["phases_ms"].contains(phase));
  // the derived figures are what they say
  const double peak = r["fma_peak_gflops"].get<double>();
  CHECK(r["fraction_of_fma_peak"].get<double>() ==
        doctest::Approx(r["achieved_gflops"].get<double>() / peak));
  CHECK(r["updates_per_s_bound_at_fma_peak"].get<double>() ==
        doctest::Approx(peak / r["gemm_gflop_per_update"].get<double>()));
}

TEST_CASE("a --json path that cannot be written fails at once, before any measurement") {
  std::string out;
  // each command: exit 2, one line naming the path, and none of the command's own output
  for (const char* cmd : {"scripted --episodes 1", "bench env --steps 10",
                          "bench update --updates 1", "bench train --env-steps 10"}) {
    CAPTURE(cmd);
    CHECK(run(std::string(cmd) + " --json /nonexistent_dir_paco/x.json", &out) == 2);
    CHECK(out.find("/nonexistent_dir_paco") != std::string::npos);
    CHECK(out.find("does not exist") != std::string::npos);
    CHECK(out.find('\n') == out.size() - 1);
  }
  // a folder given as the file
  CHECK(run("bench env --steps 10 --json /tmp", &out) == 2);
  CHECK(out.find("is a folder") != std::string::npos);
  CHECK(out.find('\n') == out.size() - 1);
  // stray arguments are refused too
  CHECK(run("bench env stray", &out) == 2);
  CHECK(out.find("stray") != std::string::npos);
  CHECK(run("scripted stray", &out) == 2);
  CHECK(out.find("stray") != std::string::npos);
}

TEST_CASE("scripted --align: the calibrated hand follows the genuine arm on every task") {
  const std::string assets = genuine_assets();
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  const std::string trace = scratch("align_trace.csv");
  std::remove(trace.c_str());
  nlohmann::json j =
      run_json("scripted --align --episodes 5 --trace " + trace + " --assets " + assets,
               scratch("align.json"));
  // the trace: a header and one row per task, episode and step, whose hands give the JSON's
  // worst deviation per task
  std::map<std::string, double> trace_max;
  std::map<std::string, std::vector<double>> trace_episode_max;  // task -> (5) per episode
  {
    std::ifstream f(trace);
    REQUIRE(f.good());
    std::string line;
    REQUIRE(std::getline(f, line));
    CHECK(line.rfind("task,episode,step,ours_x", 0) == 0);
    long rows = 0;
    while (std::getline(f, line)) {
      std::stringstream ss(line);
      std::string task, cell;
      std::getline(ss, task, ',');
      std::vector<double> v;
      while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
      REQUIRE(v.size() == 11);
      double dx = v[2] - v[5], dy = v[3] - v[6], dz = v[4] - v[7];
      const double dev = std::sqrt(dx * dx + dy * dy + dz * dz);
      trace_max[task] = std::max(trace_max[task], dev);
      std::vector<double>& em = trace_episode_max[task];
      if (em.size() <= (size_t)v[0]) em.resize((size_t)v[0] + 1, 0.0);
      em[(size_t)v[0]] = std::max(em[(size_t)v[0]], dev);
      ++rows;
    }
    CHECK(rows == (long)env::available_tasks().size() * 5 * 150);
  }
  std::remove(trace.c_str());
  // worst step and mean over 5 episodes; before the calibration (free 1 kg hand, no reach
  // limit) the worst were reach 5.1, push 7.4, pick-place 6.8, door 12, drawer-open 6.3,
  // drawer-close 8.5, button 8.5 cm; with the 11 cm tall gripper base the means were door-open
  // 1.9 and drawer-open 1.6 cm; before the window experts stopped at the goal the windows
  // were 10-11 cm worst
  long all_within = 0;
  for (int t : env::available_tasks()) {
    const std::string name = env::kMT10Names[t];
    CAPTURE(name);
    double dev = j["align"][name]["max_hand_dev_m"].get<double>();
    double mean = j["align"][name]["mean_hand_dev_m"].get<double>();
    CHECK(dev > 0.0);
    CHECK(dev < 0.045);
    CHECK(std::fabs(trace_max[name] - dev) < 1e-4);  // the trace prints 5 decimals
    CHECK(mean < 0.012);
    // each episode's worst step as the trace has it; the goal counted over those; the median
    const std::vector<double> em = j["align"][name]["episode_max_hand_dev_m"];
    REQUIRE(em.size() == 5);
    REQUIRE(trace_episode_max[name].size() == 5);
    long within = 0;
    for (int e = 0; e < 5; ++e) {
      CHECK(std::fabs(trace_episode_max[name][e] - em[e]) < 1e-4);
      within += em[e] < 0.01;
    }
    CHECK(*std::max_element(em.begin(), em.end()) == dev);
    CHECK(j["align"][name]["episodes_within_1cm"].get<long>() == within);
    all_within += within;
    std::vector<double> sorted = em;
    std::sort(sorted.begin(), sorted.end());
    CHECK(j["align"][name]["median_episode_max_hand_dev_m"].get<double>() == sorted[2]);
  }
  CHECK(j["align_episodes_within_1cm"].get<long>() == all_within);
}

TEST_CASE("scripted --align: the same deviations and trace on 1 and 2 threads") {
  const std::string assets = genuine_assets();
  if (assets.empty()) {
    MESSAGE("skipped: the genuine Meta-World V2 scenes are absent");
    return;
  }
  auto slurp = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    REQUIRE(f.good());
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  std::string trace[2];
  nlohmann::json j[2];
  for (int i = 0; i < 2; ++i) {
    const std::string tp = scratch("align_threads_" + std::to_string(i + 1) + ".csv");
    j[i] = run_json("scripted --align --episodes 1 --max-steps 60 --threads " +
                        std::to_string(i + 1) + " --trace " + tp + " --assets " + assets,
                    scratch("align_threads.json"));
    trace[i] = slurp(tp);
    std::remove(tp.c_str());
  }
  CHECK(j[0]["align"] == j[1]["align"]);
  CHECK(trace[0].size() > 1000);
  CHECK(trace[0] == trace[1]);
}
