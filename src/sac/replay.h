// Replay: one preallocated ring per task. Sampling draws the same number of rows from every task,
// so a batch comes grouped by task (rows of task 0, then task 1, ...), as the per-task GEMMs need.
// Time-limit truncation is not terminal: the trainer stores terminal = 0 there, and the update
// bootstraps from next_obs.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "util/aligned.h"
#include "util/bytes.h"
#include "util/memory.h"
#include "util/rng.h"

namespace sac {

// a task-grouped batch of transitions (rows [t*rows_per_task, (t+1)*rows_per_task) are task t)
struct Batch {
  int num_tasks = 0, rows_per_task = 0, obs_dim = 0, act_dim = 0;
  util::FloatBuffer obs;       // (N, obs_dim)
  util::FloatBuffer act;       // (N, act_dim)
  util::FloatBuffer reward;    // (N)
  util::FloatBuffer next_obs;  // (N, obs_dim)
  util::FloatBuffer terminal;  // (N) 1 = true terminal (no bootstrap), 0 otherwise
  int rows() const { return num_tasks * rows_per_task; }
  // allocate every buffer for the given shape (done once, outside the hot loop)
  void resize(int tasks, int per_task, int obs_d, int act_d);
};

class Replay {
 public:
  // capacity_total is split evenly over the tasks; `seed` derives the replay's own rng stream
  Replay(int num_tasks, int obs_dim, int act_dim, int64_t capacity_total, uint64_t seed);

  // store one transition of `task` (overwrites the oldest once its ring is full)
  void add(int task, const float* obs, const float* act, float reward, const float* next_obs,
           bool terminal);
  // draw batch->rows_per_task rows per task uniformly with replacement; no allocation inside
  void sample(Batch* batch);

  int num_tasks() const { return num_tasks_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  int64_t capacity_per_task() const { return cap_; }
  int64_t size(int task) const { return size_[task]; }
  int64_t total_size() const;
  // bytes of transition storage reserved (pages are touched only as rows are written)
  int64_t reserved_bytes() const { return (int64_t)num_tasks_ * cap_ * row_floats() * 4; }
  // the bytes a replay of this shape reserves, before it is built (a sweep's memory plan)
  static int64_t planned_bytes(int num_tasks, int obs_dim, int act_dim, int64_t capacity_total) {
    return (int64_t)num_tasks * (capacity_total / num_tasks) * (2 * obs_dim + act_dim + 2) * 4;
  }

  // checkpoint: the full contents, cursors and rng state
  void save(util::ByteWriter& out) const;
  // restore what save() wrote; a shape mismatch or a short section is a util::Error
  void load(util::ByteReader& in);

  const util::Rng& rng() const { return rng_; }

 private:
  int row_floats() const { return 2 * obs_dim_ + act_dim_ + 2; }  // obs, act, r, next_obs, term
  float* row(int task, int64_t slot) {
    return data_.get() + ((int64_t)task * cap_ + slot) * row_floats();
  }
  const float* row(int task, int64_t slot) const {
    return data_.get() + ((int64_t)task * cap_ + slot) * row_floats();
  }

  int num_tasks_, obs_dim_, act_dim_;
  int64_t cap_;                    // rows per task ring
  util::MemoryCharge charge_;      // the ring's bytes, charged to the memory budget up front
  std::unique_ptr<float[]> data_;  // (T, cap, 2*obs + act + 2) packed rows, not zero-filled
  std::vector<int64_t> size_;      // (T) rows stored per task
  std::vector<int64_t> cursor_;    // (T) next slot to write per task
  util::Rng rng_;
};

}  // namespace sac
