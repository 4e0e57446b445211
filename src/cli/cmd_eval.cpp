// eval --run DIR | --ckpt FILE: evaluate a checkpoint by the paper's protocol and write JSON.
#include <cstdio>
#include <string>

#include <cxxopts.hpp>
#include <omp.h>

#include "run/checkpoint.h"
#include "cli/commands.h"
#include "train/eval.h"
#include "train/from_checkpoint.h"
#include "run/logger.h"
#include "train/trainer.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

int cmd_eval(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 eval", "Evaluate a checkpoint (deterministic actions).");
  opts.add_options()("run", "run folder: evaluate its latest checkpoint",
                     cxxopts::value<std::string>())("ckpt", "checkpoint file to evaluate",
                                                    cxxopts::value<std::string>())(
      "episodes", "episodes per task (default: the run's eval_episodes)", cxxopts::value<int>())(
      "threads", "OpenMP threads", cxxopts::value<int>())(
      "benchmark",
      "the benchmark the checkpoint must have been trained on (default: its own; "
      "another is refused)",
      cxxopts::value<std::string>())(
      "index", "evaluation stream index (different index: different goals/starts)",
      cxxopts::value<uint64_t>()->default_value("1000000"))(
      "json",
      "output JSON (default: RUN/eval_final.json, or beside the checkpoint; with "
      "--assets, eval_final_genuine.json / eval_final_ours.json)",
      cxxopts::value<std::string>())(
      "assets",
      "evaluate on other scenes than the run's: a Meta-World V2 assets dir (the "
      "genuine scenes), or 'ours' for our scenes",
      cxxopts::value<std::string>())("h,help", "show the flags");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("eval: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("eval: unexpected argument '%s'", a.unmatched()[0].c_str());
  if (a.count("run") == a.count("ckpt"))
    util::fail("eval: give exactly one of --run DIR or --ckpt FILE");

  std::string ckpt, out;
  if (a.count("run")) {
    std::string dir = a["run"].as<std::string>();
    ckpt = read_latest(dir + "/ckpt");
    if (ckpt.empty())
      util::fail("%s/ckpt/latest: missing (no checkpoint in this run yet)", dir.c_str());
    out = dir + "/eval_final.json";
  } else {
    ckpt = a["ckpt"].as<std::string>();
    out = ckpt + ".eval.json";
  }
  // other scenes than the run's: the run's own results are not overwritten by default
  std::string assets_override;
  const bool other_scenes = a.count("assets") > 0;
  if (other_scenes) {
    assets_override = a["assets"].as<std::string>();
    if (assets_override.empty()) util::fail("eval: --assets needs a folder, or 'ours'");
    if (assets_override == "ours") assets_override.clear();
    const std::string tag = assets_override.empty() ? "ours" : "genuine";
    out = a.count("run") ? a["run"].as<std::string>() + "/eval_final_" + tag + ".json"
                         : ckpt + ".eval_" + tag + ".json";
  }
  if (a.count("json")) out = a["json"].as<std::string>();
  // a bad output path fails now, not after the evaluation
  util::check_output_path(out, "eval");

  // the checkpoint carries its run's resolved config and its benchmark
  CheckpointReader r(ckpt);
  auto s = checkpoint_setup(r, a.count("benchmark") ? a["benchmark"].as<std::string>() : "");
  if (a.count("episodes"))
    s->table.set_text("eval_episodes", std::to_string(a["episodes"].as<int>()), "--episodes");
  if (a.count("threads"))
    s->table.set_text("threads", std::to_string(a["threads"].as<int>()), "--threads");
  const std::string trained_on = s->train.assets;
  if (other_scenes) s->table.set_text("assets", assets_override, "--assets");
  omp_set_num_threads(s->train.threads);
  auto learner = s->backend->make_learner(s->train);
  learner->load(r, false);

  EvalResult res = evaluate(*s->backend, *learner, s->train, a["index"].as<uint64_t>());
  nlohmann::json j = eval_json(res, s->backend->task_names(), (int64_t)r.header.env_steps,
                               (int64_t)r.header.updates);
  const nlohmann::json tv = task_vectors_json(*learner, s->backend->task_names());
  if (!tv.is_null()) j["task_vectors"] = tv;
  j["checkpoint"] = ckpt;
  j["benchmark"] = s->train.benchmark;
  j["task_order"] = s->backend->task_names();  // "tasks" is keyed by name
  j["success_definition"] = "success at any step within episode_length steps";
  j["episode_length"] = s->train.episode_length;
  j["deterministic"] = true;
  // the scenes evaluated on and those trained on ("ours" or the assets folder)
  j["assets"] = s->train.assets.empty() ? "ours" : s->train.assets;
  j["trained_on_assets"] = trained_on.empty() ? "ours" : trained_on;
  std::string text = j.dump(2) + "\n";
  util::write_file_atomic(out, text.data(), text.size());
  std::printf("%s", text.c_str());
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

}  // namespace app
