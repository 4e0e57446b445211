#include "env/vec_env.h"

#include <cmath>
#include <cstring>
#include <map>

#include "env/registry.h"
#include "env/task_vectors.h"
#include "util/clock.h"
#include "util/error.h"
#include "util/rng.h"

namespace env {

//---- construction ----

VecEnv::VecEnv(const VecEnvConfig& cfg) : cfg_(cfg) {
  if (cfg_.max_steps < 1 || cfg_.max_steps > 500)
    util::fail("env: max steps %d out of range (expected 1..500)", cfg_.max_steps);
  if (cfg_.threads < 1) cfg_.threads = 1;
  // one instance per benchmark task unless the instances are listed; each must be in the list
  const Benchmark& bench = cfg_.benchmark;
  std::vector<std::string> names = cfg_.tasks.empty() ? bench.tasks() : cfg_.tasks;
  if (names.empty()) util::fail("env: no task instances");
  for (const std::string& name : names)
    if (bench.index(name) < 0)
      util::fail("env: task '%s' is not in the benchmark '%s'", name.c_str(), bench.text().c_str());
  n_ = (int)names.size();

  // load each scene once, then give every instance its own model copy (tasks edit body_pos)
  std::map<std::string, mjModel*> loaded;
  try {
    for (int i = 0; i < n_; ++i) {
      std::unique_ptr<Task> task = make_task(names[i]);
      std::string path = scene_path(*task, cfg_.assets);
      auto it = loaded.find(path);
      if (it == loaded.end()) it = loaded.emplace(path, load_model(path)).first;
      mjModel* copy = mj_copyModel(nullptr, it->second);
      task_index_.push_back(bench.index(names[i]));
      sampling_.push_back(*sampling_spec(names[i]));
      envs_.push_back(std::make_unique<SawyerEnv>(std::move(task), copy, path));
    }
  } catch (...) {
    for (auto& kv : loaded) mj_deleteModel(kv.second);
    throw;
  }
  for (auto& kv : loaded) mj_deleteModel(kv.second);

  // instance streams; the mt10_fixed choice is the first draw of each stream
  goal_vectors_ = bench.task_vectors();
  if (!cfg_.stream_ids.empty() && (int)cfg_.stream_ids.size() != n_)
    util::fail("vec env: %zu stream ids for %d instances", cfg_.stream_ids.size(), n_);
  for (int i = 0; i < n_; ++i)
    rng_.push_back(util::Rng::stream(cfg_.seed, "env",
                                     cfg_.stream_ids.empty() ? (uint64_t)i : cfg_.stream_ids[i]));
  fixed_index_.assign(n_, 0);
  if (cfg_.variation == Variation::mt10_fixed)
    for (int i = 0; i < n_; ++i) fixed_index_[i] = (int32_t)rng_[i].below(kGoalsPerTask);

  // batch buffers, allocated once
  stats_.assign(n_, InstanceStats{});
  vec_.assign((size_t)n_ * 6, 0.0);
  obs_d_.assign((size_t)n_ * kObsDim, 0.0);
  obs_.assign((size_t)n_ * kObsDim, 0.f);
  next_obs_.assign((size_t)n_ * kObsDim, 0.f);
  reward_.assign(n_, 0.f);
  success_.assign(n_, 0);
  terminated_.assign(n_, 0);
  truncated_.assign(n_, 0);
  ep_success_.assign(n_, 0);
  ep_return_.assign(n_, 0.0);
  ep_length_.assign(n_, 0);
  ep_first_success_.assign(n_, -1);
  info_.assign(n_, StepInfo{});
  step_cost_.assign(n_, 0.0);
  step_seconds_.assign(n_, 0.0);
  order_.resize(n_);
  for (int i = 0; i < n_; ++i) order_[i] = i;
  reset_all();
}

VecEnv::~VecEnv() = default;

//---- reset ----

void VecEnv::reset_instance(int i) {
  // the next task vector by the variation mode
  double* v = vec_.data() + (size_t)i * 6;
  int t = task_index_[i];
  if (cfg_.variation == Variation::fresh) {
    fresh_task_vector(sampling_[i], rng_[i], v);
  } else {
    int g = cfg_.variation == Variation::mt10_rand ? (int)rng_[i].below(kGoalsPerTask)
                                                   : fixed_index_[i];
    std::memcpy(v, &goal_vectors_[((size_t)t * kGoalsPerTask + g) * 6], 6 * sizeof(double));
  }
  envs_[i]->reset(v, obs_d_.data() + (size_t)i * kObsDim);
}

//---- the thread schedule ----

void VecEnv::clear_step_seconds() { std::fill(step_seconds_.begin(), step_seconds_.end(), 0.0); }

template <class Body>
void VecEnv::for_instances(bool is_step, Body&& body) {
  // a step's body(i) timed into the instance's running mean (weight 1/8 for the newest) and sum,
  // in the thread's CPU seconds (a preemption on a busy machine does not count)
  auto timed = [&](int i) {
    if (!is_step) return body(i);
    const double t0 = util::thread_cpu_seconds();
    body(i);
    const double dt = util::thread_cpu_seconds() - t0;
    step_seconds_[i] += dt;
    step_cost_[i] = step_cost_[i] > 0 ? step_cost_[i] + (dt - step_cost_[i]) * 0.125 : dt;
  };
  if (cfg_.threads <= 1) {
    for (int i = 0; i < n_; ++i) timed(i);
  } else if (schedule_ == Schedule::round_robin) {
    // the fixed split: instance i on thread i mod threads
#pragma omp parallel for schedule(static, 1) num_threads(cfg_.threads)
    for (int i = 0; i < n_; ++i) timed(i);
  } else {
    // one instance at a time to whichever thread is free, costliest first
#pragma omp parallel for schedule(dynamic, 1) num_threads(cfg_.threads)
    for (int k = 0; k < n_; ++k) timed(order_[k]);
  }
  if (!is_step) return;
  // order_ by decreasing cost again: an insertion sort, nearly sorted already (about N compares)
  for (int a = 1; a < n_; ++a) {
    const int32_t i = order_[a];
    int b = a;
    for (; b > 0 && step_cost_[order_[b - 1]] < step_cost_[i]; --b) order_[b] = order_[b - 1];
    order_[b] = i;
  }
}

//---- reset of every instance ----

void VecEnv::reset_all() {
  for_instances(false, [&](int i) {
    reset_instance(i);
    const double* o = obs_d_.data() + (size_t)i * kObsDim;
    for (int k = 0; k < kObsDim; ++k)
      obs_[(size_t)i * kObsDim + k] = next_obs_[(size_t)i * kObsDim + k] = (float)o[k];
    reward_[i] = 0;
    success_[i] = terminated_[i] = truncated_[i] = ep_success_[i] = 0;
    ep_return_[i] = 0;
    ep_length_[i] = 0;
    ep_first_success_[i] = -1;
    info_[i] = StepInfo{};
  });
}

//---- step ----

static bool all_finite(const double* x, int n) {
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(x[k])) return false;
  return true;
}

static int warning_total(const mjData* d) {
  int s = 0;
  for (int k = 0; k < mjNWARNING; ++k) s += d->warning[k].number;
  return s;
}

void VecEnv::step_instance(int i, const float* act_f) {
  SawyerEnv& e = *envs_[i];
  double* obs = obs_d_.data() + (size_t)i * kObsDim;

  // a new episode began at the end of the previous step: restart its bookkeeping
  if (truncated_[i]) {
    ep_return_[i] = 0;
    ep_length_[i] = 0;
    ep_first_success_[i] = -1;
    ep_success_[i] = 0;
  }

  // sanitise: non-finite components -> 0 (counted)
  double act[4];
  bool bad = false;
  for (int k = 0; k < 4; ++k) {
    double a = act_f[k];
    if (!std::isfinite(a)) a = 0, bad = true;
    act[k] = a;
  }
  if (bad) ++stats_[i].nan_action_steps;

  // step; a new MuJoCo warning or a non-finite state counts as divergence
  const mjData* d = e.sim().d;
  int warnings_before = warning_total(d);
  double next[kObsDim];
  StepInfo info;
  e.step(act, next, &info);
  const mjModel* m = e.sim().m;
  bool diverged = warning_total(d) > warnings_before || !all_finite(d->qpos, m->nq) ||
                  !all_finite(d->qvel, m->nv) || !all_finite(next, kObsDim) ||
                  !std::isfinite(info.reward);

  float* no = next_obs_.data() + (size_t)i * kObsDim;
  if (diverged) {
    // report the last good observation, no reward, and end the episode
    ++stats_[i].divergences;
    for (int k = 0; k < kObsDim; ++k) no[k] = (float)obs[k];
    info = StepInfo{};
    reward_[i] = 0;
    success_[i] = 0;
    ++ep_length_[i];
    truncated_[i] = 1;
  } else {
    for (int k = 0; k < kObsDim; ++k) no[k] = (float)next[k];
    reward_[i] = (float)info.reward;
    success_[i] = info.success;
    ++ep_length_[i];
    ep_return_[i] += info.reward;
    if (info.success && !ep_success_[i]) {
      ep_success_[i] = 1;
      ep_first_success_[i] = ep_length_[i];
    }
    truncated_[i] = ep_length_[i] >= cfg_.max_steps;
    std::memcpy(obs, next, sizeof(next));
  }
  info_[i] = info;
  terminated_[i] = 0;

  // auto-reset at episode end: obs becomes the new episode's first observation
  if (truncated_[i]) {
    ++stats_[i].episodes;
    reset_instance(i);
  }
  float* oo = obs_.data() + (size_t)i * kObsDim;
  for (int k = 0; k < kObsDim; ++k) oo[k] = (float)obs[k];
}

void VecEnv::step(const float* actions) {
  // by the schedule (see vec_env.h); each instance owns its state and RNG stream, so which thread
  // steps it, and when, changes no result
  for_instances(true, [&](int i) { step_instance(i, actions + (size_t)i * kActDim); });
}

//---- checkpoints ----

namespace {

constexpr uint64_t kStateMagic = 0x32564543454f4350ull;  // "PCOECEV2"

}  // namespace

uint64_t VecEnv::scene_hash() const {
  uint64_t h = util::fnv1a64(nullptr, 0);
  for (int i = 0; i < n_; ++i) {
    uint64_t m = envs_[i]->model_hash();
    h = util::fnv1a64(&m, sizeof(m), h);
  }
  return h;
}

void VecEnv::save_state(util::ByteWriter& w) const {
  w.put(kStateMagic);
  w.put((int32_t)n_);
  for (int i = 0; i < n_; ++i) {
    SawyerEnv& e = *envs_[i];
    const mjModel* m = e.sim().m;
    const mjData* d = e.sim().d;
    // layout check values
    int32_t dims[8] = {task_index_[i], m->nq, m->nv, m->na, m->nu, m->nmocap, m->nbody, m->nsite};
    w.put(dims);
    // physics state and the model fields tasks edit at reset
    w.put(d->time);
    w.put_array(d->qpos, m->nq);
    w.put_array(d->qvel, m->nv);
    w.put_array(d->act, m->na);
    w.put_array(d->ctrl, m->nu);
    w.put_array(d->mocap_pos, 3 * m->nmocap);
    w.put_array(d->mocap_quat, 4 * m->nmocap);
    w.put_array(d->qacc_warmstart, m->nv);
    w.put_array(m->body_pos, 3 * m->nbody);
    w.put_array(m->body_quat, 4 * m->nbody);
    w.put_array(m->site_pos, 3 * m->nsite);
    // base and task episode state
    w.put_array(e.sim().init_tcp, 3);
    w.put_array(e.task().target(), 3);
    EpisodeState es = e.task().episode_state();
    w.put_array(es.data, es.n);
    w.put_array(const_cast<SawyerEnv&>(e).prev_frame(), 18);
    w.put((int32_t)e.path_length());
    // vec-env bookkeeping
    w.put_array(obs_d_.data() + (size_t)i * kObsDim, kObsDim);
    w.put_array(vec_.data() + (size_t)i * 6, 6);
    w.put(rng_[i]);
    w.put(stats_[i]);
    w.put(fixed_index_[i]);
    w.put(ep_return_[i]);
    w.put(ep_length_[i]);
    w.put(ep_first_success_[i]);
    w.put(ep_success_[i]);
    w.put(truncated_[i]);
  }
}

void VecEnv::load_state(util::ByteReader& r) {
  if (r.get<uint64_t>() != kStateMagic) util::fail("env state: not a VecEnv state (bad magic)");
  int32_t n = r.get<int32_t>();
  if (n != n_) util::fail("env state: %d instances, this env has %d", n, n_);
  std::vector<double> warm, qpos;
  for (int i = 0; i < n_; ++i) {
    SawyerEnv& e = *envs_[i];
    mjModel* m = e.sim().m;
    mjData* d = e.sim().d;
    int32_t dims[8];
    r.raw(dims, sizeof(dims));
    int32_t want[8] = {task_index_[i], m->nq, m->nv, m->na, m->nu, m->nmocap, m->nbody, m->nsite};
    if (std::memcmp(dims, want, sizeof(dims)) != 0)
      util::fail(
          "env state: instance %d has another task or scene layout (scene files changed "
          "since the checkpoint was written?)",
          i);
    d->time = r.get<double>();
    r.get_array(d->qpos, m->nq);
    r.get_array(d->qvel, m->nv);
    r.get_array(d->act, m->na);
    r.get_array(d->ctrl, m->nu);
    r.get_array(d->mocap_pos, 3 * m->nmocap);
    r.get_array(d->mocap_quat, 4 * m->nmocap);
    warm.resize(m->nv);
    r.get_array(warm.data(), m->nv);
    r.get_array(m->body_pos, 3 * m->nbody);
    r.get_array(m->body_quat, 4 * m->nbody);
    r.get_array(m->site_pos, 3 * m->nsite);
    r.get_array(e.sim().init_tcp, 3);
    r.get_array(e.task().target_mut(), 3);
    EpisodeState es = e.task().episode_state();
    r.get_array(es.data, es.n);
    r.get_array(e.prev_frame(), 18);
    e.set_path_length(r.get<int32_t>());
    r.get_array(obs_d_.data() + (size_t)i * kObsDim, kObsDim);
    r.get_array(vec_.data() + (size_t)i * 6, 6);
    rng_[i] = r.get<util::Rng>();
    stats_[i] = r.get<InstanceStats>();
    fixed_index_[i] = r.get<int32_t>();
    ep_return_[i] = r.get<double>();
    ep_length_[i] = r.get<int32_t>();
    ep_first_success_[i] = r.get<int32_t>();
    ep_success_[i] = r.get<uint8_t>();
    truncated_[i] = r.get<uint8_t>();
    // derived quantities from the restored state; keep the saved warm start and the saved qpos
    // (mj_forward normalises free-joint quaternions in place, which changes their last bits)
    qpos.assign(d->qpos, d->qpos + m->nq);
    mj_forward(m, d);
    std::memcpy(d->qacc_warmstart, warm.data(), sizeof(double) * m->nv);
    std::memcpy(d->qpos, qpos.data(), sizeof(double) * m->nq);
    const double* o = obs_d_.data() + (size_t)i * kObsDim;
    for (int k = 0; k < kObsDim; ++k) obs_[(size_t)i * kObsDim + k] = (float)o[k];
  }
}

}  // namespace env
