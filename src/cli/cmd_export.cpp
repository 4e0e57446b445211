// export --ckpt FILE | --run DIR --out actor.safetensors: the actor of any preset in the
// safetensors format (every task's composed weights, and Φ and w), with a JSON description of the
// layers, shapes, task names, observation layout and action squashing, so that a policy trained
// here runs from Python (run/load_actor.py, numpy only). --record F.csv also writes observations
// met by the deterministic policy and the actions this program takes on them (to check a loader).
#include <cstdio>
#include <string>
#include <vector>

#include <cxxopts.hpp>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "cli/commands.h"
#include "nn/mlp.h"
#include "paco/agent.h"
#include "run/safetensors.h"
#include "train/from_checkpoint.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

namespace {

const char* kind_name(nn::LayerKind k) {
  switch (k) {
    case nn::LayerKind::shared:
      return "shared";
    case nn::LayerKind::compositional:
      return "compositional";
    case nn::LayerKind::per_task:
      return "per_task";
  }
  return "?";
}

// the actor's tensors: per layer l, weight (T, in, out) and bias (T, out) as task t uses them,
// and the raw parameter sets phi (K_l, in, out), phib (K_l, out); w (T, K) when the actor uses it
std::vector<Tensor> actor_tensors(const paco::Agent& agent, nlohmann::json* layers) {
  const nn::Mlp& net = agent.actor();
  const int T = agent.num_tasks(), Kw = agent.w_cols();
  const std::vector<float> w_used = agent.w_in_use();  // (T, Kw) as the nets read it
  const float* w = w_used.data();
  std::vector<Tensor> out;
  for (int l = 0; l < net.num_layers(); ++l) {
    const nn::CompLinearShape& s = net.layer_shape(l);
    const nn::LayerKind kind = net.config().kinds[l];
    const size_t wsz = (size_t)s.in * s.out;
    const float* phi = net.layer_phi(l);    // (K, in, out)
    const float* phib = net.layer_phib(l);  // (K, out)
    Tensor W{util::fmt("actor.layer%d.weight", l), {T, s.in, s.out}, {}};
    Tensor b{util::fmt("actor.layer%d.bias", l), {T, s.out}, {}};
    W.data.assign((size_t)T * wsz, 0.f);
    b.data.assign((size_t)T * s.out, 0.f);
    for (int t = 0; t < T; ++t) {
      float* Wt = W.data.data() + (size_t)t * wsz;
      float* bt = b.data.data() + (size_t)t * s.out;
      // the weights of task t: the one shared set, set t, or sum_k w_tk phi_k
      for (int k = 0; k < s.K; ++k) {
        float coef = 0.f;
        if (kind == nn::LayerKind::shared)
          coef = 1.f;
        else if (kind == nn::LayerKind::per_task)
          coef = k == t ? 1.f : 0.f;
        else
          coef = w[(size_t)t * Kw + k];
        if (coef == 0.f) continue;
        for (size_t i = 0; i < wsz; ++i) Wt[i] += coef * phi[(size_t)k * wsz + i];
        for (int o = 0; o < s.out; ++o) bt[o] += coef * phib[(size_t)k * s.out + o];
      }
    }
    out.push_back(std::move(W));
    out.push_back(std::move(b));
    out.push_back({util::fmt("actor.layer%d.phi", l),
                   {s.K, s.in, s.out},
                   std::vector<float>(phi, phi + (size_t)s.K * wsz)});
    out.push_back({util::fmt("actor.layer%d.phib", l),
                   {s.K, s.out},
                   std::vector<float>(phib, phib + (size_t)s.K * s.out)});
    (*layers).push_back({{"index", l},
                         {"kind", kind_name(kind)},
                         {"in", s.in},
                         {"out", s.out},
                         {"K", s.K},
                         {"activation", l + 1 < net.num_layers() ? "relu" : "none"}});
  }
  if (Kw > 0) out.push_back({"w", {T, Kw}, std::vector<float>(w, w + (size_t)T * Kw)});
  return out;
}

// run the deterministic policy on the eval envs for `steps` vector steps; write every row's
// task, observation and action as CSV
void record(RestoredLearner& r, int steps, const std::string& path) {
  auto envs = r.setup->backend->make_envs(r.setup->train, "export-record", 0, {0, 1, 1});
  const int N = envs->size(), O = envs->obs_dim(), A = envs->act_dim();
  const std::vector<std::string> names = r.setup->backend->task_names();
  std::vector<float> act((size_t)N * A);
  std::string csv = "task";
  for (int i = 0; i < O; ++i) csv += util::fmt(",obs%d", i);
  for (int i = 0; i < A; ++i) csv += util::fmt(",act%d", i);
  csv += "\n";
  for (int s = 0; s < steps; ++s) {
    r.learner->act(envs->obs(), envs->task(), N, true, act.data());
    for (int i = 0; i < N; ++i) {
      csv += names[envs->task()[i]];
      for (int k = 0; k < O; ++k) csv += util::fmt(",%.9g", envs->obs()[(size_t)i * O + k]);
      for (int k = 0; k < A; ++k) csv += util::fmt(",%.9g", act[(size_t)i * A + k]);
      csv += "\n";
    }
    envs->step(act.data());
  }
  util::write_file_atomic(path, csv.data(), csv.size());
}

}  // namespace

int cmd_export(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 export",
                        "Write a checkpoint's actor as safetensors (composed weights per task, "
                        "parameter sets and w, with a JSON description in the metadata).");
  opts.add_options()("ckpt", "checkpoint file", cxxopts::value<std::string>())(
      "run", "run folder: its latest checkpoint", cxxopts::value<std::string>())(
      "out", "output file (.safetensors)", cxxopts::value<std::string>())(
      "record", "also write observations and this program's deterministic actions (CSV)",
      cxxopts::value<std::string>())("record-steps",
                                     "vector steps to record (each one row per task)",
                                     cxxopts::value<int>()->default_value("20"))(
      "threads", "OpenMP threads", cxxopts::value<int>()->default_value("1"))(
      "benchmark",
      "the benchmark the checkpoint must have been trained on (another is "
      "refused)",
      cxxopts::value<std::string>())("h,help", "show the flags");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("export: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("export: unexpected argument '%s'", a.unmatched()[0].c_str());
  if (a.count("run") == a.count("ckpt"))
    util::fail("export: give exactly one of --run DIR or --ckpt FILE");
  if (!a.count("out")) util::fail("export: --out FILE.safetensors is required");
  const std::string out = a["out"].as<std::string>();
  util::check_output_path(out, "export");
  if (a.count("record")) util::check_output_path(a["record"].as<std::string>(), "export --record");
  const int steps = a["record-steps"].as<int>();
  if (steps < 1 || steps > 100000)
    util::fail("export: --record-steps %d is not in [1, 100000]", steps);
  const std::string ckpt = a.count("run") ? latest_checkpoint_of_run(a["run"].as<std::string>())
                                          : a["ckpt"].as<std::string>();
  omp_set_num_threads(a["threads"].as<int>());
  RestoredLearner r =
      restore_learner(ckpt, a.count("benchmark") ? a["benchmark"].as<std::string>() : "");
  const paco::Agent* agent = r.learner->paco_agent();
  if (!agent)
    util::fail("export: %s holds no PaCo-SAC actor (backend %s)", ckpt.c_str(),
               r.setup->train.backend.c_str());
  const paco::Config& c = agent->config();
  // the description a loader needs, as one JSON string in the metadata
  nlohmann::json d;
  d["format"] = "paco-mt10 actor 1";
  d["checkpoint"] = ckpt;
  d["preset"] = r.setup->train.preset;
  d["env_steps"] = (int64_t)r.header.env_steps;
  d["benchmark"] = r.setup->train.benchmark;
  d["tasks"] = r.setup->backend->task_names();
  d["obs_dim"] = c.obs_dim;
  d["act_dim"] = c.act_dim;
  d["append_task_id"] = c.append_task_id;
  d["input"] = c.append_task_id ? "obs (obs_dim) then the task's one-hot id (T)" : "obs (obs_dim)";
  d["observation"] = {{"0:3", "hand position"},
                      {"3", "gripper openness"},
                      {"4:7", "first object position"},
                      {"7:11", "first object quaternion"},
                      {"11:14", "second object position"},
                      {"14:18", "second object quaternion"},
                      {"18:36", "slots 0:18 of the previous step"},
                      {"36:39", "goal position"}};
  d["forward"] =
      "x_{l+1} = act_l(x_l @ weight[task] + bias[task]), relu between layers, none on "
      "the last; weight[task] = sum_k w[task, k] phi[k] for compositional layers";
  d["head"] = {{"output", "2 * act_dim: mean in [0, act_dim), log_std in [act_dim, 2 act_dim)"},
               {"deterministic_action", "tanh(mean)"},
               {"log_std_clip", {c.log_std_min, c.log_std_max}}};
  nlohmann::json layers = nlohmann::json::array();
  const std::vector<Tensor> tensors = actor_tensors(*agent, &layers);
  d["layers"] = layers;
  write_safetensors(out, tensors, {{"paco", d.dump()}});
  std::printf("export: %s -> %s (%zu tensors, %d layers, %zu tasks)\n", ckpt.c_str(), out.c_str(),
              tensors.size(), (int)layers.size(), d["tasks"].size());
  if (a.count("record")) {
    record(r, steps, a["record"].as<std::string>());
    std::printf("export: %d recorded steps per task -> %s\n", steps,
                a["record"].as<std::string>().c_str());
  }
  return 0;
}

}  // namespace app
