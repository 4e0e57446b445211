// The key/value configuration layer and the trainer's keys.
#include "config/config.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <vector>

#include "nn/tile_gemm.h"
#include "paco_git_commit.h"  // generated at build time
#include "util/error.h"
#include "util/text.h"

namespace app {

using Type = ConfigField::Type;

// ---- table construction ----

void ConfigTable::add(ConfigField f) {
  for (auto& g : fields_)
    PACO_CHECK(g.key != f.key, "config key registered twice");
  fields_.push_back(std::move(f));
}

void ConfigTable::add_int(const std::string& key, int32_t* p, double lo, double hi,
                          const std::string& help) {
  add({key, Type::Int32, p, lo, hi, {}, help, false, {}, {}});
}
void ConfigTable::add_int(const std::string& key, int64_t* p, double lo, double hi,
                          const std::string& help) {
  add({key, Type::Int64, p, lo, hi, {}, help, false, {}, {}});
}
void ConfigTable::add_float(const std::string& key, float* p, double lo, double hi,
                            const std::string& help) {
  add({key, Type::Float32, p, lo, hi, {}, help, false, {}, {}});
}
void ConfigTable::add_float(const std::string& key, double* p, double lo, double hi,
                            const std::string& help) {
  add({key, Type::Float64, p, lo, hi, {}, help, false, {}, {}});
}
void ConfigTable::add_bool(const std::string& key, bool* p, const std::string& help) {
  add({key, Type::Bool, p, 0, 0, {}, help, false, {}, {}});
}
void ConfigTable::add_string(const std::string& key, std::string* p, const std::string& help) {
  add({key, Type::String, p, 0, 0, {}, help, false, {}, {}});
}
void ConfigTable::add_choice(const std::string& key, std::string* p,
                             std::vector<std::string> choices, const std::string& help) {
  add({key, Type::Choice, p, 0, 0, std::move(choices), help, false, {}, {}});
}

void ConfigTable::add_external(const std::string& key,
                               std::function<void(const std::string&)> set,
                               std::function<std::string()> get, const std::string& help) {
  add({key, Type::External, nullptr, 0, 0, {}, help, false, std::move(set), std::move(get)});
}

void ConfigTable::mark_run_control(const std::string& key) {
  must_find(key, "internal").run_control = true;
}

const ConfigField* ConfigTable::find(const std::string& key) const {
  for (auto& f : fields_)
    if (f.key == key) return &f;
  return nullptr;
}

ConfigField& ConfigTable::must_find(const std::string& key, const std::string& origin) {
  for (auto& f : fields_)
    if (f.key == key) return f;
  util::fail("%s: unknown config key '%s'%s", origin.c_str(), key.c_str(), suggest(key).c_str());
}

// ---- suggestions for a mistyped key ----

namespace {

// the words of a key's last part ("sac.actor_lr" -> {"actor", "lr"}), two letters or more
std::vector<std::string> key_words(const std::string& key) {
  std::vector<std::string> words;
  std::stringstream last(key.substr(key.rfind('.') == std::string::npos ? 0 : key.rfind('.') + 1));
  for (std::string w; std::getline(last, w, '_');)
    if (w.size() >= 2) words.push_back(w);
  return words;
}

}  // namespace

std::string ConfigTable::suggest(const std::string& key) const {
  // the keys a few edits away or sharing a word of the last part, closest first, at most five
  const std::vector<std::string> words = key_words(key);
  std::vector<std::pair<size_t, std::string>> near;
  for (auto& f : fields_) {
    const size_t d = util::edit_distance(key, f.key);
    bool shares = false;
    for (auto& w : key_words(f.key))
      for (auto& u : words) shares = shares || w == u;
    if (d <= std::max<size_t>(2, key.size() / 3) || shares) near.emplace_back(d, f.key);
  }
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string text;
  for (size_t i = 0; i < near.size() && i < 5; ++i) text += (i ? ", " : "") + near[i].second;
  return text.empty() ? "" : " (did you mean: " + text + "?)";
}

// ---- range and type checks ----

static std::string range_text(const ConfigField& f) {
  if (f.lo > f.hi) return "";
  return util::fmt(" in [%g, %g]", f.lo, f.hi);
}

static const char* type_name(Type t) {
  switch (t) {
    case Type::Int32:
    case Type::Int64: return "an integer";
    case Type::Float32:
    case Type::Float64: return "a number";
    case Type::Bool: return "true or false";
    case Type::String: return "a string";
    case Type::Choice: return "one of";
    case Type::External: return "a valid value";
  }
  return "?";
}

static std::string choices_text(const ConfigField& f) {
  std::string s;
  for (auto& c : f.choices) s += (s.empty() ? "" : "|") + c;
  return s;
}

[[noreturn]] static void bad_value(const ConfigField& f, const std::string& value,
                                   const std::string& origin) {
  if (f.type == Type::Choice)
    util::fail("%s: config key '%s' = '%s': expected one of %s", origin.c_str(), f.key.c_str(),
               value.c_str(), choices_text(f).c_str());
  util::fail("%s: config key '%s' = '%s': expected %s%s", origin.c_str(), f.key.c_str(),
             value.c_str(), type_name(f.type), range_text(f).c_str());
}

// store a checked number into the field
static void store_number(const ConfigField& f, double v, const std::string& text,
                         const std::string& origin) {
  if (!std::isfinite(v)) bad_value(f, text, origin);
  if (f.lo <= f.hi && (v < f.lo || v > f.hi)) bad_value(f, text, origin);
  switch (f.type) {
    case Type::Int32:
      if (v != std::floor(v)) bad_value(f, text, origin);
      *(int32_t*)f.ptr = (int32_t)v;
      break;
    case Type::Int64:
      if (v != std::floor(v)) bad_value(f, text, origin);
      *(int64_t*)f.ptr = (int64_t)v;
      break;
    case Type::Float32: *(float*)f.ptr = (float)v; break;
    case Type::Float64: *(double*)f.ptr = v; break;
    default: PACO_CHECK(false, "not a number field");
  }
}

void ConfigTable::set_text(const std::string& key, const std::string& value,
                           const std::string& origin) {
  ConfigField& f = must_find(key, origin);
  switch (f.type) {
    case Type::Int32:
    case Type::Int64:
    case Type::Float32:
    case Type::Float64: {
      // strtod accepts "1e6" for integers too (then checked to be whole)
      const char* s = value.c_str();
      char* end = nullptr;
      errno = 0;
      double v = std::strtod(s, &end);
      if (value.empty() || end == s || *end != '\0' || errno == ERANGE) bad_value(f, value, origin);
      store_number(f, v, value, origin);
      break;
    }
    case Type::Bool:
      if (value == "true" || value == "1" || value == "on") *(bool*)f.ptr = true;
      else if (value == "false" || value == "0" || value == "off") *(bool*)f.ptr = false;
      else bad_value(f, value, origin);
      break;
    case Type::String: *(std::string*)f.ptr = value; break;
    case Type::External:
      // the owning module's message names the key and the expected value
      try {
        f.set_fn(value);
      } catch (const util::Error& e) {
        util::fail("%s: config key '%s' = '%s': %s", origin.c_str(), f.key.c_str(),
                   value.c_str(), e.what());
      }
      break;
    case Type::Choice: {
      bool ok = false;
      for (auto& c : f.choices) ok |= (c == value);
      if (!ok) bad_value(f, value, origin);
      *(std::string*)f.ptr = value;
      break;
    }
  }
}

void ConfigTable::set_json(const std::string& key, const nlohmann::json& v,
                           const std::string& origin) {
  ConfigField& f = must_find(key, origin);
  switch (f.type) {
    case Type::Int32:
    case Type::Int64:
    case Type::Float32:
    case Type::Float64:
      if (!v.is_number()) bad_value(f, v.dump(), origin);
      store_number(f, v.get<double>(), v.dump(), origin);
      break;
    case Type::Bool:
      if (!v.is_boolean()) bad_value(f, v.dump(), origin);
      *(bool*)f.ptr = v.get<bool>();
      break;
    case Type::String:
    case Type::Choice:
      if (!v.is_string()) bad_value(f, v.dump(), origin);
      set_text(key, v.get<std::string>(), origin);
      break;
    case Type::External:
      if (v.is_object() || v.is_array() || v.is_null()) bad_value(f, v.dump(), origin);
      set_text(key, v.is_string() ? v.get<std::string>() : v.dump(), origin);
      break;
  }
}

void ConfigTable::apply_json(const nlohmann::json& obj, const std::string& origin,
                             const std::string& prefix) {
  if (!obj.is_object()) util::fail("%s: expected a JSON object of config keys", origin.c_str());
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) apply_json(*it, origin, key);
    else set_json(key, *it, origin);
  }
}

void ConfigTable::apply_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) util::fail("%s: cannot open config file", path.c_str());
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    std::string msg = e.what();
    util::fail("%s: not valid JSON (%s)", path.c_str(), msg.c_str());
  }
  // a config.json written by us holds build info beside the keys: skip those sections
  if (j.is_object()) {
    j.erase("build");
  }
  apply_json(j, path);
}

void ConfigTable::apply_assignment(const std::string& kv) {
  auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    util::fail("--set '%s': expected key=value", kv.c_str());
  set_text(kv.substr(0, eq), kv.substr(eq + 1), "--set");
}

// ---- output ----

static nlohmann::json field_json(const ConfigField& f) {
  switch (f.type) {
    case Type::Int32: return *(int32_t*)f.ptr;
    case Type::Int64: return *(int64_t*)f.ptr;
    case Type::Float32: return (double)*(float*)f.ptr;
    case Type::Float64: return *(double*)f.ptr;
    case Type::Bool: return *(bool*)f.ptr;
    case Type::String:
    case Type::Choice: return *(std::string*)f.ptr;
    case Type::External: {
      // numbers and booleans as JSON values, the rest as strings
      std::string t = f.get_fn();
      if (t == "true") return true;
      if (t == "false") return false;
      char* end = nullptr;
      double d = std::strtod(t.c_str(), &end);
      if (!t.empty() && end && *end == '\0' && std::isfinite(d)) {
        if (d == std::floor(d) && std::abs(d) < 9e15 && t.find_first_of(".eE") == std::string::npos)
          return (int64_t)d;
        return d;
      }
      return t;
    }
  }
  return nullptr;
}

nlohmann::json ConfigTable::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (auto& f : fields_) j[f.key] = field_json(f);
  return j;
}

std::string ConfigTable::value_text(const std::string& key) const {
  const ConfigField* f = find(key);
  PACO_CHECK(f, "value_text of an unknown key");
  nlohmann::json v = field_json(*f);
  return v.is_string() ? v.get<std::string>() : v.dump();
}

uint64_t ConfigTable::learning_hash() const {
  // FNV-1a over "key=value;" of the keys that shape learning, in registration order
  uint64_t h = 0xcbf29ce484222325ull;
  for (auto& f : fields_) {
    if (f.run_control) continue;
    std::string s = f.key + "=" + field_json(f).dump() + ";";
    for (unsigned char ch : s) h = (h ^ ch) * 0x100000001b3ull;
  }
  return h;
}

// ---- the trainer's keys ----

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {
      "paco",           "paco-maskout",     "paco-vanilla",    "paco-k3",
      "paco-k8",        "paco-k10-onehot",  "paco-output-only", "paco-actor-only",
      "mt-sac",         "mh-sac",           "single-task-sac"};
  return names;
}

void apply_profile_to_train(const std::string& profile, TrainConfig& c) {
  c.profile = profile;
  if (profile == "paper") {
    c.env_steps = 20000000;
    c.warmup_vec_steps = 1500;
    c.eval_every = 200000;
    c.eval_episodes = 10;
    c.ckpt_every = 1000000;
    c.log_every = 10000;
    c.note = "";
  } else if (profile == "small") {
    // 1M env steps; the learner side shrinks the nets and the batch (not the paper's setting)
    c.env_steps = 1000000;
    c.warmup_vec_steps = 1500;
    c.eval_every = 100000;
    c.eval_episodes = 10;
    c.ckpt_every = 100000;
    c.log_every = 10000;
    c.note = "small profile: not the paper's setting";
  } else if (profile == "tiny") {
    // a few seconds, for tests
    c.env_steps = 2000;
    c.warmup_vec_steps = 20;
    c.eval_every = 1000;
    c.eval_episodes = 1;
    c.ckpt_every = 500;
    c.log_every = 200;
    c.episode_length = 50;
    c.note = "tiny profile for tests: not the paper's setting";
  } else {
    util::fail("--profile '%s': expected paper, small or tiny", profile.c_str());
  }
}

void add_train_fields(ConfigTable& t, TrainConfig& c) {
  t.add_choice("backend", &c.backend, {"mt10", "toy"}, "environments + learner");
  t.add_choice("preset", &c.preset, preset_names(), "experiment preset");
  t.add_choice("profile", &c.profile, {"paper", "small", "tiny"}, "run sizes");
  t.add_int("env_steps", &c.env_steps, 1, 1e12, "total env steps over all tasks");
  t.add_int("warmup_vec_steps", &c.warmup_vec_steps, 0, 1e9, "vector steps before updates");
  t.add_choice("warmup_policy", &c.warmup_policy, {"initial", "uniform"},
               "actions during warm-up");
  t.add_int("eval_every", &c.eval_every, 0, 1e12,
            "env steps between evaluations (0: only the final one)");
  t.add_int("eval_episodes", &c.eval_episodes, 1, 1e6, "eval episodes per task");
  t.add_int("ckpt_every", &c.ckpt_every, 0, 1e12,
            "env steps between checkpoints (0: only the final one and on a signal)");
  t.add_int("keep_checkpoints", &c.keep_checkpoints, 1, 1e6, "checkpoints kept");
  t.add_int("seed", &c.seed, 0, 9.007199254740992e15, "root seed");
  t.add_int("threads", &c.threads, 1, 1024, "OpenMP threads");
  t.add_string("run_dir", &c.run_dir, "run folder");
  t.add_choice("variation", &c.variation, {"rand", "fixed", "fresh"},
               "MT10-rand, MT10-fixed, or fresh uniform draws");
  t.add_string("assets", &c.assets, "genuine Meta-World V2 assets dir (empty: our scenes)");
  t.add_int("episode_length", &c.episode_length, 1, 100000, "env steps per episode");
  t.add_int("log_every", &c.log_every, 1, 1e12, "env steps between train.csv rows");
  t.add_int("events_per_window", &c.events_per_window, 0, 1e9,
            "events.jsonl lines per task per log window; further events: one summed line");
  t.add_bool("tensorboard", &c.tensorboard, "write a TensorBoard event file");
  t.add_int("stop_after", &c.stop_after, 0, 1e12, "stop with a checkpoint at this env step");
  t.add_string("dump_params", &c.dump_params, "write the learner parameters here at exit");
  t.add_string("note", &c.note, "free text");
  for (const char* k : {"env_steps", "eval_every", "eval_episodes", "ckpt_every",
                        "keep_checkpoints", "run_dir", "log_every", "tensorboard", "stop_after",
                        "dump_params", "note", "threads", "events_per_window"})
    t.mark_run_control(k);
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

}  // namespace app
