// subspace --ckpt FILE | --run DIR [--samples 36] [--episodes N] [--out DIR]: the paper's
// policy-subspace study (§5.4, Fig. 3a) on a K = 2 PaCo checkpoint. Every task acts with
// w = (cos a, sin a) at evenly spaced angles a, evaluated as `eval` does (deterministic actions,
// the same evaluation episodes at every angle), and once with its learned w; writes
// subspace.csv, subspace.json and subspace.svg (analyse/subspace.h).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <cxxopts.hpp>
#include <omp.h>

#include "analyse/subspace.h"
#include "cli/commands.h"
#include "train/eval.h"
#include "train/from_checkpoint.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

int cmd_subspace(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 subspace",
                        "Policies on the unit circle of a K = 2 PaCo model, on each of its tasks.");
  opts.add_options()("ckpt", "checkpoint file", cxxopts::value<std::string>())(
      "run", "run folder: its latest checkpoint", cxxopts::value<std::string>())(
      "samples", "angles on the circle (evenly spaced from 0)",
      cxxopts::value<int>()->default_value("36"))(
      "episodes", "evaluation episodes per task and angle (default: the run's eval_episodes)",
      cxxopts::value<int>())("index", "evaluation stream index (the same episodes at every angle)",
                             cxxopts::value<uint64_t>()->default_value("1000000"))(
      "out", "output folder (default: RUN/subspace, or FILE.subspace)",
      cxxopts::value<std::string>())("title",
                                     "title of the figure (default: the run's or file's name)",
                                     cxxopts::value<std::string>())(
      "threads", "OpenMP threads", cxxopts::value<int>())("h,help", "show the flags");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("subspace: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("subspace: unexpected argument '%s'", a.unmatched()[0].c_str());
  if (a.count("run") + a.count("ckpt") != 1)
    util::fail("subspace: give exactly one of --run DIR or --ckpt FILE");
  const int samples = a["samples"].as<int>();
  if (samples < 1 || samples > 3600)
    util::fail("subspace: --samples must be in 1..3600 (got %d)", samples);
  std::string ckpt, out, source;
  if (a.count("run")) {
    source = a["run"].as<std::string>();
    ckpt = latest_checkpoint_of_run(source);
    out = source + "/subspace";
  } else {
    source = ckpt = a["ckpt"].as<std::string>();
    if (!util::file_exists(ckpt)) util::fail("subspace: checkpoint %s: no such file", ckpt.c_str());
    out = ckpt + ".subspace";
  }
  if (a.count("out")) out = a["out"].as<std::string>();

  RestoredLearner r = restore_learner(ckpt);
  Setup& s = *r.setup;
  if (a.count("episodes")) {
    const int e = a["episodes"].as<int>();
    if (e < 1 || e > 10000) util::fail("subspace: --episodes must be in 1..10000 (got %d)", e);
    s.table.set_text("eval_episodes", std::to_string(e), "--episodes");
  }
  if (a.count("threads"))
    s.table.set_text("threads", std::to_string(a["threads"].as<int>()), "--threads");
  omp_set_num_threads(s.train.threads);
  Learner& learner = *r.learner;
  int K = 0;
  const std::vector<float> learned = learner.task_vectors(&K);
  if (K != 2)
    util::fail("subspace: %s has %s; the circle needs K = 2 (train with --preset paco-subspace)",
               ckpt.c_str(), K == 0 ? "no task vectors w" : util::fmt("K = %d", K).c_str());
  util::make_dirs(out);
  const uint64_t index = a["index"].as<uint64_t>();

  analyse::SubspaceSweep sw;
  sw.tasks = s.backend->task_names();
  const int T = (int)sw.tasks.size();
  sw.episodes = s.train.eval_episodes;
  sw.learned_w.assign(learned.begin(), learned.end());
  // each task with its own learned w (the checkpoint as it is)
  const EvalResult base = evaluate(*s.backend, learner, s.train, index);
  sw.learned_success = base.success;
  sw.learned_return = base.ret;
  std::printf("subspace: %s, %d tasks, %d angles x %d episodes per task\n", ckpt.c_str(), T,
              samples, sw.episodes);
  // every task with w at each angle, on the same evaluation episodes
  sw.angle = analyse::circle_angles(samples);
  for (int i = 0; i < samples; ++i) {
    const float w[2] = {(float)std::cos(sw.angle[i]), (float)std::sin(sw.angle[i])};
    for (int t = 0; t < T; ++t)
      if (!learner.set_task_vector(t, w, 2)) util::fail("subspace: cannot set task %d's w", t);
    const EvalResult e = evaluate(*s.backend, learner, s.train, index);
    for (int t = 0; t < T; ++t) {
      sw.success.push_back(e.success[t]);
      sw.ret.push_back(e.ret[t]);
    }
    std::printf("  angle %6.1f deg: success", sw.angle[i] * 180.0 / M_PI);
    for (int t = 0; t < T; ++t) std::printf(" %s %.2f", sw.tasks[t].c_str(), e.success[t]);
    std::printf("\n");
    std::fflush(stdout);
  }
  // the files
  std::string title = source;
  while (!title.empty() && title.back() == '/') title.pop_back();
  title = "policy subspace: " + title.substr(title.find_last_of('/') + 1);
  if (a.count("title")) title = a["title"].as<std::string>();
  nlohmann::json j = analyse::subspace_json(sw);
  j["checkpoint"] = ckpt;
  j["env_steps"] = (int64_t)r.header.env_steps;
  j["eval_index"] = index;
  j["deterministic"] = true;
  const std::string csv = analyse::subspace_csv(sw), js = j.dump(2) + "\n",
                    svg = analyse::subspace_svg(sw, title);
  util::write_file_atomic(out + "/subspace.csv", csv.data(), csv.size());
  util::write_file_atomic(out + "/subspace.json", js.data(), js.size());
  util::write_file_atomic(out + "/subspace.svg", svg.data(), svg.size());
  std::printf("wrote %s/subspace.csv, subspace.json, subspace.svg\n", out.c_str());
  return 0;
}

}  // namespace app
