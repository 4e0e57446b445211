// train: resolve the configuration (preset -> --config file -> flags -> --set), write
// RUN/config.json, print it, and run the training loop; --resume DIR continues a run.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <cxxopts.hpp>

#include "cli/commands.h"
#include "paco/config.h"
#include "run/logger.h"
#include "run/run_lock.h"
#include "train/benchmark_key.h"
#include "train/render_clips.h"
#include "train/trainer.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

// flags that are plain aliases of config keys
static const std::vector<std::pair<const char*, const char*>> kKeyFlags = {
    {"benchmark", "benchmark"},
    {"seed", "seed"},
    {"threads", "threads"},
    {"run-dir", "run_dir"},
    {"env-steps", "env_steps"},
    {"warmup-vec-steps", "warmup_vec_steps"},
    {"warmup-policy", "warmup_policy"},
    {"eval-every", "eval_every"},
    {"eval-episodes", "eval_episodes"},
    {"video-every", "video_every"},
    {"ckpt-every", "ckpt_every"},
    {"keep-checkpoints", "keep_checkpoints"},
    {"variation", "variation"},
    {"assets", "assets"},
    {"episode-length", "episode_length"},
    {"log-every", "log_every"},
    {"stop-after", "stop_after"},
    {"dump-params", "dump_params"},
};

namespace {

// the benchmark a new run asks for, before its setup is made (the preset and profile are resolved
// for its number of tasks): the --config file's key, then --benchmark, then --set benchmark=...,
// the last one given wins; mt10 where none is
std::string requested_benchmark(const cxxopts::ParseResult& a) {
  std::string b = "mt10";
  if (a.count("config")) {
    const std::string path = a["config"].as<std::string>();
    std::ifstream in(path);
    nlohmann::json j;
    // an unreadable or invalid file fails below, in apply_file, with its own line
    try {
      if (in) in >> j;
    } catch (const std::exception&) {}
    if (j.is_object()) b = benchmark_in_config(j);
  }
  if (a.count("benchmark")) b = a["benchmark"].as<std::string>();
  if (a.count("set"))
    for (auto& kv : a["set"].as<std::vector<std::string>>())
      if (kv.rfind("benchmark=", 0) == 0) b = kv.substr(10);
  return b;
}

}  // namespace

int cmd_train(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 train",
                        "Train on MT10 (default: PaCo, MT10-rand, the paper's settings), or on "
                        "another benchmark (--benchmark mt50 | mt1:<task> | a,b,c).");
  opts.add_options()("preset", "experiment preset (listed below)",
                     cxxopts::value<std::string>()->default_value("paco"))(
      "profile", "run sizes (listed below)", cxxopts::value<std::string>()->default_value("paper"))(
      "config", "JSON file of config keys", cxxopts::value<std::string>())(
      "set", "override one key: --set key=value (repeatable)",
      cxxopts::value<std::vector<std::string>>())(
      "resume", "continue the run in DIR from its latest checkpoint",
      cxxopts::value<std::string>())(
      "from-ckpt", "with --resume: continue from this checkpoint file instead of the latest",
      cxxopts::value<std::string>())("no-tensorboard", "do not write the TensorBoard event file")(
      "print-config", "print the resolved config and exit")("h,help",
                                                            "show the flags and every config key");
  for (auto& kf : kKeyFlags)
    opts.add_options()(kf.first, std::string("config key ") + kf.second,
                       cxxopts::value<std::string>());
  // the toy backend is the trainer's test fixture: the flag works, --help leaves it out
  opts.add_options("test fixtures")("backend", "mt10 | toy",
                                    cxxopts::value<std::string>()->default_value("mt10"));
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("train: %s", e.what());
  }
  if (!a.unmatched().empty())
    util::fail("train: unexpected argument '%s'", a.unmatched()[0].c_str());

  bool resume = a.count("resume") > 0;
  std::unique_ptr<Setup> s;
  uint64_t learning_hash = 0;
  std::string resumed_benchmark;  // on --resume: the run's benchmark
  if (resume) {
    std::string dir = a["resume"].as<std::string>();
    if (a.count("preset") || a.count("profile") || a.count("config") || a.count("backend"))
      util::fail("--resume: --preset/--profile/--config/--backend come from %s/config.json",
                 dir.c_str());
    s = load_run_setup(dir);
    resumed_benchmark = s->train.benchmark;
    s->table.set_text("run_dir", dir, "--resume");
    // one-shot testing flags of the first run do not carry over
    s->train.stop_after = 0;
    s->train.dump_params.clear();
    learning_hash = s->table.learning_hash();
  } else {
    s = make_setup(a["backend"].as<std::string>(), a["preset"].as<std::string>(),
                   a["profile"].as<std::string>(), requested_benchmark(a));
    if (a.count("config")) s->table.apply_file(a["config"].as<std::string>());
  }
  if (a.count("help")) {
    // the flags, the presets and profiles with their meanings, then every key with its value
    std::printf("%s\npresets (--preset NAME):\n", opts.help({""}).c_str());
    for (auto& p : paco::presets()) std::printf("  %-18s %s\n", p.name.c_str(), p.meaning.c_str());
    std::printf("\nprofiles (--profile NAME):\n");
    for (auto& p : profiles()) std::printf("  %-18s %s\n", p.name.c_str(), p.meaning.c_str());
    std::printf(
        "\nconfig keys (--set key=value; `paco_mt10 config --markdown` prints them with "
        "types and ranges):\n");
    for (auto& f : s->table.fields())
      if (!f.hidden)
        std::printf("  %-28s %-14s %s\n", f.key.c_str(), s->table.value_text(f.key).c_str(),
                    f.help.c_str());
    return 0;
  }
  for (auto& kf : kKeyFlags)
    if (a.count(kf.first))
      s->table.set_text(kf.second, a[kf.first].as<std::string>(), std::string("--") + kf.first);
  if (a.count("no-tensorboard")) s->train.tensorboard = false;
  if (a.count("set"))
    for (auto& kv : a["set"].as<std::vector<std::string>>()) s->table.apply_assignment(kv);
  // the benchmark in its canonical spelling (config.json, the learning hash); a resumed run keeps
  // its own, in a line of its own
  s->table.set_text("benchmark", benchmark_of(s->train).text(), "benchmark");
  if (resume)
    require_same_benchmark(s->train.run_dir + " (--resume)", benchmark_of_text(resumed_benchmark),
                           s->train.benchmark);
  // on resume only run-control keys may change (the rest must match the checkpoint)
  if (resume && s->table.learning_hash() != learning_hash) {
    auto before = load_run_setup(s->train.run_dir);
    for (auto& f : s->table.fields())
      if (!f.run_control && before->table.value_text(f.key) != s->table.value_text(f.key))
        util::fail("--resume: config key '%s' cannot change when resuming (was %s, now %s)",
                   f.key.c_str(), before->table.value_text(f.key).c_str(),
                   s->table.value_text(f.key).c_str());
  }
  s->backend->validate();
  // video_every's needs (GL, ffmpeg) before a run folder is made
  check_video_ready(s->train);
  if (a.count("from-ckpt") && !resume) util::fail("--from-ckpt needs --resume DIR");
  // a new run records its scene folder as an absolute path: a resume from any folder finds it
  if (!resume && !s->train.assets.empty() && std::filesystem::path(s->train.assets).is_relative())
    s->table.set_text(
        "assets", std::filesystem::absolute(s->train.assets).lexically_normal().string(), "assets");

  TrainConfig& c = s->train;
  if (c.run_dir.empty()) c.run_dir = default_run_dir(c.preset, c.seed);
  nlohmann::json resolved = s->resolved();
  if (a.count("print-config")) {
    std::printf("%s\n", resolved.dump(2).c_str());
    return 0;
  }
  if (!resume) util::make_dirs(c.run_dir);
  // one trainer per run folder, from here until the process ends
  RunLock lock(c.run_dir);
  if (!resume && util::file_exists(c.run_dir + "/config.json"))
    util::fail("%s: already a run folder (continue it with --resume %s)", c.run_dir.c_str(),
               c.run_dir.c_str());
  // the resolved config goes to the run folder before anything else happens
  std::string text = resolved.dump(2) + "\n";
  util::write_file_atomic(c.run_dir + (resume ? "/config.resume.json" : "/config.json"),
                          text.data(), text.size());
  std::printf("%s %s on %s (%s profile%s) into %s\n%s", resume ? "resuming" : "training",
              c.preset.c_str(), benchmark_label(benchmark_of(c)).c_str(), c.profile.c_str(),
              c.profile == "paper" ? ": the paper's settings" : ": NOT the paper's setting",
              c.run_dir.c_str(), text.c_str());
  std::fflush(stdout);

  install_stop_handlers();
  Trainer t(*s, resume, a.count("from-ckpt") ? a["from-ckpt"].as<std::string>() : "");
  return t.run();
}

}  // namespace app
