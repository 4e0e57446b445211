#include "env/sawyer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "env/mat_quat.h"
#include "env/task.h"
#include "util/error.h"
#include "util/rng.h"

namespace env {

//---- scene files ----

std::string models_dir() { return std::string(PACO_SOURCE_DIR) + "/models"; }

std::string scene_path(const Task& task, const std::string& assets_dir) {
  if (assets_dir.empty()) return models_dir() + "/" + task.spec().scene_file;
  std::string path = assets_dir + "/sawyer_xyz/" + task.spec().genuine_file;
  // Meta-World 3's packaged assets (<site-packages>/metaworld/assets) keep V2's folder layout but
  // renamed the reach, push and pick-place scenes from sawyer_*_v2.xml to sawyer_*_v3.xml
  const std::string v2 = "_v2.xml";
  if (path.size() > v2.size() && path.compare(path.size() - v2.size(), v2.size(), v2) == 0) {
    if (FILE* f = std::fopen(path.c_str(), "rb")) {
      std::fclose(f);
      return path;
    }
    std::string v3 = path.substr(0, path.size() - v2.size()) + "_v3.xml";
    if (FILE* f = std::fopen(v3.c_str(), "rb")) {
      std::fclose(f);
      return v3;
    }
  }
  return path;
}

mjModel* load_model(const std::string& path) {
  // check the file first: MuJoCo's message for a missing file is less direct
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) util::fail("model file %s: cannot open (missing or unreadable)", path.c_str());
  std::fclose(f);
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  if (!m) {
    // keep the message on one line
    for (char* c = err; *c; ++c)
      if (*c == '\n' || *c == '\r') *c = ' ';
    util::fail("model file %s: %s", path.c_str(), err[0] ? err : "MuJoCo could not load it");
  }
  return m;
}

//---- Sim ----

static int lookup(const mjModel* m, int type, const char* kind, const char* name,
                  const std::string& scene) {
  int id = mj_name2id(m, type, name);
  if (id < 0) util::fail("model file %s: no %s named '%s'", scene.c_str(), kind, name);
  return id;
}

int Sim::body(const char* name) const { return lookup(m, mjOBJ_BODY, "body", name, scene); }
int Sim::site(const char* name) const { return lookup(m, mjOBJ_SITE, "site", name, scene); }
int Sim::joint(const char* name) const { return lookup(m, mjOBJ_JOINT, "joint", name, scene); }
int Sim::geom(const char* name) const { return lookup(m, mjOBJ_GEOM, "geom", name, scene); }

void Sim::tcp_center(double out[3]) const {
  const double* r = site_pos(ids.right_ee);
  const double* l = site_pos(ids.left_ee);
  for (int k = 0; k < 3; ++k) out[k] = 0.5 * (r[k] + l[k]);
}

double Sim::openness() const {
  const double* r = site_pos(ids.right_ee);
  const double* l = site_pos(ids.left_ee);
  double dx = r[0] - l[0], dy = r[1] - l[1], dz = r[2] - l[2];
  double v = std::sqrt(dx * dx + dy * dy + dz * dz) / 0.1;
  return std::min(1.0, std::max(0.0, v));
}

void Sim::geom_quat_xyzw(int geom_id, double out[4]) const {
  // Meta-World's conversion (MT10 spec 1.6, MT50 spec P3.0.1, P4.0.1): the component picked by
  // the largest of (trace, m00, m11, m22) comes out positive, so w < 0 where a frame has turned
  // past it (a tipped-over puck, a lever turned far), not always w >= 0
  mat_to_quat_xyzw(d->geom_xmat + 9 * geom_id, out);
}

void Sim::set_free_joint_pos(int joint_id, const double pos[3]) {
  int qa = m->jnt_qposadr[joint_id], va = m->jnt_dofadr[joint_id];
  for (int k = 0; k < 3; ++k) d->qpos[qa + k] = pos[k];
  for (int k = 0; k < 6; ++k) d->qvel[va + k] = 0;
}

void Sim::set_joint_qpos(int joint_id, double q) {
  d->qpos[m->jnt_qposadr[joint_id]] = q;
  d->qvel[m->jnt_dofadr[joint_id]] = 0;
}

bool Sim::touching(int geom_a, int geom_b) const {
  double total = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if ((c.geom1 == geom_a && c.geom2 == geom_b) || (c.geom1 == geom_b && c.geom2 == geom_a)) {
      double f[6];
      mj_contactForce(m, d, i, f);
      total += f[0];
    }
  }
  return total > 0;
}

//---- SawyerEnv ----

SawyerEnv::SawyerEnv(std::unique_ptr<Task> task, mjModel* model, const std::string& scene)
    : task_(std::move(task)) {
  // the model is ours from here: a bad scene frees it (and the data) before the error goes on,
  // since a throwing constructor runs no destructor
  sim_.m = model;
  try {
    init(scene);
  } catch (...) {
    release();
    throw;
  }
}

void SawyerEnv::init(const std::string& scene) {
  mjModel* model = sim_.m;
  // hash the compiled scene before anything edits the model
  std::vector<uint8_t> mjb((size_t)mj_sizeModel(model));
  mj_saveModel(model, nullptr, mjb.data(), (int)mjb.size());
  model_hash_ = util::fnv1a64(mjb.data(), mjb.size());
  sim_.scene = scene;
  for (int k = 0; k < 3; ++k) sim_.hand_init[k] = task_->spec().hand_init[k];

  // gripper ids by Meta-World's names
  GripperIds& g = sim_.ids;
  g.hand = sim_.body("hand");
  g.leftpad = sim_.body("leftpad");
  g.rightpad = sim_.body("rightpad");
  g.right_ee = sim_.site("rightEndEffector");
  g.left_ee = sim_.site("leftEndEffector");
  g.mocap_body = sim_.body("mocap");
  g.mocap = model->body_mocapid[g.mocap_body];
  if (g.mocap < 0) util::fail("model file %s: body 'mocap' is not a mocap body", scene.c_str());
  g.r_close = sim_.joint("r_close");
  g.l_close = sim_.joint("l_close");
  g.leftpad_geom = sim_.geom("leftpad_geom");
  g.rightpad_geom = sim_.geom("rightpad_geom");
  if (model->nu < 2) util::fail("model file %s: needs the two finger actuators", scene.c_str());
  for (int e = 0; e < model->neq; ++e) {
    bool pair = (model->eq_obj1id[e] == g.mocap_body && model->eq_obj2id[e] == g.hand) ||
                (model->eq_obj1id[e] == g.hand && model->eq_obj2id[e] == g.mocap_body);
    if (model->eq_type[e] == mjEQ_WELD && pair) g.weld = e;
  }
  if (g.weld < 0) util::fail("model file %s: no weld between 'mocap' and 'hand'", scene.c_str());
  reset_weld();

  sim_.d = mj_makeData(model);
  task_->bind(sim_);
  std::memset(prev_frame_, 0, sizeof(prev_frame_));
}

SawyerEnv::~SawyerEnv() { release(); }

void SawyerEnv::release() {
  if (hold_) mj_deleteData(hold_);
  if (sim_.d) mj_deleteData(sim_.d);
  if (sim_.m) mj_deleteModel(sim_.m);
  hold_ = nullptr;
  sim_.d = nullptr;
  sim_.m = nullptr;
}

void SawyerEnv::reset_weld() {
  // MuJoCo 2.2.2 layout: anchor(3), relpos(3), relquat(4), torquescale(1)
  double* e = sim_.m->eq_data + mjNEQDATA * sim_.ids.weld;
  static const double kWeld[11] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int k = 0; k < 11; ++k) e[k] = kWeld[k];
}

void SawyerEnv::reset_hand() {
  mjData* d = sim_.d;
  double* mp = d->mocap_pos + 3 * sim_.ids.mocap;
  double* mq = d->mocap_quat + 4 * sim_.ids.mocap;
  // hold the mocap at hand_init with the gripper open for 50 env steps
  for (int i = 0; i < 50; ++i) {
    for (int k = 0; k < 3; ++k) mp[k] = sim_.hand_init[k];
    mq[0] = 1, mq[1] = 0, mq[2] = 1, mq[3] = 0;
    d->ctrl[0] = -1;
    d->ctrl[1] = 1;
    for (int s = 0; s < kFrameSkip; ++s) mj_step(sim_.m, d);
  }
  sim_.tcp_center(sim_.init_tcp);
}

void SawyerEnv::reset(const double* vec, double obs[39]) {
  path_length_ = 0;
  if (cache_hold_ && hold_) {
    // the held state of the first reset (the whole mjData, derived quantities included)
    mj_copyData(sim_.d, sim_.m, hold_);
    for (int k = 0; k < 3; ++k) sim_.init_tcp[k] = hold_tcp_[k];
  } else {
    mj_resetData(sim_.m, sim_.d);
    task_->before_hold(sim_);
    reset_hand();
    if (cache_hold_) {
      hold_ = mj_makeData(sim_.m);
      mj_copyData(hold_, sim_.m, sim_.d);
      for (int k = 0; k < 3; ++k) hold_tcp_[k] = sim_.init_tcp[k];
    }
  }
  task_->reset(sim_, vec);
  // the first observation: previous-frame half = current frame (as v3)
  observe(obs);
  for (int k = 0; k < 18; ++k) obs[18 + k] = obs[k];
  std::memcpy(prev_frame_, obs, sizeof(prev_frame_));
}

void SawyerEnv::apply_action(const double act[4]) {
  mjData* d = sim_.d;
  double* mp = d->mocap_pos + 3 * sim_.ids.mocap;
  double* mq = d->mocap_quat + 4 * sim_.ids.mocap;
  // move the mocap by the clipped action inside the task's workspace
  const double* lo = task_->spec().mocap_low;
  const double* hi = task_->spec().mocap_high;
  for (int k = 0; k < 3; ++k) {
    double a = std::min(1.0, std::max(-1.0, act[k]));
    mp[k] = std::min(hi[k], std::max(lo[k], mp[k] + a * kActionScale));
  }
  mq[0] = 1, mq[1] = 0, mq[2] = 1, mq[3] = 0;
  // gripper: r_close <- a3, l_close <- -a3 (the ctrlrange clamps)
  d->ctrl[0] = act[3];
  d->ctrl[1] = -act[3];
}

void SawyerEnv::step(const double act[4], double obs[39], StepInfo* info) {
  apply_action(act);
  for (int s = 0; s < kFrameSkip; ++s) mj_step(sim_.m, sim_.d);
  ++path_length_;

  // observation with the previous frame, then reward and success
  observe(obs);
  std::memcpy(prev_frame_, obs, sizeof(prev_frame_));
  *info = task_->evaluate(sim_, act, obs);
}

void SawyerEnv::observe(double obs[39]) const {
  const double* h = sim_.hand_pos();
  obs[0] = h[0], obs[1] = h[1], obs[2] = h[2];
  obs[3] = sim_.openness();
  task_->object_obs(sim_, obs + 4, obs + 7);
  task_->object2_obs(sim_, obs + 11, obs + 14);
  for (int k = 0; k < 18; ++k) obs[18 + k] = prev_frame_[k];
  const double* g = task_->target();
  obs[36] = g[0], obs[37] = g[1], obs[38] = g[2];
}

}  // namespace env
