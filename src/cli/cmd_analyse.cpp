// analyse --run DIR | --ckpt FILE | --eval-json FILE: the w-space figures of a trained PaCo run
// (the tasks' w as CSV, their cosine heatmap, the 2-D PCA of w, and how w moved over the
// evaluations of a run).
#include <cstdio>
#include <fstream>
#include <string>

#include <cxxopts.hpp>
#include <nlohmann/json.hpp>

#include "analyse/w_space.h"
#include "cli/commands.h"
#include "env/registry.h"
#include "train/benchmark_key.h"
#include "train/eval.h"
#include "train/from_checkpoint.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

namespace {

// records written before task_vectors named its order: MT10 tasks in MT10 order, then the others
// in MT50 order, unknown names last
int task_rank(const std::string& name) {
  const int i = env::mt10_index(name);
  if (i >= 0) return i;
  const int j = env::mt50_index(name);
  return j >= 0 ? env::kMT10Count + j : 1000;
}

// every eval.jsonl record with task vectors, in order
void read_eval_history(const std::string& path, analyse::WSpace* ws) {
  std::ifstream in(path);
  if (!in) util::fail("%s: cannot read", path.c_str());
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    nlohmann::json rec;
    try {
      rec = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      util::fail("%s:%d: not a JSON line", path.c_str(), n);
    }
    analyse::add_snapshot(rec, util::fmt("%s:%d", path.c_str(), n), ws, task_rank);
  }
}

// the task vectors of a checkpoint's learner as one snapshot
void read_checkpoint(const std::string& ckpt, const std::string& asked_benchmark,
                     analyse::WSpace* ws) {
  RestoredLearner r = restore_learner(ckpt, asked_benchmark);
  const std::vector<std::string> names = r.setup->backend->task_names();
  nlohmann::json rec;
  rec["env_steps"] = (int64_t)r.header.env_steps;
  rec["tasks"] = names;
  rec["task_vectors"] = task_vectors_json(*r.learner, names);
  if (rec["task_vectors"].is_null())
    util::fail("%s: this method has no task vectors w (preset %s)", ckpt.c_str(),
               r.setup->train.preset.c_str());
  analyse::add_snapshot(rec, ckpt, ws);
}

}  // namespace

int cmd_analyse(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 analyse",
                        "The w-space figures of a PaCo run: w.csv, w_history.csv, cosine.svg, "
                        "pca.svg, pca_history.svg.");
  opts.add_options()("run",
                     "run folder: w at every evaluation (eval.jsonl), else its latest checkpoint",
                     cxxopts::value<std::string>())("ckpt", "a checkpoint: its learner's w",
                                                    cxxopts::value<std::string>())(
      "eval-json", "an eval JSON with task_vectors (e.g. eval_final.json)",
      cxxopts::value<std::string>())(
      "out", "output folder (default: RUN/analysis, or beside the file: FILE.analysis)",
      cxxopts::value<std::string>())("title",
                                     "title of the figures (default: the run's or file's name)",
                                     cxxopts::value<std::string>())(
      "benchmark",
      "the benchmark the run or checkpoint must have been trained on (another "
      "is refused)",
      cxxopts::value<std::string>())("h,help", "show the flags");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("analyse: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("analyse: unexpected argument '%s'", a.unmatched()[0].c_str());
  if (a.count("run") + a.count("ckpt") + a.count("eval-json") != 1)
    util::fail("analyse: give exactly one of --run DIR, --ckpt FILE or --eval-json FILE");
  analyse::WSpace ws;
  std::string source, out;
  const std::string asked = a.count("benchmark") ? a["benchmark"].as<std::string>() : "";
  if (!asked.empty() && a.count("eval-json"))
    util::fail("analyse: --benchmark checks a run or a checkpoint (--run or --ckpt)");
  if (a.count("run")) {
    source = a["run"].as<std::string>();
    out = source + "/analysis";
    // the run's benchmark (config.json) against the one asked for
    if (!asked.empty()) {
      const std::string path = source + "/config.json";
      if (!util::file_exists(path))
        util::fail("%s: missing (is %s a run folder?)", path.c_str(), source.c_str());
      std::ifstream in(path);
      nlohmann::json cj;
      try {
        in >> cj;
      } catch (const nlohmann::json::exception&) {
        util::fail("%s: not valid JSON", path.c_str());
      }
      if (!cj.is_object()) util::fail("%s: not a JSON object", path.c_str());
      require_same_benchmark(source, benchmark_of_text(benchmark_in_config(cj)), asked);
    }
    const std::string jsonl = source + "/eval.jsonl";
    if (util::file_exists(jsonl)) read_eval_history(jsonl, &ws);
    if (ws.history.empty()) read_checkpoint(latest_checkpoint_of_run(source), asked, &ws);
  } else if (a.count("ckpt")) {
    source = a["ckpt"].as<std::string>();
    out = source + ".analysis";
    read_checkpoint(source, asked, &ws);
  } else {
    source = a["eval-json"].as<std::string>();
    out = source + ".analysis";
    std::ifstream in(source);
    if (!in) util::fail("%s: cannot read", source.c_str());
    nlohmann::json rec;
    try {
      in >> rec;
    } catch (const nlohmann::json::exception&) {
      util::fail("%s: not valid JSON", source.c_str());
    }
    if (!analyse::add_snapshot(rec, source, &ws, task_rank))
      util::fail("%s: no task_vectors (a method without w?)", source.c_str());
  }
  if (a.count("out")) out = a["out"].as<std::string>();
  std::string title = source;
  while (!title.empty() && title.back() == '/') title.pop_back();
  title = title.substr(title.find_last_of('/') + 1);
  if (a.count("title")) title = a["title"].as<std::string>();
  const std::vector<std::string> files = analyse::write_w_space(ws, out, title);
  std::printf("analyse: %zu tasks, K = %d, %zu snapshot(s) of w\n", ws.tasks.size(), ws.K,
              ws.history.size());
  for (const std::string& f : files) std::printf("  %s\n", f.c_str());
  return 0;
}

}  // namespace app
