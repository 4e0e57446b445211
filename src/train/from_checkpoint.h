// A learner restored from a checkpoint with its run's resolved config (for the commands that use
// a trained policy: eval, analyse, export, render).
#pragma once
#include <memory>
#include <string>

#include "run/checkpoint.h"
#include "train/backend.h"
#include "train/trainer.h"

namespace app {

struct RestoredLearner {
  std::unique_ptr<Setup> setup;      // the run's config (every key as it was trained)
  std::unique_ptr<Learner> learner;  // parameters, w and alpha as saved (no replay)
  CheckpointHeader header;           // env steps and updates at the checkpoint
};

// read and verify `ckpt`, rebuild its run's setup and the learner, load the learner's state; a
// missing, corrupted or foreign file is a one-line util::Error
RestoredLearner restore_learner(const std::string& ckpt);

// the checkpoint a --run DIR names (DIR/ckpt/latest); one-line error when there is none yet
std::string latest_checkpoint_of_run(const std::string& run_dir);

}  // namespace app
