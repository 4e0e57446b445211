// The training loop, its checkpoints and resume.
#include "train/trainer.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "train/eval.h"
#include "run/progress.h"
#include "train/render_clips.h"
#include "util/error.h"
#include "util/bytes.h"
#include "util/fs.h"
#include "util/clock.h"

namespace app {

volatile std::sig_atomic_t g_stop_signal = 0;

static void on_stop_signal(int sig) { g_stop_signal = sig; }

// every loss, entropy, alpha and task loss of one update finite
static bool update_stats_finite(const UpdateStats& u) {
  bool ok = std::isfinite(u.critic_loss) && std::isfinite(u.actor_loss) && std::isfinite(u.entropy);
  for (float a : u.alpha) ok = ok && std::isfinite(a);
  for (float j : u.task_loss) ok = ok && std::isfinite(j);
  return ok;
}

void install_stop_handlers() {
  struct sigaction sa = {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// ---- setup ----

nlohmann::json Setup::resolved() const {
  nlohmann::json j = table.to_json();
  j["build"] = build_info(train);
  return j;
}

std::unique_ptr<Setup> make_setup(const std::string& backend_name, const std::string& preset,
                                  const std::string& profile) {
  auto s = std::make_unique<Setup>();
  s->backend = make_backend(backend_name);
  add_train_fields(s->table, s->train);
  s->backend->add_fields(s->table);
  s->table.set_text("backend", backend_name, "--backend");
  s->table.set_text("preset", preset, "--preset");
  s->backend->apply_preset(preset);
  apply_profile(s->table, profile);
  return s;
}

std::unique_ptr<Setup> load_run_setup(const std::string& run_dir) {
  std::string path = run_dir + "/config.json";
  std::ifstream in(path);
  if (!in) util::fail("%s: missing (is %s a run folder?)", path.c_str(), run_dir.c_str());
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    std::string m = e.what();
    util::fail("%s: not valid JSON (%s)", path.c_str(), m.c_str());
  }
  if (!j.is_object() || !j.contains("backend") || !j["backend"].is_string())
    util::fail("%s: no \"backend\" key", path.c_str());
  auto s = make_setup(j["backend"].get<std::string>(), "paco", "paper");
  j.erase("build");
  s->table.apply_json(j, path);
  return s;
}

// ---- state ----

void TrainerState::save(util::ByteWriter& w) const {
  for (int64_t v : {env_steps, vec_steps, updates, episodes, evals, next_log, next_eval, next_ckpt,
                    win_updates, win_masked, win_resets, total_masked, total_resets, last_eval_step})
    w.put(v);
  w.put(rng);
  w.put_vector(ep_return);
  w.put_vector(ep_success);
  w.put_vector(win_success);
  w.put_vector(win_return);
  w.put_vector(win_episodes);
  w.put_vector(win_alpha);
  w.put_vector(win_task_loss);
  for (double v : {win_critic, win_actor, win_entropy, last_eval_success}) w.put(v);
}

void TrainerState::load(util::ByteReader& r) {
  for (int64_t* v : {&env_steps, &vec_steps, &updates, &episodes, &evals, &next_log, &next_eval,
                     &next_ckpt, &win_updates, &win_masked, &win_resets, &total_masked,
                     &total_resets, &last_eval_step})
    *v = r.get<int64_t>();
  rng = r.get<util::Rng>();
  r.get_array(ep_return.data(), ep_return.size());
  r.get_array(ep_success.data(), ep_success.size());
  r.get_array(win_success.data(), win_success.size());
  r.get_array(win_return.data(), win_return.size());
  r.get_array(win_episodes.data(), win_episodes.size());
  r.get_array(win_alpha.data(), win_alpha.size());
  r.get_array(win_task_loss.data(), win_task_loss.size());
  for (double* v : {&win_critic, &win_actor, &win_entropy, &last_eval_success})
    *v = r.get<double>();
}

// ---- trainer ----

Trainer::Trainer(Setup& s, bool resume, const std::string& from_ckpt)
    : s_(s), c_(s.train), run_dir_(s.train.run_dir), ckpt_dir_(s.train.run_dir + "/ckpt") {
  omp_set_num_threads(c_.threads);
  // rendered clips need GL, ffmpeg and scenes: known now, not at the first clip
  check_video_ready(c_);
  task_names_ = s_.backend->task_names();
  envs_ = s_.backend->make_envs(c_, "train", 0, Backend::Copies{});
  learner_ = s_.backend->make_learner(c_);
  int n = envs_->size(), T = learner_->num_tasks();
  PACO_CHECK((int)task_names_.size() == T, "backend task names and learner tasks differ");
  actions_.assign((size_t)n * envs_->act_dim(), 0.0f);
  obs_copy_.assign((size_t)n * envs_->obs_dim(), 0.0f);
  st_.rng = util::Rng::stream((uint64_t)c_.seed, "trainer");
  st_.ep_return.assign(n, 0);
  st_.ep_success.assign(n, 0);
  for (auto* v : {&st_.win_success, &st_.win_return, &st_.win_episodes, &st_.win_alpha,
                  &st_.win_task_loss})
    v->assign(T, 0);
  st_.next_log = c_.log_every;
  evw_.clear(T);
  st_.next_eval = c_.eval_every > 0 ? c_.eval_every : INT64_MAX;
  st_.next_ckpt = c_.ckpt_every > 0 ? c_.ckpt_every : INT64_MAX;
  util::make_dirs(ckpt_dir_);

  LogPositions at;
  if (resume) {
    std::string path = from_ckpt.empty() ? read_latest(ckpt_dir_) : from_ckpt;
    bool other_scenes = false;  // an older checkpoint of the same run would not help then
    if (path.empty()) util::fail("%s: no checkpoint to resume from (no %s/latest)",
                                 run_dir_.c_str(), ckpt_dir_.c_str());
    try {
      CheckpointReader r(path);
      if (r.header.config_hash != s_.table.learning_hash())
        util::fail("%s: written with a different configuration than %s/config.json",
                   path.c_str(), run_dir_.c_str());
      util::ByteReader tr = r.section("trainer");
      st_.load(tr);
      at.load(tr);
      tr.expect_done();
      // events.jsonl's length (checkpoints older than that log have no section: any line there
      // was written after them)
      if (r.has("events")) {
        util::ByteReader ev = r.section("events");
        at.events_jsonl = ev.get<uint64_t>();
        ev.expect_done();
      }
      // the event window's counters (older checkpoints: none, the window starts empty)
      if (r.has("event_window")) {
        util::ByteReader ew = r.section("event_window");
        for (auto* v : {&evw_.lines, &evw_.extra, &evw_.extra_masked, &evw_.extra_reset})
          ew.get_array(v->data(), v->size());
        ew.get_array(evw_.extra_J_max.data(), evw_.extra_J_max.size());
        ew.expect_done();
      }
      // the scenes the checkpoint was written on (older checkpoints: not recorded, unchecked)
      if (r.has("scenes")) {
        util::ByteReader sc = r.section("scenes");
        uint64_t h = sc.get<uint64_t>();
        sc.expect_done();
        other_scenes = h != envs_->scene_hash();
        if (other_scenes)
          util::fail("%s: written on other scene files than the current ones (models/ or the "
                     "assets folder changed since); its policy can still be evaluated with eval",
                     path.c_str());
      }
      util::ByteReader er = r.section("envs");
      envs_->load(er);
      er.expect_done();
      learner_->load(r, true);
    } catch (const util::Error& e) {
      // name an older checkpoint the user may fall back to (never done silently)
      std::string older;
      for (auto& p : list_checkpoints(ckpt_dir_))
        if (p < path) older = p;
      if (!from_ckpt.empty() || older.empty() || other_scenes) throw;
      util::fail("%s (an older checkpoint is %s: resume from it with --from-ckpt %s)", e.what(),
                 older.c_str(), older.c_str());
    }
    // the limits may have changed on the command line (run-control keys)
    if (c_.eval_every <= 0) st_.next_eval = INT64_MAX;
    if (c_.ckpt_every <= 0) st_.next_ckpt = INT64_MAX;
  }
  logs_.open(run_dir_, train_columns(), eval_columns(), c_.tensorboard, resume, at);
}

std::vector<std::string> Trainer::train_columns() const {
  std::vector<std::string> c = {"env_steps",  "vec_steps",     "updates",      "episodes",
                                "critic_loss", "actor_loss",   "entropy",   "masked_tasks",
                                "reset_tasks", "total_masked", "total_resets", "env_faults",
                                "env_steps_per_s", "updates_per_s", "success_mean"};
  for (auto& t : task_names_) c.push_back("success_" + t);
  for (auto& t : task_names_) c.push_back("return_" + t);
  for (auto& t : task_names_) c.push_back("alpha_" + t);
  for (auto& t : task_names_) c.push_back("loss_" + t);
  return c;
}

std::vector<std::string> Trainer::eval_columns() const {
  std::vector<std::string> c = {"env_steps", "updates", "episodes_per_task", "success_mean",
                                "return_mean"};
  for (auto& t : task_names_) c.push_back("success_" + t);
  for (auto& t : task_names_) c.push_back("return_" + t);
  return c;
}

void Trainer::reset_window() {
  for (auto* v : {&st_.win_success, &st_.win_return, &st_.win_episodes, &st_.win_alpha,
                  &st_.win_task_loss})
    std::fill(v->begin(), v->end(), 0.0);
  st_.win_critic = st_.win_actor = st_.win_entropy = 0;
  st_.win_updates = st_.win_masked = st_.win_resets = 0;
}

void Trainer::collect_step() {
  int n = envs_->size(), A = envs_->act_dim(), O = envs_->obs_dim();
  double t0 = util::now_seconds();
  // actions: the stochastic actor (also during warm-up, as ALF), or uniform in warm-up if asked
  if (st_.vec_steps < c_.warmup_vec_steps && c_.warmup_policy == "uniform") {
    for (auto& a : actions_) a = (float)st_.rng.uniform(-1.0, 1.0);
  } else {
    learner_->act(envs_->obs(), envs_->task(), n, false, actions_.data());
    // the actor gives a non-finite action only from a non-finite state (the observations are
    // finite): stop here rather than store it in the replay
    bool finite = true;
    for (float a : actions_) finite = finite && std::isfinite(a);
    if (!finite) require_finite_learner("when acting");
  }
  // the observation acted on is overwritten by step() (auto-reset): keep a copy
  std::copy(envs_->obs(), envs_->obs() + (size_t)n * O, obs_copy_.begin());
  double t1 = util::now_seconds();
  envs_->step(actions_.data());
  double t2 = util::now_seconds();
  learner_->store(obs_copy_.data(), actions_.data(), envs_->reward(), envs_->next_obs(),
                  envs_->terminated(), envs_->task(), n);
  double t3 = util::now_seconds();
  // episode bookkeeping
  for (int i = 0; i < n; ++i) {
    st_.ep_return[i] += envs_->reward()[i];
    st_.ep_success[i] |= envs_->success()[i];
    if (envs_->terminated()[i] || envs_->truncated()[i]) {
      int t = envs_->task()[i];
      st_.win_success[t] += st_.ep_success[i];
      st_.win_return[t] += st_.ep_return[i];
      st_.win_episodes[t] += 1;
      st_.episodes++;
      st_.ep_return[i] = 0;
      st_.ep_success[i] = 0;
    }
  }
  st_.env_steps += n;
  st_.vec_steps++;
  (void)A;
  t_act_ += t1 - t0;
  t_env_ += t2 - t1;
  t_store_ += t3 - t2;
}

void Trainer::log_row(double env_rate, double upd_rate) {
  int T = learner_->num_tasks();
  double u = st_.win_updates > 0 ? (double)st_.win_updates : NAN;
  std::vector<double> succ(T), ret(T);
  double succ_mean = 0;
  int with_eps = 0;
  for (int t = 0; t < T; ++t) {
    double e = st_.win_episodes[t];
    succ[t] = e > 0 ? st_.win_success[t] / e : NAN;
    ret[t] = e > 0 ? st_.win_return[t] / e : NAN;
    if (e > 0) succ_mean += succ[t], with_eps++;
  }
  succ_mean = with_eps ? succ_mean / with_eps : NAN;
  std::vector<double> row = {(double)st_.env_steps,
                             (double)st_.vec_steps,
                             (double)st_.updates,
                             (double)st_.episodes,
                             st_.win_critic / u,
                             st_.win_actor / u,
                             st_.win_entropy / u,
                             (double)st_.win_masked,
                             (double)st_.win_resets,
                             (double)st_.total_masked,
                             (double)st_.total_resets,
                             (double)envs_->fault_count(),
                             env_rate,
                             upd_rate,
                             succ_mean};
  for (int t = 0; t < T; ++t) row.push_back(succ[t]);
  for (int t = 0; t < T; ++t) row.push_back(ret[t]);
  for (int t = 0; t < T; ++t) row.push_back(st_.win_alpha[t] / u);
  for (int t = 0; t < T; ++t) row.push_back(st_.win_task_loss[t] / u);
  logs_.train_row(row);
  // the same scalars for TensorBoard
  int64_t step = st_.env_steps;
  auto tb = [&](const std::string& tag, double v) {
    if (std::isfinite(v)) logs_.scalar(tag, step, (float)v);
  };
  tb("train/critic_loss", st_.win_critic / u);
  tb("train/actor_loss", st_.win_actor / u);
  tb("train/entropy", st_.win_entropy / u);
  tb("train/masked_tasks", (double)st_.win_masked);
  tb("train/reset_tasks", (double)st_.win_resets);
  tb("train/env_steps_per_s", env_rate);
  tb("train/updates_per_s", upd_rate);
  tb("train/success_mean", succ_mean);
  for (int t = 0; t < T; ++t) {
    tb("train/success/" + task_names_[t], succ[t]);
    tb("train/alpha/" + task_names_[t], st_.win_alpha[t] / u);
  }
  logs_.flush();
  reset_window();
}

void Trainer::run_eval() {
  double t0 = util::now_seconds();
  EvalResult r = evaluate(*s_.backend, *learner_, c_, (uint64_t)st_.evals);
  st_.evals++;
  st_.last_eval_success = r.success_mean;
  std::vector<double> row = {(double)st_.env_steps, (double)st_.updates,
                             (double)r.episodes_per_task, r.success_mean, r.return_mean};
  for (double v : r.success) row.push_back(v);
  for (double v : r.ret) row.push_back(v);
  logs_.eval_row(row);
  // the record, with the learned task vectors w at this point (PaCo's methods only)
  nlohmann::json rec = eval_json(r, task_names_, st_.env_steps, st_.updates);
  const nlohmann::json tv = task_vectors_json(*learner_, task_names_);
  if (!tv.is_null()) {
    rec["task_vectors"] = tv;
    for (size_t t = 0; t < task_names_.size(); ++t) {
      const auto& wt = tv["w"][task_names_[t]];
      for (size_t k = 0; k < wt.size(); ++k)
        logs_.scalar("w/" + task_names_[t] + "/" + std::to_string(k), st_.env_steps,
                     wt[k].get<float>());
    }
  }
  logs_.eval_json(rec);
  logs_.scalar("eval/success_mean", st_.env_steps, (float)r.success_mean);
  logs_.scalar("eval/return_mean", st_.env_steps, (float)r.return_mean);
  for (size_t t = 0; t < task_names_.size(); ++t)
    logs_.scalar("eval/success/" + task_names_[t], st_.env_steps, (float)r.success[t]);
  logs_.flush();
  // a clip per task at the evaluations that passed a multiple of video_every (st_.last_eval_step
  // is the previous evaluation's step here; -1 before the first)
  if (c_.video_every > 0 &&
      st_.env_steps / c_.video_every > std::max<int64_t>(st_.last_eval_step, 0) / c_.video_every)
    render_training_clips(*learner_, c_, task_names_, st_.env_steps);
  t_eval_ += util::now_seconds() - t0;
}

void Trainer::log_events() {
  // a line per task whose J passed the threshold in this update: what maskout and w-reset did,
  // and (after a reset) the task's new w
  std::vector<float> w;
  int K = 0;
  for (size_t t = 0; t < upd_.task_extreme.size() && t < evw_.lines.size(); ++t) {
    if (!upd_.task_extreme[t]) continue;
    const float J = t < upd_.task_loss.size() ? upd_.task_loss[t] : NAN;
    // past this window's lines for the task: counted, and summed into one line at its end
    if (evw_.lines[t] >= c_.events_per_window) {
      evw_.extra[t]++;
      evw_.extra_masked[t] += upd_.task_masked[t] ? 1 : 0;
      evw_.extra_reset[t] += upd_.task_reset[t] ? 1 : 0;
      // the largest J (a NaN stays: it is the one to see)
      if (evw_.extra[t] == 1 || std::isnan(J) || J > evw_.extra_J_max[t]) evw_.extra_J_max[t] = J;
      continue;
    }
    evw_.lines[t]++;
    nlohmann::json e = event_line(t, w, K);
    e["J"] = J;
    e["masked"] = (bool)upd_.task_masked[t];
    e["reset"] = (bool)upd_.task_reset[t];
    logs_.event_json(e);
  }
}

void Trainer::close_event_window() {
  // one line per task with events past events_per_window in this window: how many updates,
  // how many masked / reset, the largest J, the task's w now
  std::vector<float> w;
  int K = 0;
  for (size_t t = 0; t < evw_.extra.size(); ++t) {
    if (evw_.extra[t] == 0) continue;
    nlohmann::json e = event_line(t, w, K);
    e["summed_updates"] = evw_.extra[t];
    e["J_max"] = evw_.extra_J_max[t];
    e["masked_updates"] = evw_.extra_masked[t];
    e["reset_updates"] = evw_.extra_reset[t];
    logs_.event_json(e);
  }
  evw_.clear(evw_.extra.size());
}

nlohmann::json Trainer::event_line(size_t t, std::vector<float>& w, int& K) const {
  if (w.empty()) w = learner_->task_vectors(&K);
  nlohmann::json e = {{"env_steps", st_.env_steps}, {"update", st_.updates},
                      {"task", task_names_[t]}};
  if (K > 0) e["w"] = std::vector<float>(w.begin() + t * K, w.begin() + (t + 1) * K);
  return e;
}

void Trainer::require_finite_learner(const char* when) const {
  std::string where;
  if (learner_->state_finite(&where)) return;
  const std::string latest = read_latest(ckpt_dir_);
  util::fail("learner diverged %s (update %lld, env step %lld): its %s became non-finite; no "
             "checkpoint was written after that, the last one is %s",
             when, (long long)st_.updates, (long long)st_.env_steps, where.c_str(),
             latest.empty() ? "none (no checkpoint yet)" : latest.c_str());
}

void Trainer::write_checkpoint() {
  double t0 = util::now_seconds();
  // never save a diverged learner over a good checkpoint
  require_finite_learner("before a checkpoint");
  CheckpointWriter w;
  w.header.env_steps = (uint64_t)st_.env_steps;
  w.header.updates = (uint64_t)st_.updates;
  w.header.config_hash = s_.table.learning_hash();
  LogPositions at = logs_.positions();
  util::ByteWriter& tr = w.section("trainer");
  st_.save(tr);
  at.save(tr);
  w.section("events").put(at.events_jsonl);
  util::ByteWriter& ew = w.section("event_window");
  for (auto* v : {&evw_.lines, &evw_.extra, &evw_.extra_masked, &evw_.extra_reset})
    ew.put_vector(*v);
  ew.put_vector(evw_.extra_J_max);
  w.section("scenes").put(envs_->scene_hash());
  envs_->save(w.section("envs"));
  learner_->save(w, true);
  w.section("config").put_string(s_.resolved().dump());
  std::string name = checkpoint_name((uint64_t)st_.env_steps);
  w.write(ckpt_dir_ + "/" + name);
  write_latest(ckpt_dir_, name);
  prune_checkpoints(ckpt_dir_, c_.keep_checkpoints);
  t_ckpt_ += util::now_seconds() - t0;
}

void Trainer::dump_params() const {
  if (c_.dump_params.empty()) return;
  std::vector<uint8_t> b = learner_->state_bytes();
  util::write_file_atomic(c_.dump_params, b.data(), b.size());
}

int Trainer::run() {
  Progress progress(stdout, 30.0);
  ProgressState ps;
  ps.total = c_.env_steps;
  ps.mean_success = st_.last_eval_success;
  double t_start = util::now_seconds(), t_win = t_start;
  int64_t steps_win = st_.env_steps, upd_win = st_.updates;
  int64_t start_steps = st_.env_steps, start_updates = st_.updates;
  double t_rate = t_start;  // start of the status line's rate window
  int64_t steps_rate = st_.env_steps, upd_rate = st_.updates;
  bool rate_set = false;
  int exit_code = 0;
  bool stopped = false;

  while (st_.env_steps < c_.env_steps) {
    // a signal or --stop-after: checkpoint here and stop (the state is consistent between steps)
    if (g_stop_signal || (c_.stop_after > 0 && st_.env_steps >= c_.stop_after)) {
      write_checkpoint();
      progress.message(util::fmt("stopped at %lld env steps (%s): checkpoint written; continue "
                                 "with: paco_mt10 train --resume %s",
                                 (long long)st_.env_steps,
                                 g_stop_signal ? "signal" : "--stop-after", run_dir_.c_str()));
      stopped = true;
      break;
    }
    collect_step();
    // one update per vector step after the warm-up
    if (st_.vec_steps > c_.warmup_vec_steps && learner_->can_update()) {
      double t0 = util::now_seconds();
      learner_->update(upd_);
      t_update_ += util::now_seconds() - t0;
      st_.updates++;
      st_.win_updates++;
      st_.win_critic += upd_.critic_loss;
      st_.win_actor += upd_.actor_loss;
      st_.win_entropy += upd_.entropy;
      st_.win_masked += upd_.masked_tasks;
      st_.win_resets += upd_.reset_tasks;
      st_.total_masked += upd_.masked_tasks;
      st_.total_resets += upd_.reset_tasks;
      for (size_t t = 0; t < upd_.alpha.size() && t < st_.win_alpha.size(); ++t)
        st_.win_alpha[t] += upd_.alpha[t];
      for (size_t t = 0; t < upd_.task_loss.size() && t < st_.win_task_loss.size(); ++t)
        st_.win_task_loss[t] += upd_.task_loss[t];
      log_events();
      // a non-finite statistic: loss maskout may have handled it (a masked task), or the learner
      // has diverged, which a scan of its state tells; a diverged run stops here
      if (!update_stats_finite(upd_)) require_finite_learner("in an update");
    }
    // the status line's rates over the last >= 10 s (since the start until then), so it and its
    // ETA follow the current speed (wall-clock: not part of the learning state)
    double now = util::now_seconds();
    ps.env_steps = st_.env_steps;
    ps.updates = st_.updates;
    if (now - t_rate >= 10.0) {
      ps.env_steps_per_s = (st_.env_steps - steps_rate) / (now - t_rate);
      ps.updates_per_s = (st_.updates - upd_rate) / (now - t_rate);
      t_rate = now;
      steps_rate = st_.env_steps;
      upd_rate = st_.updates;
      rate_set = true;
    } else if (!rate_set && now > t_start) {
      ps.env_steps_per_s = (st_.env_steps - start_steps) / (now - t_start);
      ps.updates_per_s = (st_.updates - start_updates) / (now - t_start);
    }
    if (st_.env_steps >= st_.next_log) {
      double dt = std::max(1e-9, now - t_win);
      // maskout / w-reset activity is rare and worth a line of its own (details: events.jsonl)
      if (st_.win_masked > 0 || st_.win_resets > 0)
        progress.message(util::fmt("%lld env steps: %lld masked task-updates, %lld w-resets since "
                                   "the last log line (events.jsonl)",
                                   (long long)st_.env_steps, (long long)st_.win_masked,
                                   (long long)st_.win_resets));
      log_row((st_.env_steps - steps_win) / dt, (st_.updates - upd_win) / dt);
      close_event_window();
      t_win = now;
      steps_win = st_.env_steps;
      upd_win = st_.updates;
      while (st_.next_log <= st_.env_steps) st_.next_log += c_.log_every;
    }
    if (st_.env_steps >= st_.next_eval) {
      run_eval();
      st_.last_eval_step = st_.env_steps;
      ps.mean_success = st_.last_eval_success;
      progress.message(util::fmt("eval at %lld env steps: mean success %.3f",
                                 (long long)st_.env_steps, st_.last_eval_success));
      while (st_.next_eval <= st_.env_steps) st_.next_eval += c_.eval_every;
    }
    if (st_.env_steps >= st_.next_ckpt) {
      write_checkpoint();
      while (st_.next_ckpt <= st_.env_steps) st_.next_ckpt += c_.ckpt_every;
    }
    progress.update(ps);
  }

  if (!stopped) {
    // the end: a last evaluation (unless one just ran) and a last checkpoint
    if (st_.last_eval_step != st_.env_steps) {
      run_eval();
      ps.mean_success = st_.last_eval_success;
      progress.message(util::fmt("final eval at %lld env steps: mean success %.3f",
                                 (long long)st_.env_steps, st_.last_eval_success));
    }
    // the events of the last (partial) log window
    close_event_window();
    write_checkpoint();
  }
  progress.update(ps, true);
  progress.finish();
  dump_params();
  double wall = util::now_seconds() - t_start;
  std::printf("phases (s, this process): act %.2f | env %.2f | store %.2f | update %.2f | eval %.2f"
              " | ckpt %.2f | total %.2f\n",
              t_act_, t_env_, t_store_, t_update_, t_eval_, t_ckpt_, wall);
  logs_.close();
  return exit_code;
}

}  // namespace app
