// The trainer's keys, the profiles, build information and the Markdown tables of all three.
#include "config/config.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <vector>

#include "nn/tile_gemm.h"
#include "paco/config.h"
#include "paco_git_commit.h"  // generated at build time
#include "util/error.h"

namespace app {

// ---- profiles ----

const std::vector<Profile>& profiles() {
  // the run lengths per task ("<n>T"): the paper's 20M env steps of MT10 are 2M per task, and its
  // MT50 runs are 100M, 2M per task again
  static const std::vector<Profile> p = {
      {"paper",
       "the paper's setting: 2M env steps per task (20M at MT10, 100M at MT50), 3 x 400 nets, "
       "batch 128 per task",
       {{"env_steps", "2000000T"},
        {"warmup_vec_steps", "1500"},
        {"eval_every", "20000T"},
        {"eval_episodes", "10"},
        {"ckpt_every", "100000T"},
        {"log_every", "1000T"},
        {"note", ""}}},
      // smaller nets and batch so 1M env steps of MT10 fit in an hour on 2 cores
      // (3 x 128 hidden instead of 3 x 400, 32 rows per task = batch 320 instead of 1280)
      {"small",
       "100k env steps per task (1M at MT10) with 3 x 128 nets and batch 32 per task, for 2 "
       "cores; not the paper's setting",
       {{"env_steps", "100000T"},
        {"warmup_vec_steps", "1500"},
        {"eval_every", "10000T"},
        {"eval_episodes", "10"},
        {"ckpt_every", "10000T"},
        {"log_every", "1000T"},
        {"note", "small profile: not the paper's setting"},
        {"sac.hidden", "128"},
        {"sac.batch_per_task", "32"}}},
      // the reference code's MT10 run (paco_reference.md §3): the paper's nets and batch, 5e7 env
      // steps, 5 evaluation episodes per task every 500k, a replay of 1e6 per env (10 envs);
      // its learner settings are the preset paco-reference
      {"reference",
       "the reference code's MT10 run: 5M env steps per task (50M at MT10), 5 evaluation "
       "episodes per task every 50k per task (500k at MT10), replay 1e6 per task; with --preset "
       "paco-reference for its learner settings",
       {{"env_steps", "5000000T"},
        {"warmup_vec_steps", "1500"},
        {"eval_every", "50000T"},
        {"eval_episodes", "5"},
        {"ckpt_every", "100000T"},
        {"log_every", "1000T"},
        {"note", "reference profile: the reference code's run sizes"},
        {"sac.replay_capacity", "1000000T"}}},
      {"tiny",
       "a few seconds, for tests: 200 env steps per task (2000 at MT10), 2 x 32 nets, 50-step "
       "episodes",
       {{"env_steps", "200T"},
        {"warmup_vec_steps", "20"},
        {"eval_every", "100T"},
        {"eval_episodes", "1"},
        {"ckpt_every", "50T"},
        {"log_every", "20T"},
        {"episode_length", "50"},
        {"note", "tiny profile for tests: not the paper's setting"},
        {"sac.hidden", "32"},
        {"sac.hidden_layers", "2"},
        {"sac.batch_per_task", "8"},
        {"sac.replay_capacity", "2000T"}}},
  };
  return p;
}

std::string per_task_value(const std::string& value, int num_tasks) {
  if (value == "T") return std::to_string(num_tasks);
  // "<digits>T": that many per task
  if (value.size() < 2 || value.back() != 'T') return value;
  for (size_t i = 0; i + 1 < value.size(); ++i)
    if (value[i] < '0' || value[i] > '9') return value;
  return std::to_string(std::stoll(value.substr(0, value.size() - 1)) * (long long)num_tasks);
}

void apply_profile(ConfigTable& t, const std::string& name, int num_tasks) {
  t.set_text("profile", name, "--profile");
  for (auto& p : profiles()) {
    if (p.name != name) continue;
    for (auto& [key, value] : p.sets) {
      // learner keys only where the backend has them (the toy test backend has none)
      if (key.rfind("sac.", 0) == 0 && !t.find(key)) continue;
      t.set_text(key, per_task_value(value, num_tasks), "profile " + name);
    }
  }
}

// ---- the trainer's keys ----

void add_train_fields(ConfigTable& t, TrainConfig& c) {
  std::vector<std::string> profile_names;
  for (auto& p : profiles()) profile_names.push_back(p.name);
  t.add_choice("backend", &c.backend, {"mt10", "toy"},
               "environments + learner (toy: the trainer's test fixture)");
  t.add_choice("preset", &c.preset, paco::preset_names(),
               "the preset the learner keys started from (a label; --preset sets them)");
  t.add_choice("profile", &c.profile, profile_names,
               "the profile the run sizes started from (a label; --profile sets them)");
  t.add_string("benchmark", &c.benchmark,
               "the tasks: mt10, mt50, mt1:<task> or a comma list of task names (set it before "
               "the preset and profile: --benchmark)");
  t.add_int("env_steps", &c.env_steps, 1, 1e12, "total env steps over all tasks");
  t.add_int("warmup_vec_steps", &c.warmup_vec_steps, 0, 1e9,
            "vector steps (one env step per task each) collected before the first update");
  t.add_choice("warmup_policy", &c.warmup_policy, {"initial", "uniform"},
               "actions during warm-up: the untrained stochastic actor, or uniform");
  t.add_int("eval_every", &c.eval_every, 0, 1e12,
            "env steps between evaluations (0: only the final one)");
  t.add_int("eval_episodes", &c.eval_episodes, 1, 1e6, "evaluation episodes per task");
  t.add_int("video_every", &c.video_every, 0, 1e12,
            "env steps between rendered clips per task in RUN/videos (at evaluations; 0: none)");
  t.add_int("ckpt_every", &c.ckpt_every, 0, 1e12,
            "env steps between checkpoints (0: only the final one and on a signal)");
  t.add_int("keep_checkpoints", &c.keep_checkpoints, 1, 1e6,
            "checkpoints kept in RUN/ckpt (older ones are deleted)");
  t.add_int("seed", &c.seed, 0, 9.007199254740992e15, "root seed");
  t.add_int("threads", &c.threads, 1, 1024, "OpenMP threads");
  t.add_string("run_dir", &c.run_dir, "run folder (empty: runs/<date>-<preset>-s<seed>)");
  t.add_choice("variation", &c.variation, {"rand", "fixed", "fresh"},
               "task vectors: rand (one of the task's 50 benchmark goals at each reset: "
               "MT10-rand, MT50-rand), fixed (one of them per env for the run) or fresh draws");
  t.add_string("assets", &c.assets,
               "genuine Meta-World V2 assets dir (empty: our scenes); stored as an absolute path");
  t.add_int("episode_length", &c.episode_length, 1, 100000, "env steps per episode");
  t.add_int("log_every", &c.log_every, 1, 1e12, "env steps between train.csv rows");
  t.add_int("events_per_window", &c.events_per_window, 0, 1e9,
            "events.jsonl lines per task per log window; further events: one summed line");
  t.add_bool("tensorboard", &c.tensorboard, "write a TensorBoard event file");
  t.add_int("stop_after", &c.stop_after, 0, 1e12,
            "stop with a checkpoint at this env step (0: run to env_steps)");
  t.add_string("dump_params", &c.dump_params,
               "write the learner parameters to this file at exit (tests)");
  t.add_string("note", &c.note, "free text, kept in config.json");
  t.add_bool("stop_relaunch_exit", &c.stop_relaunch_exit,
             "end the run with exit code 3 (no checkpoint) when a task loss passes epsilon with "
             "sac.stop_relaunch on, so a sweep relaunches it (false: only reported)");
  for (const char* k :
       {"env_steps", "eval_every", "eval_episodes", "ckpt_every", "keep_checkpoints", "run_dir",
        "log_every", "video_every", "tensorboard", "stop_after", "dump_params", "note", "threads",
        "events_per_window", "stop_relaunch_exit"})
    t.mark_run_control(k);
  // the toy backend is a test fixture: the key works, --help and the docs leave it out
  t.mark_hidden("backend");
  // runs from before the key were MT10 runs: their learning hash stays
  t.mark_hash_neutral("benchmark", "mt10");
}

nlohmann::json build_info(const TrainConfig& c) {
  nlohmann::json b;
  b["git_commit"] = PACO_GIT_COMMIT;
  b["build_flags"] = PACO_BUILD_FLAGS;
  b["kernels"] = nn::tile_gemm_isa();  // the instruction set of the layers' GEMM kernels
  const char* wait = std::getenv("OMP_WAIT_POLICY");
  b["omp_wait_policy"] = wait ? wait : "runtime default";
  b["seed"] = c.seed;
  b["threads"] = c.threads;
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  b["hostname"] = host;
  std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&now));
  b["date"] = date;
  return b;
}

// ---- Markdown tables (the docs embed them) ----

namespace {

// a table cell: '|' escaped, empty text shown as ""
std::string cell(const std::string& text) {
  if (text.empty()) return "\"\"";
  std::string s;
  for (char ch : text) s += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return s;
}

// the values a key takes: its range or choices; any number, true/false or any text otherwise
std::string values_cell(const ConfigField& f) {
  const std::string r = ConfigTable::range_text(f);
  if (!r.empty()) return cell(r);
  switch (f.type) {
    case ConfigField::Type::Bool:
      return "true, false";
    case ConfigField::Type::String:
      return "text";
    default:
      return "any";
  }
}

// key=value pairs as code spans, prefix before each key
std::string sets_text(const std::vector<std::pair<std::string, std::string>>& sets,
                      const std::string& prefix) {
  std::string s;
  for (auto& [key, value] : sets)
    s += (s.empty() ? "`" : " `") + prefix + key + "=" + cell(value) + "`";
  return s.empty() ? "(the defaults)" : s;
}

}  // namespace

std::string config_markdown(const ConfigTable& t) {
  std::string md;
  md += "| key | type | default | range / choices | on --resume | meaning |\n";
  md += "|---|---|---|---|---|---|\n";
  for (auto& f : t.fields()) {
    if (f.hidden) continue;
    md += "| `" + f.key + "` | " + ConfigTable::type_name(f) + " | " + cell(t.value_text(f.key)) +
          " | " + values_cell(f) + " | " + (f.run_control ? "may change" : "fixed") + " | " +
          cell(f.help) + " |\n";
  }
  md +=
      "\nPresets (`--preset NAME`: the paper's learner defaults for the benchmark, then what "
      "the preset sets; T = the number of tasks; the defaults: K = 5, or K = 20 at T = 50 "
      "(MT50, the paper's appendix), and a replay of 1e5 transitions per task, "
      "`sac.replay_capacity` = 1e5 x T):\n\n";
  md += "| preset | meaning | sets |\n|---|---|---|\n";
  for (auto& p : paco::presets())
    md += "| `" + p.name + "` | " + cell(p.meaning) + " | " + sets_text(p.sets, "sac.") + " |\n";
  md +=
      "\nProfiles (`--profile NAME`: run sizes, applied after the preset; `nT` = n per task, "
      "n x T):\n\n";
  md += "| profile | meaning | sets |\n|---|---|---|\n";
  for (auto& p : profiles())
    md += "| `" + p.name + "` | " + cell(p.meaning) + " | " + sets_text(p.sets, "") + " |\n";
  return md;
}

}  // namespace app
