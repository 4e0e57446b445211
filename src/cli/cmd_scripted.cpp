// ./paco_mt10 scripted: run each task's scripted expert on a benchmark (--benchmark, default MT10)
// with random goals and report success per task; with --align, also replay our scene's expert
// actions on the genuine scene and report how far the hand (obs[0:3]) drifts apart.
#include <cxxopts.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "run/checkpoint.h"
#include "cli/commands.h"
#include "train/eval.h"
#include "env/benchmark.h"
#include "env/registry.h"
#include "env/task_vectors.h"
#include "env/vec_env.h"
#include "util/error.h"
#include "util/fs.h"
#include "util/stats.h"

namespace app {

namespace {

struct ScriptedResult {
  double success = 0;
  double mean_first_success_step = -1;  // over successful episodes; -1 if none
};

// all the benchmark's tasks at once, one instance each, `episodes` episodes in lockstep
std::vector<ScriptedResult> run_experts(const env::Benchmark& bench, const std::string& assets,
                                        uint64_t seed, int episodes, int max_steps, int threads) {
  env::VecEnvConfig cfg;
  cfg.benchmark = bench;
  cfg.assets = assets;
  cfg.seed = seed;
  cfg.max_steps = max_steps;
  cfg.variation = env::Variation::mt10_rand;
  cfg.threads = threads;
  env::VecEnv venv(cfg);
  int n = venv.size();
  std::vector<float> act((size_t)n * 4);  // (N, 4)
  std::vector<int> succ(n, 0), done(n, 0);
  std::vector<double> first_sum(n, 0);
  // every instance ends an episode on the same step (time limit; no divergence expected)
  while (*std::min_element(done.begin(), done.end()) < episodes) {
    for (int i = 0; i < n; ++i) {
      double a[4];
      venv.instance(i).task().expert(venv.obs_double(i), a);
      for (int k = 0; k < 4; ++k) act[(size_t)i * 4 + k] = (float)a[k];
    }
    venv.step(act.data());
    for (int i = 0; i < n; ++i) {
      if (!venv.episode_done()[i] || done[i] >= episodes) continue;
      ++done[i];
      if (venv.episode_success()[i]) {
        ++succ[i];
        first_sum[i] += venv.first_success_step()[i];
      }
    }
  }
  std::vector<ScriptedResult> out(n);
  for (int i = 0; i < n; ++i) {
    out[i].success = (double)succ[i] / episodes;
    if (succ[i] > 0) out[i].mean_first_success_step = first_sum[i] / succ[i];
    if (venv.stats(i).divergences > 0)
      std::printf("  note: %s had %llu divergence resets\n", venv.task_name(i).c_str(),
                  (unsigned long long)venv.stats(i).divergences);
  }
  return out;
}

struct AlignResult {
  double max_dev = 0;   // largest |hand_ours - hand_genuine| over all steps and episodes
  double mean_dev = 0;  // mean over steps
  std::vector<double> episode_max;  // (episodes) each episode's largest deviation
};

// the align goal: the hand within 1 cm of the genuine one at every step of an episode
constexpr double kAlignGoalM = 0.01;

// one task's pair of scenes for the align check: ours and the genuine one
struct AlignPair {
  int task = 0;  // position in the benchmark (its rows of the goal vectors)
  std::string name;
  std::unique_ptr<env::SawyerEnv> ours, genuine;
};

AlignPair make_align_pair(int task, const std::string& name, const std::string& assets) {
  auto make = [&](const std::string& dir) {
    std::unique_ptr<env::Task> t = env::make_task(name);
    std::string path = env::scene_path(*t, dir);
    return std::make_unique<env::SawyerEnv>(std::move(t), env::load_model(path), path);
  };
  AlignPair p;
  p.task = task;
  p.name = name;
  p.ours = make("");
  p.genuine = make(assets);
  return p;
}

// expert actions on our scene, replayed open loop on the genuine scene, same task vectors
// trace (optional): one CSV row per step: task, episode, step, our hand, genuine hand, mocap
AlignResult align_task(AlignPair& pair, const std::vector<double>& vecs, int episodes,
                       int max_steps, std::string* trace) {
  env::SawyerEnv& ours = *pair.ours;
  env::SawyerEnv& genuine = *pair.genuine;
  AlignResult r;
  r.episode_max.assign(episodes, 0.0);
  double sum = 0;
  long count = 0;
  char row[256];
  for (int ep = 0; ep < episodes; ++ep) {
    const double* v = &vecs[((size_t)pair.task * env::kGoalsPerTask + ep % env::kGoalsPerTask) * 6];
    double oa[39], og[39], a[4];
    env::StepInfo ia, ig;
    ours.reset(v, oa);
    genuine.reset(v, og);
    for (int s = 0; s < max_steps; ++s) {
      ours.task().expert(oa, a);
      ours.step(a, oa, &ia);
      genuine.step(a, og, &ig);
      double dx = oa[0] - og[0], dy = oa[1] - og[1], dz = oa[2] - og[2];
      double dev = std::sqrt(dx * dx + dy * dy + dz * dz);
      r.episode_max[ep] = std::max(r.episode_max[ep], dev);
      sum += dev;
      if (trace) {
        const double* mp = ours.sim().d->mocap_pos + 3 * ours.sim().ids.mocap;
        int n = std::snprintf(row, sizeof(row),
                              "%s,%d,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n",
                              pair.name.c_str(), ep, s, oa[0], oa[1], oa[2], og[0], og[1], og[2],
                              mp[0], mp[1], mp[2]);
        trace->append(row, (size_t)std::max(0, std::min(n, (int)sizeof(row) - 1)));
      }
      ++count;
    }
  }
  r.mean_dev = count ? sum / count : 0;
  for (double m : r.episode_max) r.max_dev = std::max(r.max_dev, m);
  return r;
}

}  // namespace

int cmd_scripted(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 scripted", "scripted experts on a benchmark, random goals");
  opts.add_options()("benchmark", "mt10, mt50, mt1:<task> or a comma list of task names",
                     cxxopts::value<std::string>()->default_value("mt10"))(
      "episodes", "episodes per task", cxxopts::value<int>()->default_value("50"))(
      "json", "write the results to this JSON file", cxxopts::value<std::string>())(
      "assets", "Meta-World V2 assets dir (genuine scenes); default: our scenes",
      cxxopts::value<std::string>()->default_value(""))(
      "seed", "root seed", cxxopts::value<uint64_t>()->default_value("0"))(
      "max-steps", "episode length", cxxopts::value<int>()->default_value("150"))(
      "threads", "OpenMP threads", cxxopts::value<int>()->default_value("1"))(
      "align",
      "replay our experts' actions on the genuine scenes (needs --assets) and report "
      "the hand deviation")("trace",
                            "with --align: write every step's hands and mocap to this CSV file",
                            cxxopts::value<std::string>())("h,help", "this help");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("scripted: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("scripted: unexpected argument '%s'", a.unmatched()[0].c_str());
  // a bad --json path fails now, not after the measurement
  if (a.count("json")) util::check_output_path(a["json"].as<std::string>(), "scripted");
  if (a.count("trace") && !a.count("align"))
    util::fail("scripted: --trace writes the steps of --align; add --align --assets DIR");
  int episodes = a["episodes"].as<int>();
  const int threads = a["threads"].as<int>();
  if (threads < 1 || threads > 1024)
    util::fail("scripted: --threads must be in 1..1024 (got %d)", threads);
  int max_steps = a["max-steps"].as<int>();
  std::string assets = a["assets"].as<std::string>();
  if (episodes < 1) util::fail("scripted: --episodes must be >= 1 (got %d)", episodes);
  if (max_steps < 1 || max_steps > 500)
    util::fail("scripted: --max-steps must be in 1..500 (got %d)", max_steps);
  const env::Benchmark bench = env::Benchmark::parse(a["benchmark"].as<std::string>());
  const std::vector<std::string> missing = bench.unavailable();
  if (!missing.empty())
    util::fail("scripted: %zu task(s) of benchmark '%s' are not implemented in this build (%s%s)",
               missing.size(), bench.text().c_str(), missing[0].c_str(),
               missing.size() > 1 ? ", ..." : "");
  const std::vector<std::string>& tasks = bench.tasks();

  nlohmann::json out;
  out["episodes"] = episodes;
  out["assets"] = assets.empty() ? "ours" : assets;
  out["max_steps"] = max_steps;
  out["seed"] = a["seed"].as<uint64_t>();
  out["benchmark"] = bench.text();

  if (a.count("align")) {
    // align mode: hand deviation between our scene and the genuine one under the same actions
    if (assets.empty()) util::fail("scripted: --align needs --assets DIR (the genuine scenes)");
    double worst = 0;
    long all_within = 0;  // episodes of all tasks that meet the 1 cm goal
    std::FILE* trace = nullptr;
    if (a.count("trace")) {
      const std::string tp = a["trace"].as<std::string>();
      trace = std::fopen(tp.c_str(), "w");
      if (!trace) util::fail("scripted: cannot write --trace file %s", tp.c_str());
      std::fprintf(trace,
                   "task,episode,step,ours_x,ours_y,ours_z,genuine_x,genuine_y,genuine_z,"
                   "mocap_x,mocap_y,mocap_z\n");
    }
    std::printf("align: our expert's actions replayed on %s, %d episodes x %d steps\n",
                assets.c_str(), episodes, max_steps);
    // both scenes of every task loaded first (a bad file fails here, on this thread), then the
    // tasks simulated in parallel (--threads), each on its own pair: the same numbers on any
    // thread count; results and trace rows in task order
    const int n = (int)tasks.size();
    std::vector<AlignPair> pairs;
    for (int t = 0; t < n; ++t) pairs.push_back(make_align_pair(t, tasks[t], assets));
    const std::vector<double> vecs = bench.task_vectors();
    std::vector<AlignResult> res(n);
    std::vector<std::string> rows(trace ? n : 0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int i = 0; i < n; ++i)
      res[i] = align_task(pairs[i], vecs, episodes, max_steps, trace ? &rows[i] : nullptr);
    for (int i = 0; i < n; ++i) {
      const char* name = tasks[i].c_str();
      // episodes that meet the goal at every step, and the median episode's worst step
      const std::vector<double>& em = res[i].episode_max;
      const long within =
          std::count_if(em.begin(), em.end(), [](double m) { return m < kAlignGoalM; });
      const double median = util::median(em);
      std::printf(
          "  %-22s max hand deviation %.4f m  mean %.4f m  episodes within 1 cm %ld/%d"
          "  median episode's max %.4f m\n",
          name, res[i].max_dev, res[i].mean_dev, within, episodes, median);
      out["align"][name] = {{"max_hand_dev_m", res[i].max_dev},
                            {"mean_hand_dev_m", res[i].mean_dev},
                            {"episode_max_hand_dev_m", em},
                            {"episodes_within_1cm", within},
                            {"median_episode_max_hand_dev_m", median}};
      worst = std::max(worst, res[i].max_dev);
      all_within += within;
      if (trace && std::fwrite(rows[i].data(), 1, rows[i].size(), trace) != rows[i].size())
        util::fail("scripted: writing the --trace file failed");
    }
    if (trace && std::fclose(trace) != 0) util::fail("scripted: writing the --trace file failed");
    std::printf("  largest deviation %.4f m (target < %.2f); episodes within 1 cm %ld/%d\n", worst,
                kAlignGoalM, all_within, n * episodes);
    out["align_max_hand_dev_m"] = worst;
    out["align_episodes_within_1cm"] = all_within;
  } else {
    std::vector<ScriptedResult> res =
        run_experts(bench, assets, a["seed"].as<uint64_t>(), episodes, max_steps, threads);
    std::printf("scripted experts, %s (goals of %s), %d episodes x %d steps, scenes: %s\n",
                bench.text().c_str(), bench.goals_text().c_str(), episodes, max_steps,
                assets.empty() ? "ours" : assets.c_str());
    for (size_t i = 0; i < tasks.size(); ++i) {
      const char* name = tasks[i].c_str();
      std::printf("  %-22s success %.2f  mean first-success step %.1f\n", name, res[i].success,
                  res[i].mean_first_success_step);
      nlohmann::json j;
      j["success"] = res[i].success;
      if (res[i].mean_first_success_step >= 0)
        j["mean_first_success_step"] = res[i].mean_first_success_step;
      else
        j["mean_first_success_step"] = nullptr;
      out["tasks"][name] = j;
    }
  }

  if (a.count("json")) {
    const std::string path = a["json"].as<std::string>(), text = out.dump(2) + "\n";
    util::write_file_atomic(path, text.data(), text.size());
  }
  return 0;
}

}  // namespace app
