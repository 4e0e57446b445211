// Restoring a trained learner from a checkpoint.
#include "train/from_checkpoint.h"

#include <nlohmann/json.hpp>

#include "train/benchmark_key.h"
#include "util/error.h"

namespace app {

nlohmann::json checkpoint_config(const CheckpointReader& r) {
  nlohmann::json cj;
  try {
    cj = nlohmann::json::parse(r.section("config").get_string());
  } catch (const nlohmann::json::exception&) {
    util::fail("%s: config section is not valid JSON", r.path().c_str());
  }
  if (!cj.is_object()) util::fail("%s: config section is not a JSON object", r.path().c_str());
  return cj;
}

std::unique_ptr<Setup> checkpoint_setup(const CheckpointReader& r,
                                        const std::string& asked_benchmark) {
  nlohmann::json cj = checkpoint_config(r);
  const env::Benchmark trained = checkpoint_benchmark(r, cj);
  require_same_benchmark(r.path(), trained, asked_benchmark);
  const auto backend = cj.find("backend");
  auto s =
      make_setup(backend != cj.end() && backend->is_string() ? backend->get<std::string>() : "mt10",
                 "paco", "paper", trained.text());
  cj.erase("build");
  s->table.apply_json(cj, r.path() + " [config]");
  // the config's own key says the same as the record (a record without the key: an old config)
  if (s->train.benchmark != trained.text())
    util::fail("%s: its config names benchmark '%s' but its record says %s", r.path().c_str(),
               s->train.benchmark.c_str(), benchmark_label(trained).c_str());
  return s;
}

RestoredLearner restore_learner(const std::string& ckpt, const std::string& asked_benchmark) {
  CheckpointReader r(ckpt);
  RestoredLearner out;
  out.setup = checkpoint_setup(r, asked_benchmark);
  out.learner = out.setup->backend->make_learner(out.setup->train);
  out.learner->load(r, false);
  out.header = r.header;
  return out;
}

std::string latest_checkpoint_of_run(const std::string& run_dir) {
  const std::string ckpt = read_latest(run_dir + "/ckpt");
  if (ckpt.empty())
    util::fail("%s/ckpt/latest: missing (no checkpoint in this run yet)", run_dir.c_str());
  return ckpt;
}

}  // namespace app
