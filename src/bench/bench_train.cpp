// bench train --json FILE [--env-steps N] [--benchmark B]: end-to-end training throughput of a
// preset (default: paco, the paper configuration) on a benchmark (default MT10): act + env step
// + replay store + one update per vector step, plus one full evaluation amortised over
// --eval-every env steps. The replay is pre-filled by a short collection first (not timed); then
// (unless --no-full-replay) it is filled to its capacity (the presets: 1e5 per task, 1e6 at MT10,
// 5e6 at MT50) so peak_rss_mb is the memory of a full replay.
#include <omp.h>
#include <sys/resource.h>

#include <cstdio>
#include <string>
#include <vector>

#include <cxxopts.hpp>

#include "run/checkpoint.h"
#include "cli/commands.h"
#include "train/eval.h"
#include "run/progress.h"
#include "train/trainer.h"
#include "paco_git_commit.h"  // generated at build time
#include "util/error.h"
#include "util/fs.h"
#include "util/clock.h"

namespace app {

int bench_train(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 bench train", "End-to-end training throughput.");
  opts.add_options()("json", "write the result here", cxxopts::value<std::string>())(
      "env-steps", "measured env steps (after the warm-up)",
      cxxopts::value<int64_t>()->default_value("15000"))(
      "warmup-vec-steps", "vector steps collected before measuring (fills the replay)",
      cxxopts::value<int64_t>()->default_value("200"))(
      "benchmark", "mt10, mt50, mt1:<task> or a comma list of task names",
      cxxopts::value<std::string>()->default_value("mt10"))(
      "preset", "preset", cxxopts::value<std::string>()->default_value("paco"))(
      "profile", "paper | small | reference | tiny",
      cxxopts::value<std::string>()->default_value("paper"))(
      "threads", "OpenMP threads", cxxopts::value<int>()->default_value("2"))(
      "eval-every", "env steps one evaluation is amortised over",
      cxxopts::value<int64_t>()->default_value("200000"))(
      "no-full-replay", "do not fill the replay to capacity before reading peak memory")(
      "set", "learner/trainer key=value", cxxopts::value<std::vector<std::string>>())(
      "h,help", "show the flags");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("bench train: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("bench train: unexpected argument '%s'", a.unmatched()[0].c_str());
  // a bad --json path fails now, not after the measurement
  if (a.count("json")) util::check_output_path(a["json"].as<std::string>(), "bench train");
  int64_t measure = a["env-steps"].as<int64_t>();
  if (measure < 10) util::fail("--env-steps %lld: expected at least 10", (long long)measure);

  auto s = make_setup("mt10", a["preset"].as<std::string>(), a["profile"].as<std::string>(),
                      a["benchmark"].as<std::string>());
  s->table.set_text("threads", std::to_string(a["threads"].as<int>()), "--threads");
  if (a.count("set"))
    for (auto& kv : a["set"].as<std::vector<std::string>>()) s->table.apply_assignment(kv);
  s->backend->validate();
  TrainConfig& c = s->train;
  omp_set_num_threads(c.threads);

  auto envs = s->backend->make_envs(c, "train", 0, Backend::Copies{});
  auto learner = s->backend->make_learner(c);
  int n = envs->size(), O = envs->obs_dim(), A = envs->act_dim();
  std::vector<float> act((size_t)n * A), obs((size_t)n * O);  // (N, A), (N, O)

  // warm-up collection with the initial stochastic policy (not timed)
  std::printf("bench train: %s (%s profile), %d threads, %d envs; collecting %lld vector steps\n",
              c.preset.c_str(), c.profile.c_str(), c.threads, n,
              (long long)a["warmup-vec-steps"].as<int64_t>());
  std::fflush(stdout);
  for (int64_t k = 0; k < a["warmup-vec-steps"].as<int64_t>(); ++k) {
    learner->act(envs->obs(), envs->task(), n, false, act.data());
    std::copy(envs->obs(), envs->obs() + (size_t)n * O, obs.begin());
    envs->step(act.data());
    learner->store(obs.data(), act.data(), envs->reward(), envs->next_obs(), envs->terminated(),
                   envs->task(), n);
  }
  // a few untimed updates (first-touch of every workspace)
  for (int k = 0; k < 3; ++k) learner->update();

  // measured loop
  double t_act = 0, t_env = 0, t_store = 0, t_upd = 0;
  int64_t steps = 0, updates = 0;
  double t_begin = util::now_seconds();
  while (steps < measure) {
    double t0 = util::now_seconds();
    learner->act(envs->obs(), envs->task(), n, false, act.data());
    std::copy(envs->obs(), envs->obs() + (size_t)n * O, obs.begin());
    double t1 = util::now_seconds();
    envs->step(act.data());
    double t2 = util::now_seconds();
    learner->store(obs.data(), act.data(), envs->reward(), envs->next_obs(), envs->terminated(),
                   envs->task(), n);
    double t3 = util::now_seconds();
    learner->update();
    double t4 = util::now_seconds();
    t_act += t1 - t0;
    t_env += t2 - t1;
    t_store += t3 - t2;
    t_upd += t4 - t3;
    steps += n;
    updates++;
  }
  double loop_s = util::now_seconds() - t_begin;
  // one evaluation (eval_episodes per task), amortised over eval_every env steps
  EvalResult ev = evaluate(*s->backend, *learner, c, 0);
  int64_t eval_every = a["eval-every"].as<int64_t>();
  double eval_amortised = eval_every > 0 ? ev.seconds * (double)steps / (double)eval_every : 0;
  double total_s = loop_s + eval_amortised;

  // memory with a full replay: repeat the last collected step until the replay is at capacity
  bool full = !a.count("no-full-replay");
  size_t before = learner->replay_size();
  if (full) {
    size_t last = 0;
    for (int guard = 0; guard < 100000000; ++guard) {
      learner->store(obs.data(), act.data(), envs->reward(), envs->next_obs(), envs->terminated(),
                     envs->task(), n);
      size_t now = learner->replay_size();
      if (now == last) break;  // every ring is full
      last = now;
    }
  }

  nlohmann::json j;
  j["benchmark"] = c.benchmark;
  j["preset"] = c.preset;
  j["profile"] = c.profile;
  j["threads"] = c.threads;
  // the --set overrides the measurement ran with (e.g. sac.precision=bf16); empty: the preset's
  j["set"] = a.count("set") ? a["set"].as<std::vector<std::string>>() : std::vector<std::string>{};
  j["envs"] = n;
  j["measured_env_steps"] = steps;
  j["updates"] = updates;
  j["env_steps_per_s"] = steps / total_s;
  j["updates_per_s"] = updates / total_s;
  j["env_steps_per_s_without_eval"] = steps / loop_s;
  j["phases_ms"] = {{"act", 1e3 * t_act},
                    {"env_step", 1e3 * t_env},
                    {"replay_store", 1e3 * t_store},
                    {"update", 1e3 * t_upd},
                    {"eval_amortised", 1e3 * eval_amortised},
                    {"total", 1e3 * total_s}};
  j["eval"] = {{"episodes_per_task", ev.episodes_per_task},
               {"seconds", ev.seconds},
               {"amortised_over_env_steps", eval_every}};
  j["replay"] = {{"rows_before_fill", before},
                 {"rows_at_peak", learner->replay_size()},
                 {"filled_to_capacity", full}};
  j["peak_rss_mb"] = util::peak_rss_mb();
  j["git_commit"] = PACO_GIT_COMMIT;
  std::string text = j.dump(2) + "\n";
  std::printf("%s", text.c_str());
  if (a.count("json")) {
    util::write_file_atomic(a["json"].as<std::string>(), text.data(), text.size());
    std::printf("wrote %s\n", a["json"].as<std::string>().c_str());
  }
  return 0;
}

}  // namespace app
