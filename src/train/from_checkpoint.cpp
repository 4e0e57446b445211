// Restoring a trained learner from a checkpoint.
#include "train/from_checkpoint.h"

#include <nlohmann/json.hpp>

#include "util/error.h"

namespace app {

RestoredLearner restore_learner(const std::string& ckpt) {
  CheckpointReader r(ckpt);
  nlohmann::json cj;
  try {
    cj = nlohmann::json::parse(r.section("config").get_string());
  } catch (const nlohmann::json::exception&) {
    util::fail("%s: config section is not valid JSON", ckpt.c_str());
  }
  RestoredLearner out;
  out.setup = make_setup(cj.value("backend", std::string("mt10")), "paco", "paper");
  cj.erase("build");
  out.setup->table.apply_json(cj, ckpt + " [config]");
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
