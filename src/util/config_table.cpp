// The typed key table: registration, text and JSON parsing with checks, output, the learning hash.
#include "util/config_table.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "util/error.h"
#include "util/text.h"

namespace util {

using Type = ConfigField::Type;

// ---- table construction ----

void ConfigTable::add(ConfigField f) {
  for (auto& g : fields_) PACO_CHECK(g.key != f.key, "config key registered twice");
  fields_.push_back(std::move(f));
}

// a field of the given type and range (the rest default)
static ConfigField make_field(const std::string& key, Type type, void* p, double lo, double hi,
                              const std::string& help) {
  ConfigField f;
  f.key = key;
  f.type = type;
  f.ptr = p;
  f.lo = lo;
  f.hi = hi;
  f.help = help;
  return f;
}

void ConfigTable::add_int(const std::string& key, int32_t* p, double lo, double hi,
                          const std::string& help) {
  add(make_field(key, Type::Int32, p, lo, hi, help));
}
void ConfigTable::add_int(const std::string& key, int64_t* p, double lo, double hi,
                          const std::string& help) {
  add(make_field(key, Type::Int64, p, lo, hi, help));
}
void ConfigTable::add_float(const std::string& key, double* p, double lo, double hi,
                            const std::string& help, bool lo_open) {
  ConfigField f = make_field(key, Type::Float64, p, lo, hi, help);
  f.lo_open = lo_open;
  add(std::move(f));
}
void ConfigTable::add_bool(const std::string& key, bool* p, const std::string& help) {
  add(make_field(key, Type::Bool, p, kAnyLo, kAnyHi, help));
}
void ConfigTable::add_string(const std::string& key, std::string* p, const std::string& help) {
  add(make_field(key, Type::String, p, kAnyLo, kAnyHi, help));
}
void ConfigTable::add_choice(const std::string& key, std::string* p,
                             std::vector<std::string> choices, const std::string& help) {
  ConfigField f = make_field(key, Type::Choice, p, kAnyLo, kAnyHi, help);
  f.choices = std::move(choices);
  add(std::move(f));
}

void ConfigTable::mark_run_control(const std::string& key) {
  must_find(key, "internal").run_control = true;
}

void ConfigTable::mark_hidden(const std::string& key) { must_find(key, "internal").hidden = true; }

void ConfigTable::mark_hash_neutral(const std::string& key, const nlohmann::json& value) {
  must_find(key, "internal").hash_neutral = value.dump();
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
    if (f.hidden) continue;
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

// ---- how a field reads ----

const char* ConfigTable::type_name(const ConfigField& f) {
  switch (f.type) {
    case Type::Int32:
    case Type::Int64:
      return "int";
    case Type::Float64:
      return "number";
    case Type::Bool:
      return "bool";
    case Type::String:
      return "string";
    case Type::Choice:
      return "choice";
  }
  return "?";
}

std::string ConfigTable::range_text(const ConfigField& f) {
  if (f.type == Type::Choice) {
    std::string s;
    for (auto& c : f.choices) s += (s.empty() ? "" : ", ") + c;
    return s;
  }
  if (f.lo > f.hi) return "";
  return util::fmt("%s%g, %g%s", f.lo_open ? "(" : "[", f.lo, f.hi, std::isinf(f.hi) ? ")" : "]");
}

// ---- range and type checks ----

// what a value of the field must be, for errors: "an integer in [1, 256]", "one of a|b"
static std::string expected_text(const ConfigField& f) {
  switch (f.type) {
    case Type::Int32:
    case Type::Int64:
    case Type::Float64: {
      const std::string r = ConfigTable::range_text(f);
      return std::string(f.type == Type::Float64 ? "a number" : "an integer") +
             (r.empty() ? "" : " in " + r);
    }
    case Type::Bool:
      return "true or false";
    case Type::String:
      return "a string";
    case Type::Choice: {
      std::string s;
      for (auto& c : f.choices) s += (s.empty() ? "" : "|") + c;
      return "one of " + s;
    }
  }
  return "?";
}

[[noreturn]] static void bad_value(const ConfigField& f, const std::string& value,
                                   const std::string& origin) {
  util::fail("%s: config key '%s' = '%s': expected %s", origin.c_str(), f.key.c_str(),
             value.c_str(), expected_text(f).c_str());
}

// a number the field accepts: finite, in range, whole for integers
static bool number_ok(const ConfigField& f, double v) {
  if (!std::isfinite(v)) return false;
  if (f.lo <= f.hi && (v < f.lo || v > f.hi || (f.lo_open && v == f.lo))) return false;
  return f.type == Type::Float64 || v == std::floor(v);
}

// store a checked number into the field
static void store_number(const ConfigField& f, double v, const std::string& text,
                         const std::string& origin) {
  if (!number_ok(f, v)) bad_value(f, text, origin);
  switch (f.type) {
    case Type::Int32:
      *(int32_t*)f.ptr = (int32_t)v;
      break;
    case Type::Int64:
      *(int64_t*)f.ptr = (int64_t)v;
      break;
    case Type::Float64:
      *(double*)f.ptr = v;
      break;
    default:
      PACO_CHECK(false, "not a number field");
  }
}

static bool is_choice(const ConfigField& f, const std::string& v) {
  return std::find(f.choices.begin(), f.choices.end(), v) != f.choices.end();
}

void ConfigTable::set_text(const std::string& key, const std::string& value,
                           const std::string& origin) {
  ConfigField& f = must_find(key, origin);
  switch (f.type) {
    case Type::Int32:
    case Type::Int64:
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
      if (value == "true" || value == "1" || value == "on")
        *(bool*)f.ptr = true;
      else if (value == "false" || value == "0" || value == "off")
        *(bool*)f.ptr = false;
      else
        bad_value(f, value, origin);
      break;
    case Type::String:
      *(std::string*)f.ptr = value;
      break;
    case Type::Choice:
      if (!is_choice(f, value)) bad_value(f, value, origin);
      *(std::string*)f.ptr = value;
      break;
  }
}

void ConfigTable::set_json(const std::string& key, const nlohmann::json& v,
                           const std::string& origin) {
  ConfigField& f = must_find(key, origin);
  switch (f.type) {
    case Type::Int32:
    case Type::Int64:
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
  }
}

void ConfigTable::apply_json(const nlohmann::json& obj, const std::string& origin,
                             const std::string& prefix) {
  if (!obj.is_object()) util::fail("%s: expected a JSON object of config keys", origin.c_str());
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      apply_json(*it, origin, key);
    else
      set_json(key, *it, origin);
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
  // a config.json written by us holds build info beside the keys: skip that section
  if (j.is_object()) j.erase("build");
  apply_json(j, path);
}

void ConfigTable::apply_assignment(const std::string& kv) {
  auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) util::fail("--set '%s': expected key=value", kv.c_str());
  set_text(kv.substr(0, eq), kv.substr(eq + 1), "--set");
}

void ConfigTable::check_values(const std::string& origin) const {
  for (auto& f : fields_) {
    const bool ok = f.type == Type::Int32     ? number_ok(f, *(int32_t*)f.ptr)
                    : f.type == Type::Int64   ? number_ok(f, (double)*(int64_t*)f.ptr)
                    : f.type == Type::Float64 ? number_ok(f, *(double*)f.ptr)
                    : f.type == Type::Choice  ? is_choice(f, *(std::string*)f.ptr)
                                              : true;
    if (!ok) bad_value(f, value_text(f.key), origin);
  }
}

// ---- output ----

nlohmann::json ConfigTable::value_json(const ConfigField& f) const {
  switch (f.type) {
    case Type::Int32:
      return *(int32_t*)f.ptr;
    case Type::Int64:
      return *(int64_t*)f.ptr;
    case Type::Float64: {
      // whole numbers as JSON integers ("loss_threshold": 3000): config.json files and the
      // learning hash of every earlier run were written that way
      const double d = *(double*)f.ptr;
      if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9e15) return (int64_t)d;
      return d;
    }
    case Type::Bool:
      return *(bool*)f.ptr;
    case Type::String:
    case Type::Choice:
      return *(std::string*)f.ptr;
  }
  return nullptr;
}

nlohmann::json ConfigTable::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (auto& f : fields_) j[f.key] = value_json(f);
  return j;
}

std::string ConfigTable::value_text(const std::string& key) const {
  const ConfigField* f = find(key);
  PACO_CHECK(f, "value_text of an unknown key");
  nlohmann::json v = value_json(*f);
  return v.is_string() ? v.get<std::string>() : v.dump();
}

uint64_t ConfigTable::learning_hash() const {
  // FNV-1a over "key=value;" of the keys that shape learning, in registration order
  uint64_t h = 0xcbf29ce484222325ull;
  for (auto& f : fields_) {
    if (f.run_control) continue;
    if (!f.hash_neutral.empty() && value_json(f).dump() == f.hash_neutral) continue;
    std::string s = f.key + "=" + value_json(f).dump() + ";";
    for (unsigned char ch : s) h = (h ^ ch) * 0x100000001b3ull;
  }
  return h;
}

}  // namespace util
