// Transfer on a frozen Phi (the paper's appendix "PaCo-based transfer learning"): a new task T
// learns only its own task vector w_T (and its alpha) on the parameter sets Phi of a trained PaCo
// checkpoint, whose sets stay frozen; --grow K' appends K' - K new, trainable sets.
//
// How it is built: a transfer run is an ordinary training run (its folder, logs, checkpoints and
// resume are train's) whose config is the source run's with
//   benchmark = T (one task), sac.K = K', sac.frozen_sets = K (the source's sets learn nothing),
//   transfer.from = the source checkpoint (absolute path), transfer.from_hash = its hash;
// when such a run starts fresh, the trainer copies the source's sets into sets [0, K) of every
// compositional layer (and its other layers whole) of the actor, the critics and the target
// critics; alpha_T and the new sets start from the learner's own initialisation (seeded), and
// so does w_T without --grow. With --grow w_T is fixed (sac.learn_w = false) on the new sets
// alone (0 on the K frozen ones, 1 / (K' - K) on each new one): the new task trains a fresh
// network on the new sets, the paper's "train on a new parameter set and merge";
// --set sac.learn_w=true lets w_T learn from there and draw the frozen sets in.
// The old tasks are not in the transfer run at all, so nothing can change their Phi or w. At the
// end, RUN/merged.ckpt holds the source's tasks and T on the K' sets (the old tasks' w padded
// with zeros in the new coordinates, so their policies are the source's): a checkpoint every
// command that reads one (eval, render, analyse, subspace) can use.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "train/backend.h"
#include "train/trainer.h"

namespace app {

// the transfer keys transfer.from and transfer.from_hash (registered into every setup's table by
// make_setup, so any command reads a transfer run's config)
void add_transfer_fields(ConfigTable& t, Setup::Transfer* k);

// "crc32c:XXXXXXXX size:N" of a file's bytes; unreadable -> one-line util::Error
std::string file_hash(const std::string& path);

// a transfer run's setup from the source checkpoint, the new task and K' (0: the source's K); a
// source without w, with a one-hot task id in its inputs, with the task already among its tasks,
// or K' < K is a one-line util::Error. The caller applies its flags (run_dir, env_steps, ...)
std::unique_ptr<Setup> make_transfer_setup(const std::string& from_ckpt, const std::string& task,
                                           int grow);

// copy the source's parameter sets into a freshly built transfer learner (the trainer calls it
// for a new run whose setup names transfer.from); a source file that changed since the run was
// made (hash) is a one-line util::Error
void init_transfer_learner(Learner& learner, const Setup& s);

// the source's tasks plus the transfer's task on the transfer's K' sets, from a transfer run's
// checkpoint, written to `out`: returns false (nothing written, *why says why) where the source's
// benchmark draws its goals otherwise than a task list (mt10, mt1:...), since a list with T added
// would give the old tasks other goals
bool write_merged_checkpoint(const std::string& transfer_ckpt, const std::string& out,
                             std::string* why);

}  // namespace app
