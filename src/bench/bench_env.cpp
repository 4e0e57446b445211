// ./paco_mt10 bench env: env-steps/s of the VecEnv (one instance per benchmark task, or
// --copies of each) at 1 and 2 threads, and the raw mj_step-only bound of the same instances (5
// mj_steps per env step), measured in the same run (the same kind of random actions, no
// observation, reward or reset). The measurements are interleaved over several rounds and the
// medians reported, so a drift of the shared machine's speed hits all of them alike.
//
// At 2 threads the VecEnv runs its balanced schedule (costliest instance first, handed out one at
// a time) and, as the comparison, the fixed round-robin split; the raw bound is balanced the same
// way (by the instances' measured raw costs), so neither side pays for an uneven split. The
// per-task table gives each scene's cost of one env step (1 thread), and what a fixed split of
// those costs over 2 threads would lose against a perfect one.
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cxxopts.hpp>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "bench/peers.h"
#include "cli/commands.h"
#include "env/benchmark.h"
#include "env/vec_env.h"
#include "run/checkpoint.h"
#include "util/clock.h"
#include "util/error.h"
#include "util/fs.h"
#include "util/rng.h"
#include "util/stats.h"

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
// (no observation, reward, success or auto-reset) on the same instances; returns env-steps/s.
// One thread: the instances in order, each one's CPU time added to seconds (N,). More: handed out
// one at a time in `order` (costliest first), as the VecEnv's balanced schedule does.
double time_raw(env::VecEnv& venv, int steps, int threads, const std::vector<int>& order,
                std::vector<double>* seconds, util::Rng& rng) {
  int n = venv.size();
  std::vector<double> act((size_t)steps * n * 4);  // (steps, N, 4), drawn before timing
  for (auto& x : act) x = rng.uniform(-1, 1);
  auto raw_step = [&](int s, int i) {
    env::SawyerEnv& e = venv.instance(i);
    e.apply_action(act.data() + ((size_t)s * n + i) * 4);
    for (int k = 0; k < env::SawyerEnv::kFrameSkip; ++k) mj_step(e.sim().m, e.sim().d);
  };
  double t0 = util::now_seconds();
  for (int s = 0; s < steps; ++s) {
    if (threads == 1) {
      for (int i = 0; i < n; ++i) {
        const double a = util::thread_cpu_seconds();
        raw_step(s, i);
        (*seconds)[i] += util::thread_cpu_seconds() - a;
      }
      continue;
    }
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int k = 0; k < n; ++k) raw_step(s, order[k]);
  }
  return (double)steps * n / (util::now_seconds() - t0);
}

// instance indices by decreasing cost
std::vector<int> by_cost(const std::vector<double>& cost) {
  std::vector<int> order(cost.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cost[a] > cost[b]; });
  return order;
}

// the busiest thread's share of a fixed round-robin split of these costs over `threads`, and of
// the greedy costliest-first split, each as (sum / threads) / busiest: 1 is a perfect balance
std::pair<double, double> split_balance(const std::vector<double>& cost, int threads) {
  const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
  std::vector<double> rr(threads, 0.0), greedy(threads, 0.0);
  for (size_t i = 0; i < cost.size(); ++i) rr[i % threads] += cost[i];
  for (int i : by_cost(cost)) *std::min_element(greedy.begin(), greedy.end()) += cost[i];
  const double ideal = total / threads;
  return {ideal / *std::max_element(rr.begin(), rr.end()),
          ideal / *std::max_element(greedy.begin(), greedy.end())};
}

}  // namespace

int bench_env(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 bench env", "VecEnv throughput vs the raw mj_step bound");
  opts.add_options()("json", "write results here", cxxopts::value<std::string>())(
      "benchmark", "mt10, mt50, mt1:<task> or a comma list of task names",
      cxxopts::value<std::string>()->default_value("mt10"))(
      "copies", "instances per task", cxxopts::value<int>()->default_value("1"))(
      "steps", "vector steps per measurement", cxxopts::value<int>()->default_value("1000"))(
      "rounds", "interleaved rounds (medians reported)", cxxopts::value<int>()->default_value("5"))(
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
  const int copies = a["copies"].as<int>();
  if (copies < 1 || copies > 100)
    util::fail("bench env: --copies must be in [1, 100] (got %d)", copies);
  const env::Benchmark bench = env::Benchmark::parse(a["benchmark"].as<std::string>());
  const std::vector<std::string> missing = bench.unavailable();
  if (!missing.empty())
    util::fail("bench env: %zu task(s) of benchmark '%s' are not implemented in this build (%s%s)",
               missing.size(), bench.text().c_str(), missing[0].c_str(),
               missing.size() > 1 ? ", ..." : "");

  // the peers: known names, and the venv present, before any timing (they step MT10)
  std::vector<std::string> peers;
  if (a.count("peer")) {
    if (bench.text() != "mt10") util::fail("bench env: --peer steps MT10 only (--benchmark mt10)");
    peers = split_commas(a["peer"].as<std::string>());
    for (const auto& p : peers)
      if (p != "envpool" && p != "metaworld")
        util::fail("bench env: --peer '%s' is not envpool or metaworld", p.c_str());
    peers_python();
  }

  env::VecEnvConfig cfg;
  cfg.benchmark = bench;
  for (const std::string& t : bench.tasks())
    for (int c = 0; c < copies; ++c) cfg.tasks.push_back(t);
  cfg.assets = a["assets"].as<std::string>();
  cfg.seed = 1;
  env::VecEnv venv(cfg);
  const int n = venv.size();
  nlohmann::json out;
  out["benchmark"] = bench.text();
  out["tasks"] = bench.tasks();
  out["copies"] = copies;
  out["instances"] = n;
  out["steps_per_measurement"] = steps;
  out["rounds"] = rounds;
  out["assets"] = cfg.assets.empty() ? "ours" : cfg.assets;
  out["schedule"] = "balanced";
  std::printf("bench env: %s, %d instances (%s), %d rounds of %d vector steps per measurement\n",
              bench.text().c_str(), n, cfg.assets.empty() ? "our scenes" : cfg.assets.c_str(),
              rounds, steps);
  std::fflush(stdout);

  // rounds x (1 thread, 2 threads) x (VecEnv, raw), and at 2 threads the VecEnv's round-robin
  // split too, back to back on the same instances. Per instance, the 1-thread seconds of the
  // VecEnv's steps and of the raw physics (the cost table)
  const int kThreads[2] = {1, 2};
  std::vector<double> env_sps[2], raw_sps[2], rr_sps;    // [thread setting] -> (rounds,)
  std::vector<double> env_sec(n, 0.0), raw_sec(n, 0.0);  // (N,) summed 1-thread seconds
  util::Rng rng = util::Rng::stream(1, "bench_env");
  for (int r = 0; r < rounds; ++r) {
    for (int ti = 0; ti < 2; ++ti) {
      venv.set_threads(kThreads[ti]);
      venv.set_schedule(env::Schedule::balanced);
      time_vec_env(venv, std::max(steps / 10, 1), rng);  // warm-up (and the schedule's costs)
      venv.clear_step_seconds();
      env_sps[ti].push_back(time_vec_env(venv, steps, rng));
      if (ti == 0)
        for (int i = 0; i < n; ++i) env_sec[i] += venv.step_seconds()[i];
      raw_sps[ti].push_back(time_raw(venv, steps, kThreads[ti], by_cost(raw_sec), &raw_sec, rng));
      if (ti == 1) {
        venv.set_schedule(env::Schedule::round_robin);
        rr_sps.push_back(time_vec_env(venv, steps, rng));
        venv.set_schedule(env::Schedule::balanced);
      }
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
    std::printf(
        "  threads %d: %.0f env-steps/s (rounds %.0f-%.0f), raw mj_step bound %.0f, "
        "VecEnv/raw %.2f\n",
        kThreads[ti], env_med[ti], *env_lo, *env_hi, raw_med, frac_med);
    out["results"].push_back({{"threads", kThreads[ti]},
                              {"env_steps_per_s", env_med[ti]},
                              {"raw_bound_env_steps_per_s", raw_med},
                              {"fraction_of_raw", frac_med},
                              {"env_steps_per_s_rounds", env_sps[ti]},
                              {"raw_bound_env_steps_per_s_rounds", raw_sps[ti]}});
  }
  {
    // the fixed split at 2 threads, against the balanced schedule of the same round
    std::vector<double> frac(rounds), gain(rounds);
    for (int r = 0; r < rounds; ++r) {
      frac[r] = rr_sps[r] / raw_sps[1][r];
      gain[r] = env_sps[1][r] / rr_sps[r];
    }
    nlohmann::json& row = out["results"][1];
    row["round_robin_env_steps_per_s"] = util::median(rr_sps);
    row["round_robin_fraction_of_raw"] = util::median(frac);
    row["balanced_vs_round_robin"] = util::median(gain);
    row["round_robin_env_steps_per_s_rounds"] = rr_sps;
    std::printf(
        "  threads 2, round-robin split: %.0f env-steps/s, VecEnv/raw %.2f; balanced / "
        "round-robin %.3f\n",
        util::median(rr_sps), util::median(frac), util::median(gain));
  }

  // the per-task cost table: mean CPU seconds of one env step on one thread (a busy machine's
  // preemptions left out), per task (over its copies), the full VecEnv step (observation,
  // reward, auto-reset) and the raw physics
  {
    const double vec_steps = (double)rounds * steps;
    std::vector<double> env_us(n), raw_us(n);  // (N,) per instance
    for (int i = 0; i < n; ++i) {
      env_us[i] = 1e6 * env_sec[i] / vec_steps;
      raw_us[i] = 1e6 * raw_sec[i] / vec_steps;
    }
    const double mean_env = std::accumulate(env_us.begin(), env_us.end(), 0.0) / n;
    const double mean_raw = std::accumulate(raw_us.begin(), raw_us.end(), 0.0) / n;
    std::vector<int> rows(bench.size());  // tasks by decreasing env cost
    std::iota(rows.begin(), rows.end(), 0);
    std::vector<double> task_env(bench.size(), 0.0), task_raw(bench.size(), 0.0);
    for (int i = 0; i < n; ++i) {
      task_env[venv.task_index()[i]] += env_us[i] / copies;
      task_raw[venv.task_index()[i]] += raw_us[i] / copies;
    }
    std::stable_sort(rows.begin(), rows.end(),
                     [&](int x, int y) { return task_env[x] > task_env[y]; });
    std::printf(
        "  per-task CPU cost of one env step, 1 thread (us; x mean = relative to the mean "
        "instance):\n    %-28s %9s %9s %8s %7s\n",
        "task", "env_us", "raw_us", "env/raw", "x mean");
    out["task_costs"] = nlohmann::json::array();
    for (int t : rows) {
      std::printf("    %-28s %9.1f %9.1f %8.2f %7.2f\n", bench.tasks()[t].c_str(), task_env[t],
                  task_raw[t], task_env[t] / task_raw[t], task_env[t] / mean_env);
      out["task_costs"].push_back(
          {{"task", bench.tasks()[t]},
           {"env_step_us", task_env[t]},
           {"raw_step_us", task_raw[t]},
           {"mj_step_us", task_raw[t] / env::SawyerEnv::kFrameSkip},
           {"env_step_in_mj_steps", task_env[t] / (task_raw[t] / env::SawyerEnv::kFrameSkip)},
           {"relative_to_mean", task_env[t] / mean_env}});
    }
    const auto [rr_balance, greedy_balance] = split_balance(env_us, 2);
    const double slowest = *std::max_element(env_us.begin(), env_us.end());
    std::printf(
        "  mean instance %.1f us (raw %.1f), slowest %.1f us; a fixed round-robin split "
        "over 2 threads reaches %.3f of a perfect balance, costliest-first greedy %.3f\n",
        mean_env, mean_raw, slowest, rr_balance, greedy_balance);
    out["cost_summary"] = {{"mean_env_step_us", mean_env},
                           {"mean_raw_step_us", mean_raw},
                           {"slowest_env_step_us", slowest},
                           {"round_robin_balance_2_threads", rr_balance},
                           {"costliest_first_balance_2_threads", greedy_balance}};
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
  std::printf(
      "  2 threads / 1 thread: %.2fx (median of the rounds' ratios; ratio of medians %.2fx)\n",
      util::median(speedup), env_med[1] / env_med[0]);
  if (a.count("json")) {
    const std::string path = a["json"].as<std::string>(), text = out.dump(2) + "\n";
    util::write_file_atomic(path, text.data(), text.size());
  }
  return 0;
}

}  // namespace app
