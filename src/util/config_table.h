// One typed table of named configuration keys. Each key points straight into the struct that owns
// the value (the trainer's TrainConfig, the learner's paco::Config, a backend's own), so there is
// no text layer between modules: text (--set key=value) and JSON (config files) are parsed,
// type- and range-checked here once, and every error is one util::Error line naming the key and
// what is expected.
//
// It lives in src/util because both the learner (src/paco registers paco::Config as "sac.<key>")
// and the trainer (src/config, src/train) fill the same table: util is below both of them, so
// neither has to depend on the other for it and the CMake layering stays acyclic.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace util {

// one named, typed, range-checked value that lives in some struct (the table points into it)
struct ConfigField {
  enum class Type { Int32, Int64, Float64, Bool, String, Choice };
  std::string key;  // e.g. "env_steps" or "sac.batch_per_task"
  Type type = Type::String;
  void* ptr = nullptr;               // points at the struct member
  double lo = 1, hi = 0;             // range of a number (lo > hi: any finite value)
  bool lo_open = false;              // the range excludes lo: (lo, hi]
  std::vector<std::string> choices;  // allowed values of a Choice
  std::string help;                  // one line: what the key means
  bool run_control = false;          // may change on --resume (does not change what is learned)
  bool hidden = false;               // left out of --help and the docs (test fixtures' keys)
  // a learning key added after checkpoints existed: while it has this value (JSON text, its
  // default) it is left out of learning_hash, so older checkpoints still match ("" = always in)
  std::string hash_neutral;
};

// "no range": any finite number
constexpr double kAnyLo = 1, kAnyHi = 0;

// the key/value layer: a list of fields over one or more structs
class ConfigTable {
 public:
  // numbers: inclusive [lo, hi] (lo_open: (lo, hi]; hi may be infinity; lo > hi: no range)
  void add_int(const std::string& key, int32_t* p, double lo, double hi, const std::string& help);
  void add_int(const std::string& key, int64_t* p, double lo, double hi, const std::string& help);
  void add_float(const std::string& key, double* p, double lo, double hi, const std::string& help,
                 bool lo_open = false);
  void add_bool(const std::string& key, bool* p, const std::string& help);
  void add_string(const std::string& key, std::string* p, const std::string& help);
  void add_choice(const std::string& key, std::string* p, std::vector<std::string> choices,
                  const std::string& help);
  // mark keys that may be changed when resuming (run length, logging, stop/dump flags)
  void mark_run_control(const std::string& key);
  // mark keys kept out of --help and the docs (they still work, e.g. for tests)
  void mark_hidden(const std::string& key);
  // a key added later: at `value` (its default) it leaves the learning hash as it was before the
  // key existed; any other value changes it
  void mark_hash_neutral(const std::string& key, const nlohmann::json& value);

  // set one key from text ("--set key=value"); `origin` names where it came from in errors
  void set_text(const std::string& key, const std::string& value, const std::string& origin);
  // set one key from a JSON value (config file)
  void set_json(const std::string& key, const nlohmann::json& v, const std::string& origin);
  // set every key of a flat JSON object (nested objects are joined with '.'); unknown keys fail
  void apply_json(const nlohmann::json& obj, const std::string& origin,
                  const std::string& prefix = "");
  // read a JSON file and apply it (a run's config.json: its "build" section is skipped)
  void apply_file(const std::string& path);
  // "key=value" as given to --set
  void apply_assignment(const std::string& kv);
  // every current value within its range / choices (values set directly in the struct);
  // failure -> one-line util::Error prefixed by `origin`
  void check_values(const std::string& origin) const;

  nlohmann::json to_json() const;  // flat object, every key
  nlohmann::json value_json(const ConfigField& f) const;
  std::string value_text(const std::string& key) const;
  const ConfigField* find(const std::string& key) const;
  // " (did you mean: a, b?)" for an unknown key: up to five keys a few edits away or sharing a
  // word of its last part, closest first; "" when none is near (hidden keys are not offered)
  std::string suggest(const std::string& key) const;
  const std::vector<ConfigField>& fields() const { return fields_; }
  // 64-bit hash of every non-run-control value (a checkpoint must match its run's config)
  uint64_t learning_hash() const;

  // how a field reads in --help and the docs
  static const char* type_name(const ConfigField& f);   // int | number | bool | string | choice
  static std::string range_text(const ConfigField& f);  // "[1, 256]", "(0, inf)", "a, b", ""

 private:
  ConfigField& must_find(const std::string& key, const std::string& origin);
  void add(ConfigField f);
  std::vector<ConfigField> fields_;
};

}  // namespace util
