// ./paco_mt10 replay-states (internal; run/peers/crosscheck_metaworld.sh calls it): our task code
// set to every state Meta-World 3 recorded (run/peers/metaworld_record.py: qpos, qvel, mocap pose
// and what the reset stored), on the same scene files, computes observation, reward and success,
// and reports per task the largest differences from Meta-World's own values.
//
// Meta-World 3 observes after an mj_forward, clips the observation to its bounds and measures the
// gripper openness between the claw bodies (spec §6.1). We compare two observations: ours as the
// V2 formulas give it, and ours with those three documented v3 changes applied; the reward is
// computed by our task code from each. Differences that the documented changes explain are listed
// as exceptions with their cause; max_obs_diff / max_reward_diff are those left after them. The
// first observation of the tasks whose reset moves a body is read by v3 without an mj_forward
// (V2's quirk of spec 1.5, not listed in 6.1): handled the same way and flagged as such.
#include <cxxopts.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "run/checkpoint.h"
#include "cli/commands.h"
#include "env/registry.h"
#include "env/sawyer.h"
#include "env/task.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

namespace {

using nlohmann::json;

// Meta-World 3's _HAND_SPACE (bounds of obs[0:3] and obs[18:21])
constexpr double kHandLow[3] = {-0.525, 0.348, -0.0525};
constexpr double kHandHigh[3] = {0.525, 1.025, 0.7};

// what each task's EpisodeState holds, in its layout: Meta-World attribute names and sizes
struct StateField {
  const char* attr;
  int n;
};
const std::map<std::string, std::vector<StateField>>& episode_layouts() {
  static const std::map<std::string, std::vector<StateField>> m = {
      {"reach", {}},
      {"push", {{"obj_init_pos", 3}}},
      {"pick-place", {{"obj_init_pos", 3}}},
      {"door-open", {{"obj_init_pos", 3}}},
      {"drawer-open", {{"obj_init_pos", 3}}},
      {"drawer-close", {{"obj_init_pos", 3}}},
      {"button-press-topdown", {{"obj_init_pos", 3}, {"_obj_to_target_init", 1}}},
      {"peg-insert-side", {{"obj_init_pos", 3}, {"peg_head_pos_init", 3}}},
      {"window-open", {{"obj_init_pos", 3}, {"window_handle_pos_init", 3}}},
      {"window-close", {{"window_handle_pos_init", 3}}},
  };
  return m;
}

// per-task tallies
struct TaskReport {
  int steps = 0, episodes = 0;
  double max_reward_diff = 0, max_reward_diff_v2obs = 0;  // after / before the v3 obs changes
  double max_obs_diff = 0, max_obs_diff_v2 = 0;
  int worst_obs_slot = -1, worst_obs_step = -1, worst_reward_step = -1;
  std::string worst_reset_field;  // which stored quantity differs most
  int success_mismatches = 0;
  double max_reset_state_diff = 0;  // our reset's stored quantities vs Meta-World's
  // documented exceptions: steps and largest difference per cause
  int clip_steps = 0, openness_steps = 0, reward_obs_steps = 0, button_threshold_steps = 0;
  double clip_max = 0, openness_max = 0, reward_obs_max = 0;
  int stale_reset_steps = 0;
  double stale_reset_max = 0;
};

std::vector<double> numbers(const json& j, const char* key, size_t n, const std::string& where) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != n)
    util::fail("replay-states: %s: '%s' is not an array of %zu numbers", where.c_str(), key, n);
  return j[key].get<std::vector<double>>();
}

double max_abs_diff(const double* a, const double* b, int n, int* where = nullptr) {
  double m = 0;
  for (int i = 0; i < n; ++i) {
    double d = std::fabs(a[i] - b[i]);
    if (d > m || std::isnan(d)) {
      m = std::isnan(d) ? INFINITY : d;
      if (where) *where = i;
    }
  }
  return m;
}

// openness between the claw body origins (Meta-World 3's formula), clipped to [0, 1]
double claw_openness(const env::Sim& sim, int right_claw, int left_claw) {
  const double* r = sim.body_pos(right_claw);
  const double* l = sim.body_pos(left_claw);
  double dx = r[0] - l[0], dy = r[1] - l[1], dz = r[2] - l[2];
  return std::min(1.0, std::max(0.0, std::sqrt(dx * dx + dy * dy + dz * dz) / 0.1));
}

// replay one recorded episode on `env`, adding to `rep`
void replay_episode(const json& rec, env::SawyerEnv& env, const std::string& where,
                    double obs_tol, double reward_tol, TaskReport* rep) {
  env::Sim& sim = env.sim();
  env::Task& task = env.task();
  const env::TaskSpec& spec = task.spec();
  const mjModel* m = sim.m;
  // reset with Meta-World's task vector: our task code makes its own model edits and records
  std::vector<double> vec = numbers(rec, "rand_vec", (size_t)spec.vec_dim, where);
  double obs[39];
  env.reset(vec.data(), obs);

  // what the reset stored: compare ours with Meta-World's, then take Meta-World's
  const json& st = rec.at("state");
  auto take = [&](const char* attr, double* ours, int n) {
    std::vector<double> v = numbers(st, attr, (size_t)n, where + " state");
    const double d = max_abs_diff(ours, v.data(), n);
    if (d > rep->max_reset_state_diff) rep->max_reset_state_diff = d, rep->worst_reset_field = attr;
    std::copy(v.begin(), v.end(), ours);
  };
  take("_target_pos", task.target_mut(), 3);
  take("init_tcp", sim.init_tcp, 3);
  env::EpisodeState es = task.episode_state();
  int at = 0;
  for (const StateField& f : episode_layouts().at(spec.name)) {
    if (at + f.n > es.n)
      util::fail("replay-states: %s: episode layout of %s", where.c_str(), spec.name);
    take(f.attr, es.data + at, f.n);
    at += f.n;
  }
  if (at != es.n)
    util::fail("replay-states: the episode layout of %s covers %d of %d numbers", spec.name, at,
               es.n);
  // bodies the reset moved in the model
  for (auto it = rec.at("body_pos").begin(); it != rec.at("body_pos").end(); ++it) {
    int b = mj_name2id(m, mjOBJ_BODY, it.key().c_str());
    if (b < 0) util::fail("replay-states: %s: no body '%s' in %s", where.c_str(), it.key().c_str(),
                          sim.scene.c_str());
    std::vector<double> p = it.value().get<std::vector<double>>();
    if (p.size() != 3)
      util::fail("replay-states: %s: body_pos of '%s'", where.c_str(), it.key().c_str());
    const double d = max_abs_diff(sim.m->body_pos + 3 * b, p.data(), 3);
    if (d > rep->max_reset_state_diff)
      rep->max_reset_state_diff = d, rep->worst_reset_field = "body_pos " + it.key();
    std::copy(p.begin(), p.end(), sim.m->body_pos + 3 * b);
  }

  const int right_claw = sim.body("rightclaw"), left_claw = sim.body("leftclaw");
  double prev_v3[18];  // (18,) the previous frame as Meta-World 3 builds it (claw openness)
  const json& steps = rec.at("steps");
  for (size_t k = 0; k < steps.size(); ++k) {
    const json& s = steps[k];
    const std::string at_step = where + " step " + std::to_string(k);
    // the recorded MuJoCo state, then the derived quantities
    std::vector<double> qpos = numbers(s, "qpos", (size_t)m->nq, at_step);
    std::vector<double> qvel = numbers(s, "qvel", (size_t)m->nv, at_step);
    std::vector<double> mpos = numbers(s, "mocap_pos", 3, at_step);
    std::vector<double> mquat = numbers(s, "mocap_quat", 4, at_step);
    std::copy(qpos.begin(), qpos.end(), sim.d->qpos);
    std::copy(qvel.begin(), qvel.end(), sim.d->qvel);
    std::copy(mpos.begin(), mpos.end(), sim.d->mocap_pos + 3 * sim.ids.mocap);
    std::copy(mquat.begin(), mquat.end(), sim.d->mocap_quat + 4 * sim.ids.mocap);
    sim.forward();
    std::vector<double> mw = numbers(s, "obs", 39, at_step);

    // ours (V2 formulas): at the reset the previous half is the current frame
    env.observe(obs);
    if (k == 0)
      for (int i = 0; i < 18; ++i) obs[18 + i] = obs[i];
    // ours with the v3 changes: claw openness, then every slot clipped to the observation bounds
    double v3[39], unclipped[39];
    std::copy(obs, obs + 39, unclipped);
    unclipped[3] = claw_openness(sim, right_claw, left_claw);
    if (k == 0) std::copy(unclipped, unclipped + 18, prev_v3);
    std::copy(prev_v3, prev_v3 + 18, unclipped + 18);
    std::copy(unclipped, unclipped + 18, prev_v3);
    std::copy(unclipped, unclipped + 39, v3);
    for (int half = 0; half < 2; ++half) {
      for (int i = 0; i < 3; ++i)
        v3[18 * half + i] = std::min(kHandHigh[i], std::max(kHandLow[i], v3[18 * half + i]));
      v3[18 * half + 3] = std::min(1.0, std::max(-1.0, v3[18 * half + 3]));
    }
    for (int i = 0; i < 3; ++i)
      v3[36 + i] = std::min(spec.goal_high[i], std::max(spec.goal_low[i], v3[36 + i]));
    std::copy(obs, obs + 18, env.prev_frame());

    int slot = -1;
    const double d_v2 = max_abs_diff(obs, mw.data(), 39);
    const double d_v3 = max_abs_diff(v3, mw.data(), 39, &slot);
    rep->max_obs_diff_v2 = std::max(rep->max_obs_diff_v2, d_v2);
    if (k == 0) {
      // Meta-World 3's first observation of the tasks whose reset moves a model body (and the
      // window's slide) with no mj_forward before observing reads the kinematics of before the
      // move (V2's stale-position quirk, spec 1.5, which v3 keeps for the first observation);
      // ours is observed after an mj_forward. Its frame is the state the next step stacks.
      std::copy(mw.begin(), mw.begin() + 18, prev_v3);
      static const char* const kStale[] = {"drawer-open", "window-open", "window-close",
                                           "button-press-topdown"};
      bool stale = false;
      for (const char* t : kStale) stale = stale || std::string(spec.name) == t;
      if (stale && d_v3 > obs_tol) {
        ++rep->stale_reset_steps, rep->stale_reset_max = std::max(rep->stale_reset_max, d_v3);
        ++rep->steps;
        continue;
      }
    }
    if (d_v3 > rep->max_obs_diff) {
      rep->max_obs_diff = d_v3;
      rep->worst_obs_slot = slot;
      rep->worst_obs_step = (int)k;
    }
    // which documented change explains a V2-formula difference
    if (d_v2 > obs_tol && d_v3 <= obs_tol) {
      // the openness of this frame (a previous frame's counts at its own step)
      const double d_open = std::fabs(obs[3] - unclipped[3]);
      const double d_clip = max_abs_diff(unclipped, v3, 39);
      if (d_open > obs_tol)
        ++rep->openness_steps, rep->openness_max = std::max(rep->openness_max, d_open);
      if (d_clip > obs_tol) ++rep->clip_steps, rep->clip_max = std::max(rep->clip_max, d_clip);
    }
    ++rep->steps;
    if (k == 0) continue;  // the reset has no reward

    // reward and success from our task code, on each observation
    std::vector<double> act = numbers(s, "action", 4, at_step);
    const env::StepInfo info_v2 = task.evaluate(sim, act.data(), obs);
    const env::StepInfo info = task.evaluate(sim, act.data(), v3);
    const double mw_reward = s.at("reward").get<double>();
    const double r_v3 = std::fabs(info.reward - mw_reward);
    const double r_v2 = std::fabs(info_v2.reward - mw_reward);
    rep->max_reward_diff_v2obs = std::max(rep->max_reward_diff_v2obs, r_v2);
    if (r_v2 > reward_tol && r_v3 <= reward_tol)
      ++rep->reward_obs_steps, rep->reward_obs_max = std::max(rep->reward_obs_max, r_v2);
    if (r_v3 > rep->max_reward_diff) rep->max_reward_diff = r_v3, rep->worst_reward_step = (int)k;
    const bool mw_success = s.at("success").get<bool>();
    if (info.success != mw_success) {
      // v3's button-press-topdown success threshold is 0.024 instead of V2's 0.02
      const double o2t = s.at("obj_to_target").get<double>();
      if (std::string(spec.name) == "button-press-topdown" && mw_success && o2t > 0.02 &&
          o2t <= 0.024)
        ++rep->button_threshold_steps;
      else
        ++rep->success_mismatches;
    }
  }
  ++rep->episodes;
}

}  // namespace

int cmd_replay_states(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 replay-states",
                        "our task code on states recorded from Meta-World 3 (internal: "
                        "run/peers/crosscheck_metaworld.sh)");
  opts.add_options()("states", "recorded episodes (JSON lines, run/peers/metaworld_record.py)",
                     cxxopts::value<std::string>())(
      "assets", "the scene folder the states were recorded on (Meta-World's assets)",
      cxxopts::value<std::string>())("json", "write the report here",
                                     cxxopts::value<std::string>())(
      "obs-tol", "observation target", cxxopts::value<double>()->default_value("1e-5"))(
      "reward-tol", "reward target", cxxopts::value<double>()->default_value("1e-4"))("h,help",
                                                                                    "this help");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("replay-states: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("replay-states: unexpected argument '%s'", a.unmatched()[0].c_str());
  if (!a.count("states") || !a.count("assets"))
    util::fail("replay-states: needs --states FILE and --assets DIR");
  if (a.count("json")) util::check_output_path(a["json"].as<std::string>(), "replay-states");
  const std::string states = a["states"].as<std::string>(), assets = a["assets"].as<std::string>();
  const double obs_tol = a["obs-tol"].as<double>(), reward_tol = a["reward-tol"].as<double>();
  std::ifstream in(states);
  if (!in) util::fail("replay-states: cannot open %s", states.c_str());

  // the header line, then one recorded episode per line
  std::string line;
  json header;
  if (!std::getline(in, line)) util::fail("replay-states: %s is empty", states.c_str());
  try {
    header = json::parse(line);
  } catch (const std::exception&) {
    util::fail("replay-states: %s line 1: not JSON", states.c_str());
  }
  std::map<std::string, TaskReport> reports;
  std::vector<std::string> order;
  std::map<std::string, std::unique_ptr<env::SawyerEnv>> envs;  // one per task
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const std::string where = states + " line " + std::to_string(lineno);
    json rec;
    try {
      rec = json::parse(line);
    } catch (const std::exception&) {
      util::fail("replay-states: %s: not JSON", where.c_str());
    }
    // Meta-World 3 names end in -v3; ours are the bare names
    std::string mw_name = rec.at("task").get<std::string>(), name = mw_name;
    if (name.size() > 3 && name.compare(name.size() - 3, 3, "-v3") == 0)
      name.resize(name.size() - 3);
    auto it = envs.find(name);
    if (it == envs.end()) {
      std::unique_ptr<env::Task> task = env::make_task(name);
      const std::string path = env::scene_path(*task, assets);
      it = envs.emplace(name, std::make_unique<env::SawyerEnv>(std::move(task),
                                                               env::load_model(path), path))
               .first;
      it->second->set_cache_hold(false);
      order.push_back(mw_name);
    }
    replay_episode(rec, *it->second, where, obs_tol, reward_tol, &reports[mw_name]);
  }

  // the report: per task the largest differences and the documented exceptions
  json out;
  out["metaworld"] = header.value("metaworld", "unknown");
  out["mujoco_recorded"] = header.value("mujoco", "unknown");
  out["mujoco_ours"] = mj_versionString();
  out["assets"] = assets;
  out["targets"] = {{"reward", reward_tol}, {"obs", obs_tol}, {"success", "identical"}};
  bool all_ok = true;
  std::printf("%-24s %6s %10s %5s %8s %10s %5s %5s %10s\n", "task", "steps", "reward_diff",
              "@step", "succ_mis", "obs_diff", "slot", "@step", "reset_diff");
  for (const std::string& name : order) {
    const TaskReport& r = reports[name];
    json ex = json::array();
    char buf[300];
    if (r.clip_steps) {
      std::snprintf(buf, sizeof buf,
                    "obs: %d steps differ by up to %.3g because v3 clips the observation to its "
                    "bounds (spec 6.1)", r.clip_steps, r.clip_max);
      ex.push_back(buf);
    }
    if (r.openness_steps) {
      std::snprintf(buf, sizeof buf,
                    "obs: %d steps differ by up to %.3g in the openness because v3 measures it "
                    "between the claw bodies, V2 between the fingertip sites (spec 6.1)",
                    r.openness_steps, r.openness_max);
      ex.push_back(buf);
    }
    if (r.reward_obs_steps) {
      std::snprintf(buf, sizeof buf,
                    "reward: %d steps differ by up to %.3g when computed from the V2 observation; "
                    "v3 computes it from its clipped, claw-openness observation (spec 6.1)",
                    r.reward_obs_steps, r.reward_obs_max);
      ex.push_back(buf);
    }
    if (r.stale_reset_steps) {
      std::snprintf(buf, sizeof buf,
                    "obs: the first observation of %d episodes differs by up to %.3g: v3 observes "
                    "it without an mj_forward after its reset moved the object (V2's "
                    "stale-position "
                    "quirk, spec 1.5; v3 calls mj_forward after steps only, spec 6.1); ours is "
                    "observed after one", r.stale_reset_steps, r.stale_reset_max);
      ex.push_back(buf);
    }
    if (r.max_reset_state_diff > obs_tol) {
      std::snprintf(buf, sizeof buf,
                    "reset: our reset's %s differs from v3's by up to %.3g (v3 runs reset_model, "
                    "its 50-step hand hold included, twice, spec 6.1); the replay uses v3's "
                    "stored values", r.worst_reset_field.c_str(), r.max_reset_state_diff);
      ex.push_back(buf);
    }
    if (r.button_threshold_steps) {
      std::snprintf(buf, sizeof buf,
                    "success: %d steps succeed in v3 only, with the button 0.02-0.024 m from the "
                    "target: v3's threshold is 0.024, V2's 0.02 (spec 6.1)",
                    r.button_threshold_steps);
      ex.push_back(buf);
    }
    const bool ok = r.max_reward_diff <= reward_tol && r.success_mismatches == 0 &&
                    r.max_obs_diff <= obs_tol;
    all_ok = all_ok && ok;
    out["tasks"][name] = {{"steps", r.steps},
                          {"episodes", r.episodes},
                          {"max_reward_diff", r.max_reward_diff},
                          {"success_mismatches", r.success_mismatches},
                          {"max_obs_diff", r.max_obs_diff},
                          {"worst_obs_slot", r.worst_obs_slot},
                          {"worst_obs_step", r.worst_obs_step},
                          {"worst_reward_step", r.worst_reward_step},
                          {"worst_reset_field", r.worst_reset_field},
                          {"max_obs_diff_v2_formulas", r.max_obs_diff_v2},
                          {"max_reward_diff_v2_obs", r.max_reward_diff_v2obs},
                          {"max_reset_state_diff", r.max_reset_state_diff},
                          {"within_targets", ok},
                          {"exceptions", ex}};
    std::printf("%-24s %6d %10.3g %5d %8d %10.3g %5d %5d %10.3g %s%s\n", name.c_str(), r.steps,
                r.max_reward_diff, r.worst_reward_step, r.success_mismatches, r.max_obs_diff,
                r.worst_obs_slot, r.worst_obs_step, r.max_reset_state_diff,
                r.worst_reset_field.c_str(), ok ? "" : "  (outside the targets)");
    for (const auto& e : ex) std::printf("    exception: %s\n", e.get<std::string>().c_str());
  }
  out["within_targets"] = all_ok;
  if (a.count("json")) {
    const std::string path = a["json"].as<std::string>(), text = out.dump(2) + "\n";
    util::write_file_atomic(path, text.data(), text.size());
    std::printf("# wrote %s\n", path.c_str());
  }
  return 0;
}

}  // namespace app
