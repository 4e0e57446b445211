// ./paco_mt10 replay-states (internal; run/peers/crosscheck_metaworld.sh calls it): our task code
// set to every state Meta-World 3 recorded (run/peers/metaworld_record.py: qpos, qvel, mocap pose
// and what the reset stored), on the same scene files, computes observation, reward and success,
// and reports per task the largest differences from Meta-World's own values. Any of the fifty
// MT50 tasks (episode_layouts() says which stored quantities each task's EpisodeState holds).
//
// Meta-World 3 observes after an mj_forward, clips the observation to its bounds and measures the
// gripper openness between the claw bodies (spec §6.1). We compare two observations: ours as the
// V2 formulas give it, and ours with those three documented v3 changes applied; the reward is
// computed by our task code from each. Differences that the documented changes explain are listed
// as exceptions with their cause; max_obs_diff / max_reward_diff are those left after them. The
// first observation is read by v3 without an mj_forward after its reset (V2's quirk of spec 1.5,
// not listed in 6.1): ours is compared with the recorder's observation of the same state after an
// mj_forward, and the stale difference is listed.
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
#include "env/reward_utils.h"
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
  // None in Meta-World until its first step (absent from the reset's record): ours keeps its own
  // "not yet" value and, like v3, sets it at the first evaluation
  bool set_at_first_step = false;
};
const std::map<std::string, std::vector<StateField>>& episode_layouts() {
  static const std::vector<StateField> kObj = {{"obj_init_pos", 3}};
  static const std::vector<StateField> kButton = {{"obj_init_pos", 3}, {"_obj_to_target_init", 1}};
  static const std::map<std::string, std::vector<StateField>> m = {
      // MT10
      {"reach", {}},
      {"push", kObj},
      {"pick-place", kObj},
      {"door-open", kObj},
      {"drawer-open", kObj},
      {"drawer-close", kObj},
      {"button-press-topdown", kButton},
      {"peg-insert-side", {{"obj_init_pos", 3}, {"peg_head_pos_init", 3}}},
      {"window-open", {{"obj_init_pos", 3}, {"window_handle_pos_init", 3}}},
      {"window-close", {{"window_handle_pos_init", 3}}},
      // the forty further MT50 tasks
      {"assembly", kObj},
      {"basketball", kObj},
      {"bin-picking", {{"obj_init_pos", 3}, {"_target_to_obj_init", 1, true}}},
      {"box-close", kObj},
      {"button-press-topdown-wall", kButton},
      {"button-press", kButton},
      {"button-press-wall", kButton},
      {"coffee-button", kObj},
      {"coffee-pull", kObj},
      {"coffee-push", kObj},
      {"dial-turn", {{"dial_push_position", 3}}},
      {"disassemble", kObj},
      {"door-close", kObj},
      {"door-lock", kObj},
      {"door-unlock", kObj},
      {"hand-insert", kObj},
      {"faucet-open", kObj},
      {"faucet-close", kObj},
      {"hammer", kObj},
      {"handle-press-side", {{"_handle_init_pos", 3}}},
      {"handle-press", {{"_handle_init_pos", 3}}},
      {"handle-pull-side", kObj},
      {"handle-pull", kObj},
      {"lever-pull", {{"_lever_pos_init", 3}}},
      {"pick-place-wall", kObj},
      {"pick-out-of-hole", kObj},
      {"push-back", kObj},
      {"plate-slide", kObj},
      {"plate-slide-side", kObj},
      {"plate-slide-back", kObj},
      {"plate-slide-back-side", kObj},
      {"peg-unplug-side", kObj},
      {"soccer", kObj},
      {"stick-push", {{"stick_init_pos", 3}, {"obj_init_pos", 3}}},
      {"stick-pull", {{"stick_init_pos", 3}, {"obj_init_pos", 3}}},
      {"push-wall", kObj},
      {"reach-wall", {}},
      {"shelf-place", kObj},
      {"sweep-into", kObj},
      {"sweep", kObj},
  };
  return m;
}

// every MT50 task has a layout covering its EpisodeState exactly (--check-layouts); the number
// of tasks checked
int check_layouts() {
  for (int i = 0; i < env::kMT50Count; ++i) {
    const std::string name = env::mt50_name(i);
    const auto it = episode_layouts().find(name);
    if (it == episode_layouts().end())
      util::fail("replay-states: no episode layout for task %s", name.c_str());
    int n = 0;
    for (const StateField& f : it->second) n += f.n;
    const int want = env::make_task(name)->episode_state().n;
    if (n != want)
      util::fail("replay-states: the episode layout of %s covers %d of %d numbers", name.c_str(), n,
                 want);
  }
  if ((int)episode_layouts().size() != env::kMT50Count)
    util::fail("replay-states: %zu episode layouts for %d tasks", episode_layouts().size(),
               env::kMT50Count);
  return env::kMT50Count;
}

// per-task tallies
struct TaskReport {
  int steps = 0, episodes = 0;
  double max_reward_diff = 0, max_reward_diff_v2obs = 0;  // after / before the v3 obs changes
  double max_obs_diff = 0, max_obs_diff_v2 = 0;
  int worst_obs_slot = -1, worst_obs_step = -1, worst_reward_step = -1;
  std::string worst_reset_field;  // which stored quantity differs most
  int success_mismatches = 0;
  double max_reset_state_diff = 0;            // our reset's stored quantities vs Meta-World's
  std::map<std::string, double> reset_diffs;  // the same per stored quantity (and moved body)
  // documented exceptions: steps and largest difference per cause
  int clip_steps = 0, openness_steps = 0, reward_obs_steps = 0, button_threshold_steps = 0;
  double clip_max = 0, openness_max = 0, reward_obs_max = 0;
  int stale_reset_steps = 0;
  double stale_reset_max = 0;
  // v3's own reward formula where it differs from V2's (v3_reward): steps ours differs on, by how
  // much, and the largest difference left with v3's formula on our terms
  int v3_success_steps = 0;  // success mismatches v3's own test (v3_success) explains
  std::string v3_success_cause;
  int v3_formula_steps = 0;
  double v3_formula_max = 0, v3_formula_resid = 0;
  std::string v3_formula_cause;
  // the quaternion of a mesh geom's frame (mesh_frame_tasks): steps it differs on, by how much,
  // the constant rotation that maps ours to v3's and the largest difference left after it
  int mesh_frame_steps = 0;
  double mesh_frame_max = 0, mesh_frame_resid = 0, mesh_frame_angle_deg = 0;
};

// success thresholds v3 changed: (task, V2's, v3's) on obj_to_target
struct ThresholdChange {
  const char* task;
  double v2, v3;
  const char* where;
};
const ThresholdChange kThresholdChanges[] = {
    {"button-press-topdown", 0.02, 0.024, "spec 6.1"},
    {"button-press-topdown-wall", 0.02, 0.024,
     "the same change as button-press-topdown's of spec 6.1; V2's 0.02: MT50 spec P1.5"},
};

// v3's reward where its formula differs from V2's, from our task's terms (info) and the v3
// observation; false for a task whose formula v3 kept. `cause` names the difference.
bool v3_reward(const std::string& task, const env::Sim& sim, const env::EpisodeState& es,
               const double act[4], const double obs[39], const env::StepInfo& info, double* r3,
               const char** cause) {
  const double* p = obs + 4;
  double tcp[3];
  sim.tcp_center(tcp);
  if (task == "button-press-topdown-wall") {
    // the closing term max(obs[3], 0), as button-press's, where V2 has 1 - obs[3]
    *cause = "v3's closing term is max(obs[3], 0) where V2's is 1 - obs[3] (MT50 spec P1.5)";
    *r3 = 5 * env::hamacher(std::max(obs[3], 0.0), info.grasp_reward);
    if (env::dist3(p, tcp) <= 0.03) *r3 += 5 * info.in_place_reward;
    return true;
  }
  if (task == "stick-pull") {
    // the base caging with obj_init_pos (the thermos frame) where V2's stick-pull has its own,
    // with stick_init_pos (MT50 spec P4.0.2, P4.5); the rest of the reward is the same
    *cause =
        "v3's stick-pull cages with the base reward's obj_init_pos where V2's cages with "
        "stick_init_pos (MT50 spec P4.0.2, P4.5)";
    const double* s0 = es.data;      // stick_init_pos
    const double* o0 = es.data + 3;  // obj_init_pos
    const bool grasped = env::dist3(p, tcp) < 0.02 && obs[3] > 0 && p[2] - 0.01 > s0[2];
    *r3 = info.reward;  // grasped: the caging term is 1 in both
    if (!grasped) {
      const env::CagingParams cp{0.014, 0.05, 0.01, 0.01, true, false};
      *r3 = env::hamacher(env::gripper_caging(sim, act, p, o0, cp), info.in_place_reward);
    }
    return true;
  }
  return false;
}

// v3's success where its test differs from V2's, from our task's (info) and the simulation;
// false for a task whose test v3 kept
bool v3_success(const std::string& task, const env::Sim& sim, const env::StepInfo& info, bool* s3,
                const char** cause) {
  if (task == "stick-push") {
    // V2's grasp test names touching_object without calling it (always true, MT50 spec
    // P4.0.3); v3 calls touching_main_object on the stick geom its scene names objGeom
    const int stick = mj_name2id(sim.m, mjOBJ_GEOM, "objGeom");
    if (stick < 0) return false;
    *cause =
        "v3's grasp test (part of stick-push's success) really checks that both pads touch "
        "the stick, on the geom its scene names objGeom; V2's names touching_object without "
        "calling it, so that part is always true (MT50 spec P4.0.3)";
    *s3 = info.success && env::touching_both_pads(sim, stick);
    return true;
  }
  return false;
}

// tasks whose obs[7:11] is the frame of a mesh geom: MuJoCo 2.2.2 (ours) and 3.3.0 (the
// recorder's) compile a mesh's principal-axis frame differently (MT50 spec P1.11)
bool mesh_frame_task(const std::string& task) {
  return task == "coffee-pull" || task == "coffee-push";
}

// quaternion product a * b, both (x, y, z, w)
void quat_mul_xyzw(const double* a, const double* b, double* out) {
  const double ax = a[0], ay = a[1], az = a[2], aw = a[3];
  const double bx = b[0], by = b[1], bz = b[2], bw = b[3];
  out[0] = aw * bx + ax * bw + ay * bz - az * by;
  out[1] = aw * by - ax * bz + ay * bw + az * bx;
  out[2] = aw * bz + ax * by - ay * bx + az * bw;
  out[3] = aw * bw - ax * bx - ay * by - az * bz;
}

// the largest component difference of two quaternions, up to their sign (q and -q are one
// rotation)
double quat_diff(const double* a, const double* b) {
  double plus = 0, minus = 0;
  for (int i = 0; i < 4; ++i)
    plus = std::max(plus, std::fabs(a[i] - b[i])), minus = std::max(minus, std::fabs(a[i] + b[i]));
  return std::min(plus, minus);
}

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

// why our reset's stored quantity `field` of task `mw_name` (a v3 name) differs from v3's
const char* reset_cause(const std::string& mw_name, const std::string& field) {
  struct Cause {
    const char* task;  // v3 name; nullptr: any task
    const char* field;
    const char* cause;
  };
  static const Cause kCauses[] = {
      {"door-lock-v3", "init_tcp",
       "v3 runs reset_model twice (spec 6.1), so its second hand hold runs with this episode's "
       "door in place, whose lock can push the hand; ours holds without it on purpose "
       "(task_door_lock.cpp; V2 holds with the previous episode's door, MT50 spec P2.4)"},
      {"door-unlock-v3", "init_tcp",
       "as door-lock's: v3's second hand hold runs with this episode's door in place (spec 6.1); "
       "ours holds without it on purpose (task_door_lock.cpp)"},
      {"dial-turn-v3", "dial_push_position",
       "V2 reads it from the previous layout's dial (MT50 spec P2.1), which ours keeps; v3's "
       "second reset_model reads the current layout (spec 6.1: running reset_model twice removes "
       "most stale-position effects)"},
      {"button-press-topdown-wall-v3", "_target_pos",
       "V2 reads the hole site before the box has moved (the stale target of MT50 spec P1.5), "
       "which ours keeps; v3 calls mj_forward first"},
      {nullptr, "init_tcp", "v3 runs reset_model, its 50-step hand hold included, twice, spec 6.1"},
      {"push-v3", "obj_init_pos",
       "the puck's resting height after the hand hold: v3 reads it after its second hold "
       "(reset_model twice, spec 6.1), on MuJoCo 3.3.0"},
      {"push-v3", "_target_pos", "its z is the puck's resting height, as obj_init_pos's"},
      {"push-wall-v3", "obj_init_pos",
       "the puck's resting height after the hand hold: v3 reads it after its second hold "
       "(reset_model twice, spec 6.1), on MuJoCo 3.3.0"},
      {"push-wall-v3", "_target_pos", "its z is the puck's resting height, as obj_init_pos's"},
  };
  for (const Cause& c : kCauses)
    if ((!c.task || mw_name == c.task) && field == c.field) return c.cause;
  return "NOT explained by spec 6.1";
}

// replay one recorded episode on `env`, adding to `rep`
void replay_episode(const json& rec, env::SawyerEnv& env, const std::string& where, double obs_tol,
                    double reward_tol, TaskReport* rep) {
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
    rep->reset_diffs[attr] = std::max(rep->reset_diffs[attr], d);
    std::copy(v.begin(), v.end(), ours);
  };
  take("_target_pos", task.target_mut(), 3);
  take("init_tcp", sim.init_tcp, 3);
  env::EpisodeState es = task.episode_state();
  int at = 0;
  const auto layout = episode_layouts().find(spec.name);
  if (layout == episode_layouts().end())
    util::fail("replay-states: %s: no episode layout for task %s", where.c_str(), spec.name);
  for (const StateField& f : layout->second) {
    if (at + f.n > es.n)
      util::fail("replay-states: %s: episode layout of %s", where.c_str(), spec.name);
    // a quantity Meta-World sets at its first step is absent here: ours keeps its own
    if (!(f.set_at_first_step && !st.contains(f.attr))) take(f.attr, es.data + at, f.n);
    at += f.n;
  }
  if (at != es.n)
    util::fail("replay-states: the episode layout of %s covers %d of %d numbers", spec.name, at,
               es.n);
  // bodies the reset moved in the model
  for (auto it = rec.at("body_pos").begin(); it != rec.at("body_pos").end(); ++it) {
    int b = mj_name2id(m, mjOBJ_BODY, it.key().c_str());
    if (b < 0)
      util::fail("replay-states: %s: no body '%s' in %s", where.c_str(), it.key().c_str(),
                 sim.scene.c_str());
    std::vector<double> p = it.value().get<std::vector<double>>();
    if (p.size() != 3)
      util::fail("replay-states: %s: body_pos of '%s'", where.c_str(), it.key().c_str());
    const double d = max_abs_diff(sim.m->body_pos + 3 * b, p.data(), 3);
    const std::string field = "body_pos " + it.key();
    if (d > rep->max_reset_state_diff)
      rep->max_reset_state_diff = d, rep->worst_reset_field = field;
    rep->reset_diffs[field] = std::max(rep->reset_diffs[field], d);
    std::copy(p.begin(), p.end(), sim.m->body_pos + 3 * b);
  }

  const int right_claw = sim.body("rightclaw"), left_claw = sim.body("leftclaw");
  double prev_v3[18];  // (18,) the previous frame as Meta-World 3 builds it (claw openness)
  const bool mesh_frame = mesh_frame_task(spec.name);
  double frame_turn[4] = {0, 0, 0, 1};  // (x, y, z, w) ours -> v3's mesh frame, this episode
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
    // the fingers' controls of the step's action (contact forces, the touching tests, depend on
    // them); none at the reset
    if (k > 0 && m->nu >= 2) {
      const std::vector<double> a = numbers(s, "action", 4, at_step);
      sim.d->ctrl[0] = a[3], sim.d->ctrl[1] = -a[3];
    }
    sim.forward();
    std::vector<double> mw = numbers(s, "obs", 39, at_step);
    // the reference: Meta-World's observation; at the reset, where the recorder gives it, the one
    // an mj_forward after v3's reset shows (v3 observes its reset without one: the kinematics of
    // before the reset's last moves of bodies and joints, V2's stale-position quirk of spec 1.5,
    // while v3 calls mj_forward after steps only, spec 6.1). Ours is observed after an
    // mj_forward, so it is compared with that, and the stale difference is listed. The next step
    // stacks v3's own (stale) frame.
    std::vector<double> ref = mw;
    if (k == 0 && s.contains("obs_forward")) {
      ref = numbers(s, "obs_forward", 39, at_step);
      const double stale = max_abs_diff(ref.data(), mw.data(), 39);
      if (stale > obs_tol)
        ++rep->stale_reset_steps, rep->stale_reset_max = std::max(rep->stale_reset_max, stale);
    }

    // ours (V2 formulas): at the reset the previous half is the current frame
    env.observe(obs);
    if (k == 0)
      for (int i = 0; i < 18; ++i) obs[18 + i] = obs[i];
    // ours with the v3 changes: claw openness, then every slot clipped to the observation bounds
    double v3[39], unclipped[39];
    std::copy(obs, obs + 39, unclipped);
    unclipped[3] = claw_openness(sim, right_claw, left_claw);
    // a mesh geom's frame: ours turned by the constant rotation its first frame shows
    if (mesh_frame) {
      if (k == 0) {
        const double conj[4] = {-unclipped[7], -unclipped[8], -unclipped[9], unclipped[10]};
        quat_mul_xyzw(conj, ref.data() + 7, frame_turn);
        rep->mesh_frame_angle_deg =
            std::max(rep->mesh_frame_angle_deg,
                     2 * std::acos(std::min(1.0, std::fabs(frame_turn[3]))) * 180 / M_PI);
      }
      double turned[4];
      quat_mul_xyzw(unclipped + 7, frame_turn, turned);
      const double raw = quat_diff(unclipped + 7, ref.data() + 7);
      if (raw > obs_tol)
        ++rep->mesh_frame_steps, rep->mesh_frame_max = std::max(rep->mesh_frame_max, raw);
      rep->mesh_frame_resid = std::max(rep->mesh_frame_resid, quat_diff(turned, ref.data() + 7));
      // v3's sign where the two agree up to it
      const bool flip = quat_diff(turned, ref.data() + 7) < max_abs_diff(turned, ref.data() + 7, 4);
      for (int i = 0; i < 4; ++i) unclipped[7 + i] = flip ? -turned[i] : turned[i];
    }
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

    if (k == 0) std::copy(mw.begin(), mw.begin() + 18, prev_v3);
    int slot = -1;
    const double d_v2 = max_abs_diff(obs, ref.data(), 39);
    const double d_v3 = max_abs_diff(v3, ref.data(), 39, &slot);
    rep->max_obs_diff_v2 = std::max(rep->max_obs_diff_v2, d_v2);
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

    // reward and success from our task code, on each observation (v3's first: a task that
    // records a quantity at its first evaluation, bin-picking's margin, records it from that)
    std::vector<double> act = numbers(s, "action", 4, at_step);
    const env::StepInfo info = task.evaluate(sim, act.data(), v3);
    const env::StepInfo info_v2 = task.evaluate(sim, act.data(), obs);
    const double mw_reward = s.at("reward").get<double>();
    // ours (V2's formula on the v3 observation), and where v3's formula differs from V2's the
    // difference left with v3's formula on our terms, which is then the one compared
    const double r_ours = std::fabs(info.reward - mw_reward);
    double r_v3 = r_ours, r3 = 0;
    const char* cause = nullptr;
    if (v3_reward(spec.name, sim, es, act.data(), v3, info, &r3, &cause)) {
      r_v3 = std::fabs(r3 - mw_reward);
      rep->v3_formula_resid = std::max(rep->v3_formula_resid, r_v3);
      rep->v3_formula_cause = cause;
      if (r_ours > reward_tol)
        ++rep->v3_formula_steps, rep->v3_formula_max = std::max(rep->v3_formula_max, r_ours);
    }
    const double r_v2 = std::fabs(info_v2.reward - mw_reward);
    rep->max_reward_diff_v2obs = std::max(rep->max_reward_diff_v2obs, r_v2);
    if (r_v2 > reward_tol && r_ours <= reward_tol)
      ++rep->reward_obs_steps, rep->reward_obs_max = std::max(rep->reward_obs_max, r_v2);
    if (r_v3 > rep->max_reward_diff) rep->max_reward_diff = r_v3, rep->worst_reward_step = (int)k;
    const bool mw_success = s.at("success").get<bool>();
    if (info.success != mw_success) {
      // a success threshold v3 changed, with the obj_to_target between the two
      const double o2t = s.at("obj_to_target").get<double>();
      bool explained = false;
      for (const ThresholdChange& c : kThresholdChanges)
        explained = explained || (std::string(spec.name) == c.task && mw_success == (o2t <= c.v3) &&
                                  info.success == (o2t <= c.v2));
      bool s3 = false;
      const char* why = nullptr;
      if (explained) {
        ++rep->button_threshold_steps;
      } else if (v3_success(spec.name, sim, info, &s3, &why) && s3 == mw_success) {
        ++rep->v3_success_steps;
        rep->v3_success_cause = why;
      } else {
        ++rep->success_mismatches;
      }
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
      "reward-tol", "reward target", cxxopts::value<double>()->default_value("1e-4"))(
      "check-layouts", "only check that every MT50 task's episode layout fits its task code")(
      "h,help", "this help");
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
  if (a.count("check-layouts")) {
    std::printf("replay-states: the episode layouts of all %d tasks fit\n", check_layouts());
    return 0;
  }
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
  std::printf("%-24s %6s %10s %5s %8s %10s %5s %5s %10s\n", "task", "steps", "reward_diff", "@step",
              "succ_mis", "obs_diff", "slot", "@step", "reset_diff");
  for (const std::string& name : order) {
    const TaskReport& r = reports[name];
    json ex = json::array();
    char buf[400];
    if (r.clip_steps) {
      std::snprintf(buf, sizeof buf,
                    "obs: %d steps differ by up to %.3g because v3 clips the observation to its "
                    "bounds (spec 6.1)",
                    r.clip_steps, r.clip_max);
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
                    "obs: v3's first observation of %d episodes differs by up to %.3g from the "
                    "same state after an mj_forward (with which ours agrees): v3 observes it "
                    "without one after its reset moved bodies or joints (V2's stale-position "
                    "quirk, spec 1.5; v3 calls mj_forward after steps only, spec 6.1)",
                    r.stale_reset_steps, r.stale_reset_max);
      ex.push_back(buf);
    }
    for (const auto& [field, diff] : r.reset_diffs) {
      if (diff <= obs_tol) continue;
      std::snprintf(buf, sizeof buf,
                    "reset: our reset's %s differs from v3's by up to %.3g (%s); the replay uses "
                    "v3's stored values",
                    field.c_str(), diff, reset_cause(name, field));
      ex.push_back(buf);
    }
    for (const ThresholdChange& c : kThresholdChanges)
      if (r.button_threshold_steps && name == std::string(c.task) + "-v3") {
        std::snprintf(buf, sizeof buf,
                      "success: %d steps succeed in v3 only, with obj_to_target in (%g, %g]: "
                      "v3's threshold is %g, V2's %g (%s)",
                      r.button_threshold_steps, c.v2, c.v3, c.v3, c.v2, c.where);
        ex.push_back(buf);
      }
    if (r.v3_success_steps) {
      std::snprintf(buf, sizeof buf,
                    "success: %d steps differ: %s; with v3's test our success agrees on every "
                    "step",
                    r.v3_success_steps, r.v3_success_cause.c_str());
      ex.push_back(buf);
    }
    if (r.v3_formula_steps) {
      std::snprintf(buf, sizeof buf,
                    "reward: %d steps differ by up to %.3g: %s; with v3's formula on our terms "
                    "the largest difference left is %.3g",
                    r.v3_formula_steps, r.v3_formula_max, r.v3_formula_cause.c_str(),
                    r.v3_formula_resid);
      ex.push_back(buf);
    }
    if (r.mesh_frame_steps) {
      std::snprintf(buf, sizeof buf,
                    "obs[7:11]: %d steps differ by up to %.3g: the quaternion of the mug's mesh "
                    "geom frame, which MuJoCo 2.2.2 (ours) and 3.3.0 (the recorder's) compile "
                    "differently (MT50 spec P1.11: the mesh's principal-axis frame); ours turned "
                    "by the constant %.1f deg its first frame shows is within %.3g of v3's on "
                    "every step (up to the quaternion's sign)",
                    r.mesh_frame_steps, r.mesh_frame_max, r.mesh_frame_angle_deg,
                    r.mesh_frame_resid);
      ex.push_back(buf);
    }
    const bool ok =
        r.max_reward_diff <= reward_tol && r.success_mismatches == 0 && r.max_obs_diff <= obs_tol;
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
                          {"reset_state_diffs", r.reset_diffs},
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
