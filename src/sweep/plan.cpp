// The sweep plan: reading, the whole-plan check through the trainer's key table, point names.
#include "sweep/plan.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "train/eval.h"
#include "train/trainer.h"
#include "util/error.h"

namespace sweep {

namespace {

// keys the launchers set themselves (a plan that sets them is refused, saying why)
const std::map<std::string, std::string>& launcher_keys() {
  static const std::map<std::string, std::string> k = {
      {"run_dir", "the sweep puts each point in SWEEP_DIR/runs/<point>"},
      {"threads", "set by the launcher: --threads / --parallel locally, slurm.cpus_per_task"},
      {"stop_relaunch_exit", "set by the sweep when the plan has \"stop_relaunch\""},
  };
  return k;
}

// the keys that select what the table starts from (flags of `train`, not --set keys)
bool is_start_key(const std::string& k) {
  return k == "preset" || k == "profile" || k == "backend";
}

// a nested object's leaves as "a.b" keys (as a config file's nested objects are read)
void flatten(const nlohmann::json& obj, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::json>>* out) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      flatten(*it, key, out);
    else
      out->emplace_back(key, *it);
  }
}

// a point name's part for a value: characters outside [A-Za-z0-9._=+-] become '_'
std::string safe(const std::string& text) {
  std::string s;
  for (char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '=' || c == '+' || c == '-';
    s += ok ? c : '_';
  }
  return s;
}

// text that goes into an sbatch script line: no line breaks, no quotes
std::string script_text(const nlohmann::json& v, const std::string& what, const std::string& path) {
  if (!v.is_string()) util::fail("%s: slurm.%s: expected a string", path.c_str(), what.c_str());
  const std::string s = v.get<std::string>();
  if (s.find_first_of("\n\r'\"`$\\") != std::string::npos)
    util::fail(
        "%s: slurm.%s: line breaks, quotes, '$', '`' and '\\' are not allowed (an sbatch "
        "script line holds it)",
        path.c_str(), what.c_str());
  return s;
}

// an integer plan option in [lo, hi]
int64_t int_option(const nlohmann::json& v, const std::string& what, double lo, double hi,
                   const std::string& path) {
  if (!v.is_number() || v.get<double>() != (double)(int64_t)v.get<double>() ||
      v.get<double>() < lo || v.get<double>() > hi)
    util::fail("%s: %s = %s: expected an integer in [%g, %g]", path.c_str(), what.c_str(),
               v.dump().c_str(), lo, hi);
  return (int64_t)v.get<double>();
}

StopRelaunch read_stop_relaunch(const nlohmann::json& j, const std::string& path) {
  StopRelaunch r;
  if (j.is_boolean()) {
    r.enabled = j.get<bool>();
    return r;
  }
  if (!j.is_object())
    util::fail("%s: stop_relaunch: expected an object {\"max_relaunches\": R, \"seed_offset\": O}",
               path.c_str());
  r.enabled = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "max_relaunches")
      r.max_relaunches = (int)int_option(*it, "stop_relaunch.max_relaunches", 1, 100, path);
    else if (it.key() == "seed_offset")
      r.seed_offset = int_option(*it, "stop_relaunch.seed_offset", 1, 1e12, path);
    else
      util::fail("%s: stop_relaunch: unknown key '%s' (expected max_relaunches, seed_offset)",
                 path.c_str(), it.key().c_str());
  }
  return r;
}

SlurmOptions read_slurm(const nlohmann::json& j, const std::string& path) {
  SlurmOptions o;
  if (!j.is_object()) util::fail("%s: slurm: expected an object", path.c_str());
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k == "cpus_per_task")
      o.cpus_per_task = (int)int_option(*it, "slurm.cpus_per_task", 1, 4096, path);
    else if (k == "signal_s")
      o.signal_s = (int)int_option(*it, "slurm.signal_s", 0, 86400, path);
    else if (k == "max_running")
      o.max_running = (int)int_option(*it, "slurm.max_running", 0, 1e6, path);
    else if (k == "mem")
      o.mem = it->is_number() ? std::to_string(int_option(*it, "slurm.mem", 1, 1e12, path)) + "M"
                              : script_text(*it, k, path);
    else if (k == "time")
      o.time = script_text(*it, k, path);
    else if (k == "partition")
      o.partition = script_text(*it, k, path);
    else if (k == "account")
      o.account = script_text(*it, k, path);
    else if (k == "extra") {
      if (!it->is_array())
        util::fail("%s: slurm.extra: expected a list of sbatch options", path.c_str());
      for (auto& e : *it) o.extra.push_back(script_text(e, "extra", path));
    } else
      util::fail(
          "%s: slurm: unknown key '%s' (expected cpus_per_task, mem, time, partition, "
          "account, signal_s, max_running, extra)",
          path.c_str(), k.c_str());
  }
  if (!o.mem.empty() && !check_mem_text(o.mem))
    util::fail("%s: slurm.mem '%s': expected a size as sbatch --mem takes it (4000M, 4G)",
               path.c_str(), o.mem.c_str());
  return o;
}

}  // namespace

bool check_mem_text(const std::string& mem) {
  size_t digits = 0;
  while (digits < mem.size() && mem[digits] >= '0' && mem[digits] <= '9') ++digits;
  if (digits == 0) return false;
  const std::string unit = mem.substr(digits);
  return unit.empty() || unit == "K" || unit == "M" || unit == "G" || unit == "T";
}

std::string value_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

Plan load_plan(const std::string& path, const std::string& dir) {
  Plan plan;
  plan.path = path;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) util::fail("%s: cannot open the sweep plan", path.c_str());
    plan.text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  try {
    plan.json = nlohmann::json::parse(plan.text);
  } catch (const std::exception& e) {
    const std::string m = e.what();
    util::fail("%s: not valid JSON (%s)", path.c_str(), m.c_str());
  }
  const nlohmann::json& j = plan.json;
  if (!j.is_object())
    util::fail("%s: expected a JSON object {\"dir\": ..., \"base\": {...}, \"grid\": {...}}",
               path.c_str());
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "dir" && it.key() != "base" && it.key() != "grid" &&
        it.key() != "stop_relaunch" && it.key() != "slurm" && it.key() != "about")
      util::fail(
          "%s: unknown plan key '%s' (expected dir, base, grid, stop_relaunch, slurm, about)",
          path.c_str(), it.key().c_str());

  // the sweep folder: given, or the plan's (relative to the current folder)
  std::string d = dir;
  if (d.empty()) {
    if (!j.contains("dir") || !j["dir"].is_string() || j["dir"].get<std::string>().empty())
      util::fail("%s: \"dir\" (the sweep folder) is missing or not a string", path.c_str());
    d = j["dir"].get<std::string>();
  }
  plan.dir = std::filesystem::absolute(d).lexically_normal().string();
  while (plan.dir.size() > 1 && plan.dir.back() == '/') plan.dir.pop_back();

  // base keys and grid lists, flat
  std::vector<std::pair<std::string, nlohmann::json>> base, grid;
  if (j.contains("base")) {
    if (!j["base"].is_object())
      util::fail("%s: \"base\": expected an object of config keys", path.c_str());
    flatten(j["base"], "", &base);
  }
  if (j.contains("grid")) {
    if (!j["grid"].is_object())
      util::fail("%s: \"grid\": expected an object of config keys, each a list of values",
                 path.c_str());
    flatten(j["grid"], "", &grid);
  }
  std::set<std::string> base_keys;
  for (auto& [k, v] : base) {
    if (v.is_array() || v.is_null())
      util::fail("%s: base: '%s' must be one value (lists go in \"grid\")", path.c_str(),
                 k.c_str());
    base_keys.insert(k);
  }
  for (auto& [k, v] : grid) {
    if (!v.is_array() || v.empty())
      util::fail("%s: grid: '%s' must be a non-empty list of values", path.c_str(), k.c_str());
    for (auto& e : v)
      if (e.is_array() || e.is_object() || e.is_null())
        util::fail("%s: grid: '%s' has a value that is not a number, string or bool (%s)",
                   path.c_str(), k.c_str(), e.dump().c_str());
    if (base_keys.count(k))
      util::fail("%s: '%s' is in both base and grid (give it in one of them)", path.c_str(),
                 k.c_str());
  }
  for (auto* list : {&base, &grid})
    for (auto& [k, v] : *list) {
      auto reserved = launcher_keys().find(k);
      if (reserved != launcher_keys().end())
        util::fail("%s: '%s' cannot be set in a plan (%s)", path.c_str(), k.c_str(),
                   reserved->second.c_str());
      if (is_start_key(k))
        for (auto& e : v.is_array() ? v : nlohmann::json::array({v}))
          if (!e.is_string())
            util::fail("%s: '%s' = %s: expected a string", path.c_str(), k.c_str(),
                       e.dump().c_str());
    }
  if (j.contains("stop_relaunch"))
    plan.stop_relaunch = read_stop_relaunch(j["stop_relaunch"], path);
  if (j.contains("slurm")) plan.slurm = read_slurm(j["slurm"], path);

  // the grid's key order: the preset first, the seed last, the rest alphabetically between
  std::sort(grid.begin(), grid.end(), [](const auto& a, const auto& b) {
    auto rank = [](const std::string& k) { return k == "preset" ? 0 : k == "seed" ? 2 : 1; };
    if (rank(a.first) != rank(b.first)) return rank(a.first) < rank(b.first);
    return a.first < b.first;
  });

  // every combination, the last key fastest
  std::vector<size_t> at(grid.size(), 0);
  std::set<std::string> names;
  const int64_t default_seed = app::TrainConfig{}.seed;
  for (bool more = true; more;) {
    Point p;
    p.index = (int)plan.points.size();
    std::vector<std::pair<std::string, nlohmann::json>> grid_values;
    for (size_t g = 0; g < grid.size(); ++g)
      grid_values.emplace_back(grid[g].first, grid[g].second[at[g]]);
    // the name: preset, the other grid keys, the seed
    auto lookup = [&](const std::string& key, const std::string& fallback) {
      for (auto* list : {&base, &grid_values})
        for (auto& [k, v] : *list)
          if (k == key) return value_text(v);
      return fallback;
    };
    p.backend = lookup("backend", "mt10");
    p.preset = lookup("preset", "paco");
    p.profile = lookup("profile", "paper");
    p.method = safe(p.preset);
    for (auto& [k, v] : grid_values)
      if (k != "preset" && k != "seed") p.method += "-" + safe(k + "=" + value_text(v));
    // the seed part as given until the point is resolved (for messages), then the seed itself
    p.name = p.method + "-s" + safe(lookup("seed", std::to_string(default_seed)));
    // resolved as `train` would: preset and profile, then the keys (base first)
    const std::string where = path + ": point " + p.name;
    std::unique_ptr<app::Setup> s;
    try {
      s = app::make_setup(p.backend, p.preset, p.profile);
    } catch (const util::Error& e) {
      util::fail("%s: %s", where.c_str(), e.what());
    }
    p.keys = nlohmann::json::object();
    for (auto* list : {&base, &grid_values}) {
      const std::string origin = where + (list == &base ? " (base)" : " (grid)");
      for (auto& [k, v] : *list) {
        if (is_start_key(k)) continue;
        s->table.set_json(k, v, origin);
        if (k != "seed") p.keys[k] = v;
      }
    }
    try {
      s->backend->validate();
      p.planned_bytes = s->backend->planned_learner_bytes();
      p.process_bytes = p.planned_bytes + process_overhead_bytes(s->train.eval_episodes);
    } catch (const util::Error& e) {
      util::fail("%s: %s", where.c_str(), e.what());
    }
    p.seed = s->train.seed;
    p.name = p.method + "-s" + std::to_string(p.seed);
    p.env_steps = s->train.env_steps;
    if (!names.insert(p.name).second)
      util::fail(
          "%s: two points are named %s (grid values that differ only in characters "
          "outside [A-Za-z0-9._=+-], or a value listed twice)",
          path.c_str(), p.name.c_str());
    if (plan.stop_relaunch.enabled) {
      const StopRelaunch& r = plan.stop_relaunch;
      if (p.seed >= r.seed_offset)
        util::fail(
            "%s: stop_relaunch: seed %lld of point %s is not below seed_offset %lld (the "
            "relaunch seeds s + r x offset must not be any point's own seed)",
            path.c_str(), (long long)p.seed, p.name.c_str(), (long long)r.seed_offset);
      if ((double)p.seed + (double)r.max_relaunches * (double)r.seed_offset > 9e15)
        util::fail("%s: stop_relaunch: the relaunch seeds of point %s pass 9e15", path.c_str(),
                   p.name.c_str());
    }
    plan.points.push_back(std::move(p));
    // the next combination
    more = false;
    for (size_t g = grid.size(); g-- > 0;) {
      if (++at[g] < grid[g].second.size()) {
        more = true;
        break;
      }
      at[g] = 0;
    }
  }
  return plan;
}

size_t process_overhead_bytes(int eval_episodes) {
  const size_t wave = (size_t)std::min(std::max(eval_episodes, 1), app::kEvalWaveEpisodes);
  return ((size_t)74 + (size_t)66 * wave) << 20;
}

int64_t attempt_seed(const Plan& plan, const Point& p, int relaunch) {
  return p.seed + (int64_t)relaunch * plan.stop_relaunch.seed_offset;
}

std::string point_dir(const Plan& plan, const Point& p) { return plan.dir + "/runs/" + p.name; }

std::vector<std::string> train_args(const Plan& plan, const Point& p, int64_t seed, bool resume,
                                    int threads) {
  const std::string dir = point_dir(plan, p);
  std::vector<std::string> a;
  if (resume) {
    a = {"train", "--resume", dir, "--threads", std::to_string(threads)};
  } else {
    a = {"train",
         "--backend",
         p.backend,
         "--preset",
         p.preset,
         "--profile",
         p.profile,
         "--run-dir",
         dir,
         "--threads",
         std::to_string(threads),
         "--seed",
         std::to_string(seed)};
    for (auto it = p.keys.begin(); it != p.keys.end(); ++it) {
      a.push_back("--set");
      a.push_back(it.key() + "=" + value_text(*it));
    }
  }
  if (plan.stop_relaunch.enabled) {
    a.push_back("--set");
    a.push_back("stop_relaunch_exit=true");
  }
  return a;
}

}  // namespace sweep
