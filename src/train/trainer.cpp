// The training loop, its checkpoints and resume.
#include "train/trainer.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "train/benchmark_key.h"
#include "train/eval.h"
#include "train/from_checkpoint.h"
#include "run/progress.h"
#include "train/render_clips.h"
#include "train/transfer.h"
#include "util/error.h"
#include "util/bytes.h"
#include "util/fs.h"
#include "util/clock.h"

namespace app {

volatile std::sig_atomic_t g_stop_signal = 0;

static void on_stop_signal(int sig) { g_stop_signal = sig; }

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
                                  const std::string& profile, const std::string& benchmark) {
  auto s = std::make_unique<Setup>();
  add_train_fields(s->table, s->train);
  s->backend = make_backend(backend_name, s->train);
  s->backend->add_fields(s->table);
  add_transfer_fields(s->table, &s->transfer);
  s->table.set_text("backend", backend_name, "--backend");
  // the benchmark first, in its canonical spelling: the preset (K = T, the replay per task) and
  // the profile (run lengths per task) are resolved for its number of tasks
  const env::Benchmark b = benchmark_of_text(benchmark);
  s->table.set_text("benchmark", b.text(), "--benchmark");
  s->table.set_text("preset", preset, "--preset");
  s->backend->apply_preset(preset);
  apply_profile(s->table, profile, b.size());
  return s;
}

std::string benchmark_in_config(const nlohmann::json& config) {
  const auto it = config.find("benchmark");
  return it != config.end() && it->is_string() ? it->get<std::string>() : "mt10";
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
  auto s = make_setup(j["backend"].get<std::string>(), "paco", "paper", benchmark_in_config(j));
  j.erase("build");
  s->table.apply_json(j, path);
  return s;
}

// ---- state ----

void TrainerState::save(util::ByteWriter& w) const {
  for (int64_t v :
       {env_steps, vec_steps, updates, episodes, evals, next_log, next_eval, next_ckpt,
        window_updates, window_masked, window_resets, total_masked, total_resets, last_eval_step})
    w.put(v);
  w.put(rng);
  w.put_vector(episode_return);
  w.put_vector(episode_success);
  w.put_vector(window_success);
  w.put_vector(window_return);
  w.put_vector(window_episodes);
  w.put_vector(window_alpha);
  w.put_vector(window_task_loss);
  for (double v : {window_critic, window_actor, window_entropy, last_eval_success}) w.put(v);
}

void TrainerState::load(util::ByteReader& r) {
  for (int64_t* v : {&env_steps, &vec_steps, &updates, &episodes, &evals, &next_log, &next_eval,
                     &next_ckpt, &window_updates, &window_masked, &window_resets, &total_masked,
                     &total_resets, &last_eval_step})
    *v = r.get<int64_t>();
  rng = r.get<util::Rng>();
  r.get_array(episode_return.data(), episode_return.size());
  r.get_array(episode_success.data(), episode_success.size());
  r.get_array(window_success.data(), window_success.size());
  r.get_array(window_return.data(), window_return.size());
  r.get_array(window_episodes.data(), window_episodes.size());
  r.get_array(window_alpha.data(), window_alpha.size());
  r.get_array(window_task_loss.data(), window_task_loss.size());
  for (double* v : {&window_critic, &window_actor, &window_entropy, &last_eval_success})
    *v = r.get<double>();
}

// ---- trainer ----

Trainer::Trainer(Setup& s, bool resume, const std::string& from_ckpt)
    : setup_(s), config_(s.train), run_dir_(s.train.run_dir), ckpt_dir_(s.train.run_dir + "/ckpt") {
  omp_set_num_threads(config_.threads);
  // rendered clips need GL, ffmpeg and scenes: known now, not at the first clip
  check_video_ready(config_);
  task_names_ = setup_.backend->task_names();
  envs_ = setup_.backend->make_envs(config_, "train", 0, Backend::Copies{});
  learner_ = setup_.backend->make_learner(config_);
  // a new transfer run starts from its source's parameter sets (a resumed one from its own state)
  if (!resume && !setup_.transfer.from.empty()) init_transfer_learner(*learner_, setup_);
  int n = envs_->size(), T = learner_->num_tasks();
  PACO_CHECK((int)task_names_.size() == T, "backend task names and learner tasks differ");
  actions_.assign((size_t)n * envs_->act_dim(), 0.0f);
  obs_copy_.assign((size_t)n * envs_->obs_dim(), 0.0f);
  state_.rng = util::Rng::stream((uint64_t)config_.seed, "trainer");
  state_.episode_return.assign(n, 0);
  state_.episode_success.assign(n, 0);
  for (auto* v : {&state_.window_success, &state_.window_return, &state_.window_episodes,
                  &state_.window_alpha, &state_.window_task_loss})
    v->assign(T, 0);
  state_.next_log = config_.log_every;
  event_window_.clear(T);
  state_.next_eval = config_.eval_every > 0 ? config_.eval_every : INT64_MAX;
  state_.next_ckpt = config_.ckpt_every > 0 ? config_.ckpt_every : INT64_MAX;
  util::make_dirs(ckpt_dir_);

  LogPositions at;
  if (resume) {
    std::string path = from_ckpt.empty() ? read_latest(ckpt_dir_) : from_ckpt;
    // an older checkpoint of the same run would not help then
    bool other_scenes = false, other_benchmark = false;
    if (path.empty())
      util::fail("%s: no checkpoint to resume from (no %s/latest)", run_dir_.c_str(),
                 ckpt_dir_.c_str());
    try {
      CheckpointReader r(path);
      // the benchmark first: its own line, not the general one below (and no older checkpoint
      // of the run is offered: they share the benchmark)
      const env::Benchmark trained = checkpoint_benchmark(r, checkpoint_config(r));
      other_benchmark = trained != benchmark_of(config_);
      require_same_benchmark(path, trained, config_.benchmark);
      if (r.header.config_hash != setup_.table.learning_hash())
        util::fail("%s: written with a different configuration than %s/config.json", path.c_str(),
                   run_dir_.c_str());
      util::ByteReader tr = r.section("trainer");
      state_.load(tr);
      at.load(tr);
      tr.expect_done();
      // the event window's counters, the scenes it was written on
      util::ByteReader ew = r.section("event_window");
      for (auto* v : {&event_window_.lines, &event_window_.extra, &event_window_.extra_masked,
                      &event_window_.extra_reset})
        ew.get_array(v->data(), v->size());
      ew.get_array(event_window_.extra_J_max.data(), event_window_.extra_J_max.size());
      ew.expect_done();
      util::ByteReader sc = r.section("scenes");
      const uint64_t scene_hash = sc.get<uint64_t>();
      sc.expect_done();
      other_scenes = scene_hash != envs_->scene_hash();
      if (other_scenes)
        util::fail(
            "%s: written on other scene files than the current ones (models/ or the "
            "assets folder changed since); its policy can still be evaluated with eval",
            path.c_str());
      util::ByteReader er = r.section("envs");
      envs_->load(er);
      er.expect_done();
      learner_->load(r, true);
    } catch (const util::Error& e) {
      // name an older checkpoint the user may fall back to (never done silently), one this
      // build reads
      std::string older;
      for (auto& p : list_checkpoints(ckpt_dir_))
        if (p < path) older = p;
      if (!from_ckpt.empty() || older.empty() || other_scenes || other_benchmark ||
          checkpoint_version(older) != kCheckpointVersion)
        throw;
      util::fail("%s (an older checkpoint is %s: resume from it with --from-ckpt %s)", e.what(),
                 older.c_str(), older.c_str());
    }
    // the limits may have changed on the command line (run-control keys)
    if (config_.eval_every <= 0) state_.next_eval = INT64_MAX;
    if (config_.ckpt_every <= 0) state_.next_ckpt = INT64_MAX;
  }
  logs_.open(run_dir_, train_columns(), eval_columns(), config_.tensorboard, resume, at);
}

std::vector<std::string> Trainer::train_columns() const {
  std::vector<std::string> c = {"env_steps",       "vec_steps",     "updates",      "episodes",
                                "critic_loss",     "actor_loss",    "entropy",      "masked_tasks",
                                "reset_tasks",     "total_masked",  "total_resets", "env_faults",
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
  for (auto* v : {&state_.window_success, &state_.window_return, &state_.window_episodes,
                  &state_.window_alpha, &state_.window_task_loss})
    std::fill(v->begin(), v->end(), 0.0);
  state_.window_critic = state_.window_actor = state_.window_entropy = 0;
  state_.window_updates = state_.window_masked = state_.window_resets = 0;
}

void Trainer::collect_step() {
  int n = envs_->size(), A = envs_->act_dim(), O = envs_->obs_dim();
  double t0 = util::now_seconds();
  // actions: the stochastic actor (also during warm-up, as ALF), or uniform in warm-up if asked
  if (state_.vec_steps < config_.warmup_vec_steps && config_.warmup_policy == "uniform") {
    for (auto& a : actions_) a = (float)state_.rng.uniform(-1.0, 1.0);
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
    state_.episode_return[i] += envs_->reward()[i];
    state_.episode_success[i] |= envs_->success()[i];
    if (envs_->terminated()[i] || envs_->truncated()[i]) {
      int t = envs_->task()[i];
      state_.window_success[t] += state_.episode_success[i];
      state_.window_return[t] += state_.episode_return[i];
      state_.window_episodes[t] += 1;
      state_.episodes++;
      state_.episode_return[i] = 0;
      state_.episode_success[i] = 0;
    }
  }
  state_.env_steps += n;
  state_.vec_steps++;
  (void)A;
  phase_seconds_.act += t1 - t0;
  phase_seconds_.env += t2 - t1;
  phase_seconds_.store += t3 - t2;
}

void Trainer::log_row(double env_rate, double upd_rate) {
  int T = learner_->num_tasks();
  double u = state_.window_updates > 0 ? (double)state_.window_updates : NAN;
  std::vector<double> succ(T), ret(T);
  double succ_mean = 0;
  int with_eps = 0;
  for (int t = 0; t < T; ++t) {
    double e = state_.window_episodes[t];
    succ[t] = e > 0 ? state_.window_success[t] / e : NAN;
    ret[t] = e > 0 ? state_.window_return[t] / e : NAN;
    if (e > 0) succ_mean += succ[t], with_eps++;
  }
  succ_mean = with_eps ? succ_mean / with_eps : NAN;
  std::vector<double> row = {(double)state_.env_steps,
                             (double)state_.vec_steps,
                             (double)state_.updates,
                             (double)state_.episodes,
                             state_.window_critic / u,
                             state_.window_actor / u,
                             state_.window_entropy / u,
                             (double)state_.window_masked,
                             (double)state_.window_resets,
                             (double)state_.total_masked,
                             (double)state_.total_resets,
                             (double)envs_->fault_count(),
                             env_rate,
                             upd_rate,
                             succ_mean};
  for (int t = 0; t < T; ++t) row.push_back(succ[t]);
  for (int t = 0; t < T; ++t) row.push_back(ret[t]);
  for (int t = 0; t < T; ++t) row.push_back(state_.window_alpha[t] / u);
  for (int t = 0; t < T; ++t) row.push_back(state_.window_task_loss[t] / u);
  logs_.train_row(row);
  // the same scalars for TensorBoard
  int64_t step = state_.env_steps;
  auto tb = [&](const std::string& tag, double v) {
    if (std::isfinite(v)) logs_.scalar(tag, step, (float)v);
  };
  tb("train/critic_loss", state_.window_critic / u);
  tb("train/actor_loss", state_.window_actor / u);
  tb("train/entropy", state_.window_entropy / u);
  tb("train/masked_tasks", (double)state_.window_masked);
  tb("train/reset_tasks", (double)state_.window_resets);
  tb("train/env_steps_per_s", env_rate);
  tb("train/updates_per_s", upd_rate);
  tb("train/success_mean", succ_mean);
  for (int t = 0; t < T; ++t) {
    tb("train/success/" + task_names_[t], succ[t]);
    tb("train/alpha/" + task_names_[t], state_.window_alpha[t] / u);
  }
  logs_.flush();
  reset_window();
}

void Trainer::run_eval() {
  double t0 = util::now_seconds();
  EvalResult r = evaluate(*setup_.backend, *learner_, config_, (uint64_t)state_.evals);
  state_.evals++;
  state_.last_eval_success = r.success_mean;
  std::vector<double> row = {(double)state_.env_steps, (double)state_.updates,
                             (double)r.episodes_per_task, r.success_mean, r.return_mean};
  for (double v : r.success) row.push_back(v);
  for (double v : r.ret) row.push_back(v);
  logs_.eval_row(row);
  // the record, with the learned task vectors w at this point (PaCo's methods only)
  nlohmann::json rec = eval_json(r, task_names_, state_.env_steps, state_.updates);
  const nlohmann::json tv = task_vectors_json(*learner_, task_names_);
  if (!tv.is_null()) {
    rec["task_vectors"] = tv;
    for (size_t t = 0; t < task_names_.size(); ++t) {
      const auto& wt = tv["w"][task_names_[t]];
      for (size_t k = 0; k < wt.size(); ++k)
        logs_.scalar("w/" + task_names_[t] + "/" + std::to_string(k), state_.env_steps,
                     wt[k].get<float>());
    }
  }
  logs_.eval_json(rec);
  logs_.scalar("eval/success_mean", state_.env_steps, (float)r.success_mean);
  logs_.scalar("eval/return_mean", state_.env_steps, (float)r.return_mean);
  for (size_t t = 0; t < task_names_.size(); ++t)
    logs_.scalar("eval/success/" + task_names_[t], state_.env_steps, (float)r.success[t]);
  logs_.flush();
  // a clip per task at the evaluations that passed a multiple of video_every (state_.last_eval_step
  // is the previous evaluation's step here; -1 before the first)
  if (config_.video_every > 0 &&
      state_.env_steps / config_.video_every >
          std::max<int64_t>(state_.last_eval_step, 0) / config_.video_every)
    render_training_clips(*learner_, config_, task_names_, state_.env_steps);
  phase_seconds_.eval += util::now_seconds() - t0;
}

void Trainer::add_to_window(const paco::UpdateStats& update) {
  state_.updates++;
  state_.window_updates++;
  state_.window_critic += update.mean(&paco::TaskStats::critic_loss);
  state_.window_actor += update.mean(&paco::TaskStats::actor_loss);
  state_.window_entropy += update.mean(&paco::TaskStats::entropy);
  state_.window_masked += update.num_masked;
  state_.window_resets += update.num_reset;
  state_.total_masked += update.num_masked;
  state_.total_resets += update.num_reset;
  for (size_t t = 0; t < update.task.size() && t < state_.window_alpha.size(); ++t) {
    state_.window_alpha[t] += update.task[t].alpha;
    state_.window_task_loss[t] += update.task[t].J;
  }
}

void Trainer::log_events(const paco::UpdateStats& update) {
  // a line per task whose J passed the threshold in this update: what maskout and w-reset did,
  // and (after a reset) the task's new w
  std::vector<float> w;
  int K = 0;
  for (size_t t = 0; t < update.task.size() && t < event_window_.lines.size(); ++t) {
    const paco::TaskStats& task = update.task[t];
    if (!task.extreme) continue;
    const float J = task.J;
    // past this window's lines for the task: counted, and summed into one line at its end
    if (event_window_.lines[t] >= config_.events_per_window) {
      event_window_.extra[t]++;
      event_window_.extra_masked[t] += task.masked ? 1 : 0;
      event_window_.extra_reset[t] += task.reset ? 1 : 0;
      // the largest J (a NaN stays: it is the one to see)
      if (event_window_.extra[t] == 1 || std::isnan(J) || J > event_window_.extra_J_max[t])
        event_window_.extra_J_max[t] = J;
      continue;
    }
    event_window_.lines[t]++;
    nlohmann::json e = event_line(t, w, K);
    e["J"] = J;
    e["masked"] = task.masked;
    e["reset"] = task.reset;
    logs_.event_json(e);
  }
}

void Trainer::close_event_window() {
  // one line per task with events past events_per_window in this window: how many updates,
  // how many masked / reset, the largest J, the task's w now
  std::vector<float> w;
  int K = 0;
  for (size_t t = 0; t < event_window_.extra.size(); ++t) {
    if (event_window_.extra[t] == 0) continue;
    nlohmann::json e = event_line(t, w, K);
    e["summed_updates"] = event_window_.extra[t];
    e["J_max"] = event_window_.extra_J_max[t];
    e["masked_updates"] = event_window_.extra_masked[t];
    e["reset_updates"] = event_window_.extra_reset[t];
    logs_.event_json(e);
  }
  event_window_.clear(event_window_.extra.size());
}

nlohmann::json Trainer::event_line(size_t t, std::vector<float>& w, int& K) const {
  if (w.empty()) w = learner_->task_vectors(&K);
  nlohmann::json e = {
      {"env_steps", state_.env_steps}, {"update", state_.updates}, {"task", task_names_[t]}};
  if (K > 0) e["w"] = std::vector<float>(w.begin() + t * K, w.begin() + (t + 1) * K);
  return e;
}

void Trainer::require_finite_learner(const char* when) const {
  std::string where;
  if (learner_->state_finite(&where)) return;
  const std::string latest = read_latest(ckpt_dir_);
  util::fail(
      "learner diverged %s (update %lld, env step %lld): its %s became non-finite; no "
      "checkpoint was written after that, the last one is %s",
      when, (long long)state_.updates, (long long)state_.env_steps, where.c_str(),
      latest.empty() ? "none (no checkpoint yet)" : latest.c_str());
}

void Trainer::write_checkpoint() {
  double t0 = util::now_seconds();
  // never save a diverged learner over a good checkpoint
  require_finite_learner("before a checkpoint");
  CheckpointWriter w;
  w.header.env_steps = (uint64_t)state_.env_steps;
  w.header.updates = (uint64_t)state_.updates;
  w.header.config_hash = setup_.table.learning_hash();
  LogPositions at = logs_.positions();
  util::ByteWriter& tr = w.section("trainer");
  state_.save(tr);
  at.save(tr);
  util::ByteWriter& ew = w.section("event_window");
  for (auto* v : {&event_window_.lines, &event_window_.extra, &event_window_.extra_masked,
                  &event_window_.extra_reset})
    ew.put_vector(*v);
  ew.put_vector(event_window_.extra_J_max);
  w.section("scenes").put(envs_->scene_hash());
  write_benchmark_record(w, benchmark_of(config_));
  envs_->save(w.section("envs"));
  learner_->save(w, true);
  w.section("config").put_string(setup_.resolved().dump());
  std::string name = checkpoint_name((uint64_t)state_.env_steps);
  w.write(ckpt_dir_ + "/" + name);
  write_latest(ckpt_dir_, name);
  prune_checkpoints(ckpt_dir_, config_.keep_checkpoints);
  phase_seconds_.ckpt += util::now_seconds() - t0;
}

void Trainer::dump_params() const {
  if (config_.dump_params.empty()) return;
  std::vector<uint8_t> b = learner_->state_bytes();
  util::write_file_atomic(config_.dump_params, b.data(), b.size());
}

void Trainer::record_stop_relaunch(const paco::UpdateStats& update) {
  nlohmann::json tasks = nlohmann::json::object();
  std::string names;
  for (size_t t = 0; t < update.task.size() && t < task_names_.size(); ++t) {
    if (!update.task[t].extreme) continue;
    const float J = update.task[t].J;
    tasks[task_names_[t]] = std::isfinite(J) ? nlohmann::json(J) : nlohmann::json("non-finite");
    names += (names.empty() ? "" : ", ") + task_names_[t];
  }
  const util::ConfigField* eps = setup_.table.find("sac.loss_threshold");
  const nlohmann::json rec = {{"env_steps", state_.env_steps},
                              {"update", state_.updates},
                              {"seed", config_.seed},
                              {"epsilon", eps ? setup_.table.value_json(*eps) : nlohmann::json()},
                              {"J", tasks}};
  const std::string text = rec.dump() + "\n";
  util::write_file_atomic(run_dir_ + "/stop_relaunch.json", text.data(), text.size());
  std::printf(
      "stop-relaunch: the loss of %s passed epsilon at %lld env steps (update %lld); the "
      "run ends without a checkpoint (exit code %d: a sweep launches it again with the "
      "next seed)\n",
      names.c_str(), (long long)state_.env_steps, (long long)state_.updates, kExitStopRelaunch);
  std::fflush(stdout);
}

int Trainer::run() {
  Progress progress(stdout, 30.0);
  ProgressState ps;
  ps.total = config_.env_steps;
  ps.mean_success = state_.last_eval_success;
  double t_start = util::now_seconds(), t_win = t_start;
  int64_t steps_win = state_.env_steps, upd_win = state_.updates;
  int64_t start_steps = state_.env_steps, start_updates = state_.updates;
  double t_rate = t_start;  // start of the status line's rate window
  int64_t steps_rate = state_.env_steps, upd_rate = state_.updates;
  bool rate_set = false;
  int exit_code = 0;
  bool stopped = false;
  bool relaunch = false;  // the stop-relaunch detector ended the run

  while (state_.env_steps < config_.env_steps) {
    // a signal or --stop-after: checkpoint here and stop (the state is consistent between steps)
    if (g_stop_signal || (config_.stop_after > 0 && state_.env_steps >= config_.stop_after)) {
      write_checkpoint();
      progress.message(
          util::fmt("stopped at %lld env steps (%s): checkpoint written; continue "
                    "with: paco_mt10 train --resume %s",
                    (long long)state_.env_steps, g_stop_signal ? "signal" : "--stop-after",
                    run_dir_.c_str()));
      stopped = true;
      break;
    }
    collect_step();
    // one update per vector step after the warm-up
    if (state_.vec_steps > config_.warmup_vec_steps && learner_->can_update()) {
      double t0 = util::now_seconds();
      const paco::UpdateStats& update = learner_->update();
      phase_seconds_.update += util::now_seconds() - t0;
      add_to_window(update);
      log_events(update);
      // CARE's stop-relaunch: a baseline's task loss passed epsilon; the run ends here, without
      // a checkpoint, for a sweep to launch it again with another seed
      if (update.stop_relaunch && config_.stop_relaunch_exit) {
        record_stop_relaunch(update);
        relaunch = true;
        exit_code = kExitStopRelaunch;
        break;
      }
      // a non-finite statistic: loss maskout may have handled it (a masked task), or the learner
      // has diverged, which a scan of its state tells; a diverged run stops here
      if (!update.finite()) require_finite_learner("in an update");
    }
    // the status line's rates over the last >= 10 s (since the start until then), so it and its
    // ETA follow the current speed (wall-clock: not part of the learning state)
    double now = util::now_seconds();
    ps.env_steps = state_.env_steps;
    ps.updates = state_.updates;
    if (now - t_rate >= 10.0) {
      ps.env_steps_per_s = (state_.env_steps - steps_rate) / (now - t_rate);
      ps.updates_per_s = (state_.updates - upd_rate) / (now - t_rate);
      t_rate = now;
      steps_rate = state_.env_steps;
      upd_rate = state_.updates;
      rate_set = true;
    } else if (!rate_set && now > t_start) {
      ps.env_steps_per_s = (state_.env_steps - start_steps) / (now - t_start);
      ps.updates_per_s = (state_.updates - start_updates) / (now - t_start);
    }
    if (state_.env_steps >= state_.next_log) {
      double dt = std::max(1e-9, now - t_win);
      // maskout / w-reset activity is rare and worth a line of its own (details: events.jsonl)
      if (state_.window_masked > 0 || state_.window_resets > 0)
        progress.message(
            util::fmt("%lld env steps: %lld masked task-updates, %lld w-resets since "
                      "the last log line (events.jsonl)",
                      (long long)state_.env_steps, (long long)state_.window_masked,
                      (long long)state_.window_resets));
      log_row((state_.env_steps - steps_win) / dt, (state_.updates - upd_win) / dt);
      close_event_window();
      t_win = now;
      steps_win = state_.env_steps;
      upd_win = state_.updates;
      while (state_.next_log <= state_.env_steps) state_.next_log += config_.log_every;
    }
    if (state_.env_steps >= state_.next_eval) {
      run_eval();
      state_.last_eval_step = state_.env_steps;
      ps.mean_success = state_.last_eval_success;
      progress.message(util::fmt("eval at %lld env steps: mean success %.3f",
                                 (long long)state_.env_steps, state_.last_eval_success));
      while (state_.next_eval <= state_.env_steps) state_.next_eval += config_.eval_every;
    }
    if (state_.env_steps >= state_.next_ckpt) {
      write_checkpoint();
      while (state_.next_ckpt <= state_.env_steps) state_.next_ckpt += config_.ckpt_every;
    }
    progress.update(ps);
  }

  if (!stopped && !relaunch) {
    // the end: a last evaluation (unless one just ran) and a last checkpoint
    if (state_.last_eval_step != state_.env_steps) {
      run_eval();
      ps.mean_success = state_.last_eval_success;
      progress.message(util::fmt("final eval at %lld env steps: mean success %.3f",
                                 (long long)state_.env_steps, state_.last_eval_success));
    }
    // the events of the last (partial) log window
    close_event_window();
    write_checkpoint();
  }
  progress.update(ps, true);
  progress.finish();
  dump_params();
  double wall = util::now_seconds() - t_start;
  std::printf(
      "phases (s, this process): act %.2f | env %.2f | store %.2f | update %.2f | eval %.2f"
      " | ckpt %.2f | total %.2f\n",
      phase_seconds_.act, phase_seconds_.env, phase_seconds_.store, phase_seconds_.update,
      phase_seconds_.eval, phase_seconds_.ckpt, wall);
  logs_.close();
  return exit_code;
}

}  // namespace app
