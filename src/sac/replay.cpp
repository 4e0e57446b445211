#include "sac/replay.h"

#include <cstring>
#include <string>

#include "util/error.h"

namespace sac {

namespace {
const uint64_t kReplayMagic = 0x32305950455250ull;  // "PREPY02" tag of the save format
}  // namespace

void Batch::resize(int tasks, int per_task, int obs_d, int act_d) {
  num_tasks = tasks;
  rows_per_task = per_task;
  obs_dim = obs_d;
  act_dim = act_d;
  const size_t n = (size_t)tasks * per_task;
  obs.assign(n * obs_d, 0.f);
  act.assign(n * act_d, 0.f);
  reward.assign(n, 0.f);
  next_obs.assign(n * obs_d, 0.f);
  terminal.assign(n, 0.f);
}

Replay::Replay(int num_tasks, int obs_dim, int act_dim, int64_t capacity_total, uint64_t seed)
    : num_tasks_(num_tasks), obs_dim_(obs_dim), act_dim_(act_dim) {
  if (num_tasks < 1 || obs_dim < 1 || act_dim < 1)
    util::fail("replay: tasks, obs_dim and act_dim must be >= 1 (got %d, %d, %d)", num_tasks,
               obs_dim, act_dim);
  if (capacity_total < num_tasks)
    util::fail("replay: capacity %lld is smaller than the number of tasks %d",
               (long long)capacity_total, num_tasks);
  cap_ = capacity_total / num_tasks;
  // charged in full now (the rows fill it over the run), then new[] without value-init: the OS
  // maps pages only as rows are written
  const std::string what =
      util::fmt("the replay (%lld transitions)", (long long)(cap_ * num_tasks));
  charge_ = util::MemoryCharge((size_t)reserved_bytes(), what.c_str());
  data_.reset(new float[(size_t)num_tasks * cap_ * row_floats()]);
  size_.assign(num_tasks, 0);
  cursor_.assign(num_tasks, 0);
  rng_ = util::Rng::stream(seed, "replay");
}

int64_t Replay::total_size() const {
  int64_t s = 0;
  for (int64_t v : size_) s += v;
  return s;
}

void Replay::add(int task, const float* obs, const float* act, float reward, const float* next_obs,
                 bool terminal) {
  PACO_CHECK(task >= 0 && task < num_tasks_, "replay add: task out of range");
  float* r = row(task, cursor_[task]);
  // packed row: obs | act | reward | next_obs | terminal
  std::memcpy(r, obs, sizeof(float) * obs_dim_);
  std::memcpy(r + obs_dim_, act, sizeof(float) * act_dim_);
  r[obs_dim_ + act_dim_] = reward;
  std::memcpy(r + obs_dim_ + act_dim_ + 1, next_obs, sizeof(float) * obs_dim_);
  r[2 * obs_dim_ + act_dim_ + 1] = terminal ? 1.f : 0.f;
  cursor_[task] = (cursor_[task] + 1) % cap_;
  if (size_[task] < cap_) ++size_[task];
}

void Replay::sample(Batch* b) {
  PACO_CHECK(b->num_tasks == num_tasks_ && b->obs_dim == obs_dim_ && b->act_dim == act_dim_,
             "replay sample: batch shape does not match the replay");
  for (int t = 0; t < num_tasks_; ++t)
    if (size_[t] == 0) util::fail("replay sample: task %d has no transitions yet", t);
  // draw rows task by task, in task order (one rng stream: thread-count independent)
  int n = 0;
  for (int t = 0; t < num_tasks_; ++t) {
    for (int i = 0; i < b->rows_per_task; ++i, ++n) {
      const float* r = row(t, (int64_t)rng_.below((uint64_t)size_[t]));
      std::memcpy(&b->obs[(size_t)n * obs_dim_], r, sizeof(float) * obs_dim_);
      std::memcpy(&b->act[(size_t)n * act_dim_], r + obs_dim_, sizeof(float) * act_dim_);
      b->reward[n] = r[obs_dim_ + act_dim_];
      std::memcpy(&b->next_obs[(size_t)n * obs_dim_], r + obs_dim_ + act_dim_ + 1,
                  sizeof(float) * obs_dim_);
      b->terminal[n] = r[2 * obs_dim_ + act_dim_ + 1];
    }
  }
}

void Replay::save(util::ByteWriter& out) const {
  // header: magic, shape, cursors, rng; then each task's stored rows in slot order
  out.put(kReplayMagic);
  for (int32_t v : {num_tasks_, obs_dim_, act_dim_}) out.put(v);
  out.put(cap_);
  out.put_vector(size_);
  out.put_vector(cursor_);
  out.put(rng_);
  for (int t = 0; t < num_tasks_; ++t) out.put_array(row(t, 0), (size_t)size_[t] * row_floats());
}

void Replay::load(util::ByteReader& in) {
  if (in.get<uint64_t>() != kReplayMagic)
    util::fail("replay load: not a replay section (bad magic)");
  int32_t shape[3];
  for (int32_t& v : shape) v = in.get<int32_t>();
  const int64_t cap = in.get<int64_t>();
  if (shape[0] != num_tasks_ || shape[1] != obs_dim_ || shape[2] != act_dim_ || cap != cap_)
    util::fail(
        "replay load: saved shape tasks=%d obs=%d act=%d cap=%lld does not match "
        "tasks=%d obs=%d act=%d cap=%lld",
        shape[0], shape[1], shape[2], (long long)cap, num_tasks_, obs_dim_, act_dim_,
        (long long)cap_);
  std::vector<int64_t> size(num_tasks_), cursor(num_tasks_);
  in.get_array(size.data(), size.size());
  in.get_array(cursor.data(), cursor.size());
  for (int t = 0; t < num_tasks_; ++t)
    if (size[t] < 0 || size[t] > cap_ || cursor[t] < 0 || cursor[t] >= cap_ ||
        (size[t] < cap_ && cursor[t] != size[t]))
      util::fail("replay load: task %d has inconsistent size %lld / cursor %lld", t,
                 (long long)size[t], (long long)cursor[t]);
  rng_ = in.get<util::Rng>();
  for (int t = 0; t < num_tasks_; ++t) in.get_array(row(t, 0), (size_t)size[t] * row_floats());
  size_ = size;
  cursor_ = cursor;
}

}  // namespace sac
