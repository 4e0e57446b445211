// transfer --from CKPT --task T [--grow K'] [train flags] | transfer --resume DIR: learn a new
// task's w (and alpha) on the frozen parameter sets of a trained PaCo checkpoint
// (train/transfer.h), in a run folder like train's; at the end RUN/merged.ckpt holds the old tasks
// and the new one.
#include <cstdio>
#include <string>
#include <vector>

#include <cxxopts.hpp>

#include "cli/commands.h"
#include "run/checkpoint.h"
#include "run/logger.h"
#include "run/run_lock.h"
#include "train/trainer.h"
#include "train/transfer.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

// flags that are plain aliases of config keys (run sizes and control; the learner is the source's)
static const std::vector<std::pair<const char*, const char*>> kTransferKeyFlags = {
    {"seed", "seed"},
    {"threads", "threads"},
    {"run-dir", "run_dir"},
    {"env-steps", "env_steps"},
    {"warmup-vec-steps", "warmup_vec_steps"},
    {"eval-every", "eval_every"},
    {"eval-episodes", "eval_episodes"},
    {"ckpt-every", "ckpt_every"},
    {"log-every", "log_every"},
    {"stop-after", "stop_after"},
    {"dump-params", "dump_params"},
};

int cmd_transfer(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 transfer",
                        "Learn a new task's w on the frozen parameter sets of a PaCo checkpoint.");
  opts.add_options()("from", "the source checkpoint (a PaCo run's)", cxxopts::value<std::string>())(
      "task", "the new task (one name, e.g. drawer-close)", cxxopts::value<std::string>())(
      "grow", "K': append K' - K new trainable sets (the source's stay frozen)",
      cxxopts::value<int>())(
      "resume", "continue the transfer run in DIR from its latest checkpoint",
      cxxopts::value<std::string>())("set", "override one key: --set key=value (repeatable)",
                                     cxxopts::value<std::vector<std::string>>())(
      "no-tensorboard", "do not write the TensorBoard event file")(
      "print-config", "print the resolved config and exit")("h,help", "show the flags");
  for (auto& kf : kTransferKeyFlags)
    opts.add_options()(kf.first, std::string("config key ") + kf.second,
                       cxxopts::value<std::string>());
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("transfer: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("transfer: unexpected argument '%s'", a.unmatched()[0].c_str());
  const bool resume = a.count("resume") > 0;
  std::unique_ptr<Setup> s;
  uint64_t learning_hash = 0;
  if (resume) {
    if (a.count("from") || a.count("task") || a.count("grow"))
      util::fail("transfer --resume: --from/--task/--grow come from the run's config.json");
    const std::string dir = a["resume"].as<std::string>();
    s = load_run_setup(dir);
    if (s->transfer.from.empty())
      util::fail("transfer --resume: %s is not a transfer run (continue it with train --resume)",
                 dir.c_str());
    s->table.set_text("run_dir", dir, "--resume");
    s->train.stop_after = 0;
    s->train.dump_params.clear();
    learning_hash = s->table.learning_hash();
  } else {
    if (!a.count("from") || !a.count("task"))
      util::fail("transfer: --from CKPT and --task T are required (or --resume DIR)");
    s = make_transfer_setup(a["from"].as<std::string>(), a["task"].as<std::string>(),
                            a.count("grow") ? a["grow"].as<int>() : 0);
  }
  for (auto& kf : kTransferKeyFlags)
    if (a.count(kf.first))
      s->table.set_text(kf.second, a[kf.first].as<std::string>(), std::string("--") + kf.first);
  if (a.count("no-tensorboard")) s->train.tensorboard = false;
  if (a.count("set"))
    for (auto& kv : a["set"].as<std::vector<std::string>>()) s->table.apply_assignment(kv);
  if (resume && s->table.learning_hash() != learning_hash)
    util::fail("transfer --resume: only run-control keys may change when resuming");
  if (s->table.value_text("sac.learn_w") != "true" &&
      s->table.value_text("sac.K") == s->table.value_text("sac.frozen_sets"))
    util::fail("transfer: sac.learn_w=false without --grow would train nothing but alpha");
  s->backend->validate();

  TrainConfig& c = s->train;
  if (c.run_dir.empty()) c.run_dir = default_run_dir("transfer", c.seed);
  nlohmann::json resolved = s->resolved();
  if (a.count("print-config")) {
    std::printf("%s\n", resolved.dump(2).c_str());
    return 0;
  }
  if (!resume) util::make_dirs(c.run_dir);
  int code = 0;
  {
    // one trainer per run folder; the resolved config goes there before anything else happens
    RunLock lock(c.run_dir);
    if (!resume && util::file_exists(c.run_dir + "/config.json"))
      util::fail("%s: already a run folder (continue it with transfer --resume %s)",
                 c.run_dir.c_str(), c.run_dir.c_str());
    const std::string text = resolved.dump(2) + "\n";
    util::write_file_atomic(c.run_dir + (resume ? "/config.resume.json" : "/config.json"),
                            text.data(), text.size());
    std::printf("%s transfer into %s\n%s", resume ? "resuming" : "starting", c.run_dir.c_str(),
                text.c_str());
    std::fflush(stdout);
    install_stop_handlers();
    Trainer t(*s, resume, "");
    code = t.run();
  }
  // a finished run: the old tasks and the new one in one checkpoint
  const std::string latest = read_latest(c.run_dir + "/ckpt");
  if (code == 0 && !latest.empty() &&
      CheckpointReader(latest).header.env_steps >= (uint64_t)c.env_steps) {
    std::string why;
    const std::string merged = c.run_dir + "/merged.ckpt";
    if (write_merged_checkpoint(latest, merged, &why))
      std::printf("wrote %s (the source's tasks and %s on K = %d sets)\n", merged.c_str(),
                  s->table.value_text("benchmark").c_str(),
                  std::stoi(s->table.value_text("sac.K")));
    else
      std::printf("no merged checkpoint: %s\n", why.c_str());
  }
  return code;
}

}  // namespace app
