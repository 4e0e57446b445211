// A learner restored from a checkpoint with its run's resolved config (for the commands that use
// a trained policy: eval, analyse, export, render).
#pragma once
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "run/checkpoint.h"
#include "train/backend.h"
#include "train/trainer.h"

namespace app {

struct RestoredLearner {
  std::unique_ptr<Setup> setup;      // the run's config (every key as it was trained)
  std::unique_ptr<Learner> learner;  // parameters, w and alpha as saved (no replay)
  CheckpointHeader header;           // env steps and updates at the checkpoint
};

// a checkpoint's "config" section (its run's resolved config) as JSON; one-line error if it is not
nlohmann::json checkpoint_config(const CheckpointReader& r);

// the setup of the run that wrote a checkpoint: its config on the benchmark the checkpoint
// records (checkpoint_benchmark); a run that asks for another benchmark (`asked_benchmark`, a
// benchmark text; "" asks for none) is refused in one line
std::unique_ptr<Setup> checkpoint_setup(const CheckpointReader& r,
                                        const std::string& asked_benchmark = "");

// read and verify `ckpt`, rebuild its run's setup and the learner, load the learner's state; a
// missing, corrupted or foreign file, or one of another benchmark than `asked_benchmark` (if
// given), is a one-line util::Error
RestoredLearner restore_learner(const std::string& ckpt, const std::string& asked_benchmark = "");

// the checkpoint a --run DIR names (DIR/ckpt/latest); one-line error when there is none yet
std::string latest_checkpoint_of_run(const std::string& run_dir);

}  // namespace app
