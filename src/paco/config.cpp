#include "paco/config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <type_traits>

#include "nn/bf16_gemm.h"
#include "util/error.h"

namespace paco {

namespace {

struct PresetInfo {
  const char* name;
  const char* description;
  std::function<void(Config*)> apply;
};

// the presets: each starts from the paper defaults (Config{}) and changes only what it names
const std::vector<PresetInfo>& presets() {
  static const std::vector<PresetInfo> p = {
      {"paco", "PaCo: K=5 in every actor/critic layer, shared w, loss maskout + w-reset",
       [](Config*) {}},
      {"paco-maskout", "PaCo with loss maskout only (no w-reset)",
       [](Config* c) { c->reset = false; }},
      {"paco-vanilla", "PaCo without maskout and without w-reset",
       [](Config* c) {
         c->maskout = false;
         c->reset = false;
       }},
      {"paco-k3", "PaCo with K=3", [](Config* c) { c->K = 3; }},
      {"paco-k8", "PaCo with K=8", [](Config* c) { c->K = 8; }},
      {"paco-k10-onehot", "PaCo with K=T=10 and one-hot initial w (learned)",
       [](Config* c) {
         c->K = 10;
         c->w_init = "onehot";
       }},
      {"paco-output-only", "PaCo with only the output layers of actor and critics compositional",
       [](Config* c) { c->layout = "output-only"; }},
      {"paco-actor-only", "PaCo actor, critics plain MT-SAC nets (one-hot appended)",
       [](Config* c) { c->layout = "actor-only"; }},
      {"mt-sac", "MT-SAC: K=1 shared nets, one-hot task id appended, stop-relaunch detector",
       [](Config* c) {
         c->layout = "shared";
         c->K = 1;
         c->w_init = "normal";
         c->learn_w = false;
         c->append_task_id = true;
         c->maskout = false;
         c->reset = false;
         c->stop_relaunch = true;
       }},
      {"mh-sac", "MH-SAC: shared trunk, per-task output layer (K=T one-hot w), one-hot input",
       [](Config* c) {
         c->layout = "multi-head";
         c->K = c->num_tasks;
         c->w_init = "onehot";
         c->learn_w = false;
         c->identical_init = false;
         c->append_task_id = true;
         c->maskout = false;
         c->reset = false;
         c->stop_relaunch = true;
       }},
      {"single-task-sac", "T independent SAC nets: K=T, fixed one-hot w, independent init",
       [](Config* c) {
         c->layout = "single-task";
         c->K = c->num_tasks;
         c->w_init = "onehot";
         c->learn_w = false;
         c->identical_init = false;
         c->append_task_id = false;
         c->maskout = false;
         c->reset = false;
         c->stop_relaunch = true;
       }},
  };
  return p;
}

// parse helpers: whole string must be consumed
long long parse_int(const std::string& key, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0)
    util::fail("config %s: '%s' is not an integer", key.c_str(), v.c_str());
  return x;
}
double parse_double(const std::string& key, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno != 0 || !std::isfinite(x))
    util::fail("config %s: '%s' is not a finite number", key.c_str(), v.c_str());
  return x;
}
bool parse_bool(const std::string& key, const std::string& v) {
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  util::fail("config %s: '%s' is not a boolean (true/false)", key.c_str(), v.c_str());
}
std::string fmt_double(double x) { return util::fmt("%.17g", x); }

// the field table: key -> (setter, getter)
struct Field {
  std::function<void(Config*, const std::string&, const std::string&)> set;
  std::function<std::string(const Config&)> get;
};

#define PACO_INT_FIELD(f)                                                               \
  {                                                                                     \
#f, {                                                                               \
      [](Config* c, const std::string& k, const std::string& v) {                       \
        const long long x = parse_int(k, v);                                            \
        c->f = (decltype(c->f))x;                                                       \
        if ((long long)c->f != x || (std::is_unsigned<decltype(c->f)>::value && x < 0)) \
          util::fail("config %s: %s is out of range", #f, v.c_str());                   \
      },                                                                                \
          [](const Config& c) { return std::to_string(c.f); }                           \
    }                                                                                   \
  }
#define PACO_DOUBLE_FIELD(f)                                                                    \
  {                                                                                             \
#f, {                                                                                       \
      [](Config* c, const std::string& k, const std::string& v) { c->f = parse_double(k, v); }, \
          [](const Config& c) { return fmt_double(c.f); }                                       \
    }                                                                                           \
  }
#define PACO_BOOL_FIELD(f)                                                                    \
  {                                                                                           \
#f, {                                                                                     \
      [](Config* c, const std::string& k, const std::string& v) { c->f = parse_bool(k, v); }, \
          [](const Config& c) { return std::string(c.f ? "true" : "false"); }                 \
    }                                                                                         \
  }
#define PACO_STRING_FIELD(f)                                                 \
  {                                                                          \
#f, {                                                                    \
      [](Config* c, const std::string&, const std::string& v) { c->f = v; }, \
          [](const Config& c) { return c.f; }                                \
    }                                                                        \
  }

const std::vector<std::pair<std::string, Field>>& fields() {
  static const std::vector<std::pair<std::string, Field>> f = {
      PACO_INT_FIELD(num_tasks),
      PACO_INT_FIELD(obs_dim),
      PACO_INT_FIELD(act_dim),
      PACO_INT_FIELD(hidden),
      PACO_INT_FIELD(hidden_layers),
      PACO_STRING_FIELD(layout),
      PACO_INT_FIELD(K),
      PACO_STRING_FIELD(w_init),
      PACO_BOOL_FIELD(learn_w),
      PACO_BOOL_FIELD(separate_w),
      PACO_BOOL_FIELD(polyak_w),
      PACO_BOOL_FIELD(identical_init),
      PACO_BOOL_FIELD(append_task_id),
      PACO_STRING_FIELD(precision),
      PACO_BOOL_FIELD(maskout),
      PACO_BOOL_FIELD(reset),
      PACO_DOUBLE_FIELD(loss_threshold),
      PACO_STRING_FIELD(reset_beta),
      PACO_BOOL_FIELD(reset_adam),
      PACO_BOOL_FIELD(stop_relaunch),
      PACO_INT_FIELD(batch_per_task),
      PACO_DOUBLE_FIELD(gamma),
      PACO_DOUBLE_FIELD(tau),
      PACO_DOUBLE_FIELD(actor_lr),
      PACO_DOUBLE_FIELD(critic_lr),
      PACO_DOUBLE_FIELD(w_lr),
      PACO_DOUBLE_FIELD(alpha_lr),
      PACO_BOOL_FIELD(adam_tf_eps),
      PACO_DOUBLE_FIELD(adam_eps),
      PACO_DOUBLE_FIELD(target_entropy),
      PACO_DOUBLE_FIELD(log_alpha_init),
      PACO_BOOL_FIELD(log_alpha_cap),
      PACO_BOOL_FIELD(log_alpha_floor),
      PACO_BOOL_FIELD(actor_sees_updated_critics),
      PACO_DOUBLE_FIELD(log_std_min),
      PACO_DOUBLE_FIELD(log_std_max),
      PACO_INT_FIELD(replay_capacity),
      PACO_INT_FIELD(seed),
  };
  return f;
}

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& p : presets()) n.push_back(p.name);
    return n;
  }();
  return names;
}

void apply_preset(const std::string& name, Config* cfg) {
  for (const auto& p : presets()) {
    if (name == p.name) {
      Config c;
      c.num_tasks = cfg->num_tasks;  // problem shape is kept (presets with K = T need T)
      c.obs_dim = cfg->obs_dim;
      c.act_dim = cfg->act_dim;
      p.apply(&c);
      *cfg = c;
      return;
    }
  }
  std::string all;
  for (const auto& n : preset_names()) all += (all.empty() ? "" : ", ") + n;
  util::fail("unknown preset '%s' (expected one of: %s)", name.c_str(), all.c_str());
}

std::string preset_description(const std::string& name) {
  for (const auto& p : presets())
    if (name == p.name) return p.description;
  util::fail("unknown preset '%s'", name.c_str());
}

const std::vector<std::string>& config_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& f : fields()) k.push_back(f.first);
    return k;
  }();
  return keys;
}

void set_value(Config* cfg, const std::string& key, const std::string& value) {
  for (const auto& f : fields()) {
    if (f.first == key) {
      f.second.set(cfg, key, value);
      return;
    }
  }
  util::fail("unknown learner config key '%s'", key.c_str());
}

std::vector<std::pair<std::string, std::string>> to_pairs(const Config& cfg) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& f : fields()) out.emplace_back(f.first, f.second.get(cfg));
  return out;
}

void validate(const Config& c) {
  auto need = [](bool ok, const char* what) {
    if (!ok) util::fail("config: %s", what);
  };
  need(c.num_tasks >= 1 && c.num_tasks <= 1000, "num_tasks must be in [1, 1000]");
  need(c.obs_dim >= 1 && c.act_dim >= 1, "obs_dim and act_dim must be >= 1");
  need(c.hidden >= 1 && c.hidden <= 16384, "hidden must be in [1, 16384]");
  need(c.hidden_layers >= 1 && c.hidden_layers <= 16, "hidden_layers must be in [1, 16]");
  need(c.K >= 1 && c.K <= 256, "K must be in [1, 256]");
  need(c.layout == "ac-shared" || c.layout == "actor-only" || c.layout == "output-only" ||
           c.layout == "shared" || c.layout == "multi-head" || c.layout == "single-task",
       "layout must be one of ac-shared, actor-only, output-only, shared, multi-head, "
       "single-task");
  need(c.layout != "shared" || c.K == 1, "layout=shared (MT-SAC) needs K=1");
  need((c.layout != "multi-head" && c.layout != "single-task") || c.K == c.num_tasks,
       "layout=multi-head/single-task needs K = num_tasks");
  need(c.w_init == "normal" || c.w_init == "onehot", "w_init must be normal or onehot");
  need(c.w_init != "onehot" || c.K == c.num_tasks, "w_init=onehot needs K = num_tasks");
  need(c.precision == "fp32" || c.precision == "bf16", "precision must be fp32 or bf16");
  need(c.precision != "bf16" || nn::bf16_native(),
       "precision=bf16 needs a CPU (and a build) with AVX-512 BF16; this one has none");
  need(c.reset_beta == "dirichlet" || c.reset_beta == "uniform-normalised",
       "reset_beta must be dirichlet or uniform-normalised");
  need(!c.reset || c.maskout, "reset=true needs maskout=true (reset acts on masked tasks)");
  need(c.loss_threshold > 0, "loss_threshold must be > 0");
  need(c.batch_per_task >= 1 && c.batch_per_task <= 1 << 20, "batch_per_task must be >= 1");
  need(c.gamma >= 0 && c.gamma <= 1, "gamma must be in [0, 1]");
  need(c.tau > 0 && c.tau <= 1, "tau must be in (0, 1]");
  need(c.actor_lr > 0 && c.critic_lr > 0 && c.w_lr > 0 && c.alpha_lr > 0,
       "learning rates must be > 0");
  need(c.adam_eps > 0, "adam_eps must be > 0");
  need(c.log_std_min < c.log_std_max, "log_std_min must be < log_std_max");
  need(c.replay_capacity >= c.num_tasks, "replay_capacity must be >= num_tasks");
}

}  // namespace paco
