// ./paco_mt10 bench env: env-steps/s of the VecEnv (one instance per available task) at 1 and 2
// threads, and the raw mj_step-only bound of the same instances (5 mj_steps per env step),
// measured in the same run.
#include <omp.h>

#include <chrono>
#include <cxxopts.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/checkpoint.h"
#include "app/commands.h"
#include "env/registry.h"
#include "env/vec_env.h"
#include "util/error.h"
#include "util/rng.h"

namespace app {

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// VecEnv steps with uniform random actions; returns env-steps/s
double time_vec_env(env::VecEnv& venv, int steps, util::Rng& rng) {
  int n = venv.size();
  std::vector<float> act((size_t)steps * n * 4);  // (steps, N, 4), drawn before timing
  for (auto& x : act) x = (float)rng.uniform(-1, 1);
  double t0 = now_s();
  for (int s = 0; s < steps; ++s) venv.step(act.data() + (size_t)s * n * 4);
  return (double)steps * n / (now_s() - t0);
}

// only mj_step (5 per env step) on the same instances; returns env-steps/s
double time_raw(env::VecEnv& venv, int steps, int threads) {
  int n = venv.size();
  double t0 = now_s();
  for (int s = 0; s < steps; ++s) {
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int i = 0; i < n; ++i) {
      env::Sim& sim = venv.instance(i).sim();
      for (int k = 0; k < env::SawyerEnv::kFrameSkip; ++k) mj_step(sim.m, sim.d);
    }
  }
  return (double)steps * n / (now_s() - t0);
}

}  // namespace

int bench_env(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 bench env", "VecEnv throughput vs the raw mj_step bound");
  opts.add_options()("json", "write results here", cxxopts::value<std::string>())(
      "steps", "vector steps per measurement", cxxopts::value<int>()->default_value("2000"))(
      "assets", "genuine Meta-World assets dir (default: our scenes)",
      cxxopts::value<std::string>()->default_value(""))("h,help", "this help");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("bench env: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("bench env: unexpected argument '%s'", a.unmatched()[0].c_str());
  // a bad --json path fails now, not after the measurement
  if (a.count("json")) check_output_path(a["json"].as<std::string>(), "bench env");
  int steps = a["steps"].as<int>();
  if (steps < 10) util::fail("bench env: --steps must be >= 10 (got %d)", steps);

  env::VecEnvConfig cfg;
  cfg.assets = a["assets"].as<std::string>();
  cfg.seed = 1;
  env::VecEnv venv(cfg);
  nlohmann::json out;
  for (int t : env::available_tasks()) out["tasks"].push_back(env::kMT10Names[t]);
  out["instances"] = venv.size();
  out["steps_per_measurement"] = steps;
  out["assets"] = cfg.assets.empty() ? "ours" : cfg.assets;
  std::printf("bench env: %d instances (%s), %d vector steps per measurement\n", venv.size(),
              cfg.assets.empty() ? "our scenes" : cfg.assets.c_str(), steps);

  util::Rng rng = util::Rng::stream(1, "bench_env");
  for (int threads : {1, 2}) {
    venv.set_threads(threads);
    // warm up, then env and raw on the same instances, back to back
    time_vec_env(venv, steps / 10, rng);
    double env_sps = time_vec_env(venv, steps, rng);
    double raw_sps = time_raw(venv, steps, threads);
    venv.reset_all();
    std::printf("  threads %d: %.0f env-steps/s, raw mj_step bound %.0f env-steps/s (%.2f)\n",
                threads, env_sps, raw_sps, env_sps / raw_sps);
    out["results"].push_back({{"threads", threads},
                              {"env_steps_per_s", env_sps},
                              {"raw_bound_env_steps_per_s", raw_sps},
                              {"fraction_of_raw", env_sps / raw_sps}});
  }
  if (a.count("json")) {
    const std::string path = a["json"].as<std::string>(), text = out.dump(2) + "\n";
    write_file_atomic(path, text.data(), text.size());
  }
  return 0;
}

}  // namespace app
