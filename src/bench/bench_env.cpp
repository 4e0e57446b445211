// ./paco_mt10 bench env: env-steps/s of the VecEnv (one instance per available task) at 1 and 2
// threads, and the raw mj_step-only bound of the same instances (5 mj_steps per env step),
// measured in the same run (the same kind of random actions, no observation, reward or reset).
// The four measurements are interleaved over several rounds and the medians reported, so a drift
// of the shared machine's speed hits all four alike.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cxxopts.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run/checkpoint.h"
#include "cli/commands.h"
#include "bench/peers.h"
#include "env/registry.h"
#include "env/vec_env.h"
#include "util/error.h"
#include "util/rng.h"
#include "util/fs.h"
#include "util/stats.h"
#include "util/clock.h"

namespace app {

namespace {


// VecEnv steps with uniform random actions; returns env-steps/s
double time_vec_env(env::VecEnv& venv, int steps, util::Rng& rng) {
  int n = venv.size();
  std::vector<float> act((size_t)steps * n * 4);  // (steps, N, 4), drawn before timing
  for (auto& x : act) x = (float)rng.uniform(-1, 1);
  double t0 = util::now_seconds();
  for (int s = 0; s < steps; ++s) venv.step(act.data() + (size_t)s * n * 4);
  return (double)steps * n / (util::now_seconds() - t0);
}

// the physics only: the control write of the same random actions and 5 mj_steps per env step
// (no observation, reward, success or auto-reset) on the same instances; returns env-steps/s
double time_raw(env::VecEnv& venv, int steps, int threads, util::Rng& rng) {
  int n = venv.size();
  std::vector<double> act((size_t)steps * n * 4);  // (steps, N, 4), drawn before timing
  for (auto& x : act) x = rng.uniform(-1, 1);
  double t0 = util::now_seconds();
  for (int s = 0; s < steps; ++s) {
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int i = 0; i < n; ++i) {
      env::SawyerEnv& e = venv.instance(i);
      e.apply_action(act.data() + ((size_t)s * n + i) * 4);
      for (int k = 0; k < env::SawyerEnv::kFrameSkip; ++k) mj_step(e.sim().m, e.sim().d);
    }
  }
  return (double)steps * n / (util::now_seconds() - t0);
}


}  // namespace

int bench_env(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 bench env", "VecEnv throughput vs the raw mj_step bound");
  opts.add_options()("json", "write results here", cxxopts::value<std::string>())(
      "steps", "vector steps per measurement", cxxopts::value<int>()->default_value("1000"))(
      "rounds", "interleaved rounds (medians reported)",
      cxxopts::value<int>()->default_value("5"))(
      "assets", "genuine Meta-World assets dir (default: our scenes)",
      cxxopts::value<std::string>()->default_value(""))(
      "peer",
      "also step these peers' MT10 (one env per task, random actions, the same steps) at 1 and 2 "
      "threads: envpool (EnvPool's Meta-World v3), metaworld (Meta-World 3's sync vector env); "
      "needs the run/peers/ venv",
      cxxopts::value<std::string>())("h,help", "this help");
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
  if (a.count("json")) util::check_output_path(a["json"].as<std::string>(), "bench env");
  int steps = a["steps"].as<int>();
  if (steps < 10) util::fail("bench env: --steps must be >= 10 (got %d)", steps);
  int rounds = a["rounds"].as<int>();
  if (rounds < 1 || rounds > 100)
    util::fail("bench env: --rounds must be in [1, 100] (got %d)", rounds);

  // the peers: known names, and the venv present, before any timing
  std::vector<std::string> peers;
  if (a.count("peer")) {
    peers = split_commas(a["peer"].as<std::string>());
    for (const auto& p : peers)
      if (p != "envpool" && p != "metaworld")
        util::fail("bench env: --peer '%s' is not envpool or metaworld", p.c_str());
    peers_python();
  }

  env::VecEnvConfig cfg;
  cfg.assets = a["assets"].as<std::string>();
  cfg.seed = 1;
  env::VecEnv venv(cfg);
  nlohmann::json out;
  for (int t : env::available_tasks()) out["tasks"].push_back(env::kMT10Names[t]);
  out["instances"] = venv.size();
  out["steps_per_measurement"] = steps;
  out["rounds"] = rounds;
  out["assets"] = cfg.assets.empty() ? "ours" : cfg.assets;
  std::printf("bench env: %d instances (%s), %d rounds of %d vector steps per measurement\n",
              venv.size(), cfg.assets.empty() ? "our scenes" : cfg.assets.c_str(), rounds, steps);

  // rounds x (1 thread, 2 threads) x (VecEnv, raw), back to back on the same instances
  const int kThreads[2] = {1, 2};
  std::vector<double> env_sps[2], raw_sps[2];  // [thread setting] -> (rounds,)
  util::Rng rng = util::Rng::stream(1, "bench_env");
  for (int r = 0; r < rounds; ++r) {
    for (int ti = 0; ti < 2; ++ti) {
      venv.set_threads(kThreads[ti]);
      time_vec_env(venv, std::max(steps / 10, 1), rng);  // warm-up
      env_sps[ti].push_back(time_vec_env(venv, steps, rng));
      raw_sps[ti].push_back(time_raw(venv, steps, kThreads[ti], rng));
      venv.reset_all();
    }
  }
  // medians of the rates, and of the ratios within a round (pairs measured seconds apart)
  double env_med[2];
  for (int ti = 0; ti < 2; ++ti) {
    std::vector<double> frac(rounds);
    for (int r = 0; r < rounds; ++r) frac[r] = env_sps[ti][r] / raw_sps[ti][r];
    env_med[ti] = util::median(env_sps[ti]);
    double raw_med = util::median(raw_sps[ti]), frac_med = util::median(frac);
    auto [env_lo, env_hi] = std::minmax_element(env_sps[ti].begin(), env_sps[ti].end());
    std::printf("  threads %d: %.0f env-steps/s (rounds %.0f-%.0f), raw mj_step bound %.0f, "
                "VecEnv/raw %.2f\n",
                kThreads[ti], env_med[ti], *env_lo, *env_hi, raw_med, frac_med);
    out["results"].push_back({{"threads", kThreads[ti]},
                              {"env_steps_per_s", env_med[ti]},
                              {"raw_bound_env_steps_per_s", raw_med},
                              {"fraction_of_raw", frac_med},
                              {"env_steps_per_s_rounds", env_sps[ti]},
                              {"raw_bound_env_steps_per_s_rounds", raw_sps[ti]}});
  }
  // the peers after ours, the same vector steps on the same core budget
  for (int ti = 0; ti < 2 && !peers.empty(); ++ti) {
    nlohmann::json& row = out["results"][ti];
    row["peers"] = nlohmann::json::array();
    for (const auto& p : peers) {
      const std::string cmd = "'" + peers_python() + "' '" + peers_script("env_peers.py") +
                              "' --peer " + p + " --steps " + std::to_string(steps) +
                              " --threads " + std::to_string(kThreads[ti]);
      const PeerResult r = run_peer_command(cmd, "env_steps_per_s");
      if (!r.ok) {
        std::printf("  threads %d: peer %s: no result (%s)\n", kThreads[ti], p.c_str(),
                    r.last_line.empty() ? "no output" : r.last_line.c_str());
        continue;
      }
      row["peers"].push_back({{"name", p},
                              {"threads", r.threads},
                              {"env_steps_per_s", r.value},
                              {"ratio_ours_vs_peer", env_med[ti] / r.value}});
      std::printf("  threads %d: peer %-9s (%d thread%s) %.0f env-steps/s -> ours / peer = %.2f\n",
                  kThreads[ti], p.c_str(), r.threads, r.threads == 1 ? "" : "s", r.value,
                  env_med[ti] / r.value);
      std::fflush(stdout);
    }
  }
  std::vector<double> speedup(rounds);
  for (int r = 0; r < rounds; ++r) speedup[r] = env_sps[1][r] / env_sps[0][r];
  out["speedup_2_threads"] = util::median(speedup);
  std::printf("  2 threads / 1 thread: %.2fx (median of the rounds' ratios; ratio of medians %.2fx)\n",
              util::median(speedup), env_med[1] / env_med[0]);
  if (a.count("json")) {
    const std::string path = a["json"].as<std::string>(), text = out.dump(2) + "\n";
    util::write_file_atomic(path, text.data(), text.size());
  }
  return 0;
}

}  // namespace app
