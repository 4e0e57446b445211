// The trainer's configuration: one flat set of named keys (the trainer's own and, plugged in as a
// table, the learner's), filled in order preset -> JSON config file -> flags -> --set key=value.
// Every value is checked against its type and range; a bad one is a one-line util::Error naming
// the key and what is expected.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace app {

// one named, typed, range-checked value that lives in some struct (the table points into it)
struct ConfigField {
  enum class Type { Int32, Int64, Float32, Float64, Bool, String, Choice, External };
  std::string key;                   // e.g. "env_steps" or "sac.batch_per_task"
  Type type;
  void* ptr;                         // points at the struct member
  double lo = 0, hi = 0;             // inclusive range for numbers (lo > hi: no range)
  std::vector<std::string> choices;  // allowed values of a Choice
  std::string help;
  bool run_control = false;          // may change on --resume (does not change what is learned)
  // External: a key of another module's own text layer (it parses and range-checks the value)
  std::function<void(const std::string&)> set_fn;
  std::function<std::string()> get_fn;
};

// the key/value layer: a list of fields over one or more structs
class ConfigTable {
 public:
  void add_int(const std::string& key, int32_t* p, double lo, double hi, const std::string& help);
  void add_int(const std::string& key, int64_t* p, double lo, double hi, const std::string& help);
  void add_float(const std::string& key, float* p, double lo, double hi, const std::string& help);
  void add_float(const std::string& key, double* p, double lo, double hi, const std::string& help);
  void add_bool(const std::string& key, bool* p, const std::string& help);
  void add_string(const std::string& key, std::string* p, const std::string& help);
  void add_choice(const std::string& key, std::string* p, std::vector<std::string> choices,
                  const std::string& help);
  // a key whose parsing and checks live in another module (e.g. paco::set_value)
  void add_external(const std::string& key, std::function<void(const std::string&)> set,
                    std::function<std::string()> get, const std::string& help);
  // mark keys that may be changed when resuming (run length, logging, stop/dump flags)
  void mark_run_control(const std::string& key);

  // set one key from text ("--set key=value"); `origin` names where it came from in errors
  void set_text(const std::string& key, const std::string& value, const std::string& origin);
  // set one key from a JSON value (config file)
  void set_json(const std::string& key, const nlohmann::json& v, const std::string& origin);
  // set every key of a flat JSON object (nested objects are joined with '.'); unknown keys fail
  void apply_json(const nlohmann::json& obj, const std::string& origin,
                  const std::string& prefix = "");
  // read a JSON file and apply it
  void apply_file(const std::string& path);
  // "key=value" as given to --set
  void apply_assignment(const std::string& kv);

  nlohmann::json to_json() const;           // flat object, every key
  std::string value_text(const std::string& key) const;
  const ConfigField* find(const std::string& key) const;
  // " (did you mean: a, b?)" for an unknown key: up to five keys a few edits away or sharing a
  // word of its last part, closest first; "" when none is near
  std::string suggest(const std::string& key) const;
  const std::vector<ConfigField>& fields() const { return fields_; }
  // 64-bit hash of every non-run-control value (a checkpoint must match its run's config)
  uint64_t learning_hash() const;

 private:
  ConfigField& must_find(const std::string& key, const std::string& origin);
  void add(ConfigField f);
  std::vector<ConfigField> fields_;
};

// the trainer's own settings (the learner's live in its own struct and join the same table)
struct TrainConfig {
  std::string backend = "mt10";            // mt10 (our MT10 + PaCo-SAC) | toy (tests only)
  std::string preset = "paco";             // name of the preset the values started from
  std::string profile = "paper";           // paper | small | tiny: sizes of the run
  int64_t env_steps = 20000000;            // total env steps (all 10 tasks together)
  int64_t warmup_vec_steps = 1500;         // vector steps collected before the first update
  std::string warmup_policy = "initial";   // initial (the untrained stochastic actor) | uniform
  int64_t eval_every = 200000;             // env steps between evaluations (0: only at the end)
  int32_t eval_episodes = 10;              // evaluation episodes per task
  int64_t ckpt_every = 1000000;            // env steps between checkpoints (0: only at the end)
  int32_t keep_checkpoints = 2;            // checkpoints kept in RUN/ckpt (older are deleted)
  int64_t seed = 1;                        // root seed of every random stream
  int32_t threads = 2;                     // OpenMP threads (env stepping and update)
  std::string run_dir;                     // empty: runs/<timestamp>-<preset>-s<seed>
  std::string variation = "rand";          // rand (MT10-rand) | fixed (MT10-fixed) | fresh
  std::string assets;                      // "" = our scenes; else a Meta-World V2 assets dir
  int32_t episode_length = 150;            // env steps per episode (time limit)
  int64_t log_every = 10000;               // env steps between train.csv rows
  int32_t events_per_window = 10;          // events.jsonl lines per task per log window (the
                                           // rest: one summed line at the window's end)
  bool tensorboard = true;                 // write RUN/tb/events.out.tfevents.*
  int64_t stop_after = 0;                  // testing: stop (with a checkpoint) at this env step
  std::string dump_params;                 // testing: write the learner's parameters here at exit
  std::string note;                        // free text, e.g. "not the paper's setting"
};

// the names a --preset may take
const std::vector<std::string>& preset_names();
// the run sizes of a profile (paper | small | tiny) applied to the trainer keys
void apply_profile_to_train(const std::string& profile, TrainConfig& c);

// the trainer's keys as a table
void add_train_fields(ConfigTable& t, TrainConfig& c);

// build information that goes into config.json
nlohmann::json build_info(const TrainConfig& c);

}  // namespace app
