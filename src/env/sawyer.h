// The shared Sawyer XYZ base env (spec §1, §3): one MuJoCo instance of a task scene, the gripper's
// ids looked up by Meta-World's names, the mocap/gripper control, the reset hold, tcp_center and
// the 39-d observation. Task code (task_*.cpp) reads and edits the instance through `Sim`.
#pragma once
#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace env {

class Task;
struct StepInfo;

//---- scene files ----

// our scene folder (<repo>/models); genuine scenes live under <assets>/sawyer_xyz/
std::string models_dir();
// path of a task's scene: ours (assets_dir empty) or genuine Meta-World (assets_dir given: V2's
// metaworld/envs/assets_v2 or Meta-World 3's metaworld/assets, whose reach/push/pick-place files
// end in _v3.xml instead of _v2.xml)
std::string scene_path(const Task& task, const std::string& assets_dir);
// load an MJCF file; a missing/malformed file throws util::Error (one line: file + MuJoCo's
// message)
mjModel* load_model(const std::string& path);

//---- the instance that task code reads ----

// ids of the gripper (Meta-World names), resolved once per model
struct GripperIds {
  int hand = -1;           // body `hand` (obs[0:3])
  int leftpad = -1;        // body `leftpad` (caging rewards use the pad body origins)
  int rightpad = -1;       // body `rightpad`
  int right_ee = -1;       // site `rightEndEffector`
  int left_ee = -1;        // site `leftEndEffector`
  int mocap_body = -1;     // body `mocap`
  int mocap = -1;          // its index in d->mocap_pos
  int r_close = -1;        // joint `r_close`
  int l_close = -1;        // joint `l_close`
  int leftpad_geom = -1;   // geom `leftpad_geom`
  int rightpad_geom = -1;  // geom `rightpad_geom`
  int weld = -1;           // the mocap-hand weld equality
};

// one simulated scene: the model is this instance's own copy (tasks edit body_pos), data is its
// state
struct Sim {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::string scene;  // the scene file (for error messages)
  GripperIds ids;
  double hand_init[3] = {0, 0.6, 0.2};  // the task's hand_init_pos
  double init_tcp[3] = {0, 0, 0};       // tcp_center recorded after the reset hold

  // name lookups: a missing name throws util::Error naming the scene file and the name
  int body(const char* name) const;
  int site(const char* name) const;
  int joint(const char* name) const;
  int geom(const char* name) const;

  // world positions (valid after mj_forward / mj_step)
  const double* body_pos(int id) const { return d->xpos + 3 * id; }
  const double* site_pos(int id) const { return d->site_xpos + 3 * id; }
  const double* geom_pos(int id) const { return d->geom_xpos + 3 * id; }
  const double* hand_pos() const { return body_pos(ids.hand); }
  // tcp_center: mean of the two fingertip sites (spec §3)
  void tcp_center(double out[3]) const;
  // gripper openness obs[3]: clip(|right_ee - left_ee| / 0.1, 0, 1)
  double openness() const;
  // a geom's orientation as a quaternion (x, y, z, w), scalar last (Meta-World's mat->quat)
  void geom_quat_xyzw(int geom_id, double out[4]) const;

  // qpos/qvel editing (call forward() afterwards, as Meta-World's set-state helpers do)
  // free joint: position <- pos (orientation kept), its 6 velocities <- 0
  void set_free_joint_pos(int joint_id, const double pos[3]);
  // hinge/slide joint: qpos <- q, qvel <- 0
  void set_joint_qpos(int joint_id, double q);
  double joint_qpos(int joint_id) const { return d->qpos[m->jnt_qposadr[joint_id]]; }
  void forward() { mj_forward(m, d); }

  // summed normal contact force between two geoms is > 0 (Meta-World's touching test)
  bool touching(int geom_a, int geom_b) const;
};

//---- the base env of one instance ----

// one task on one scene: step/reset and the observation (spec §1.3-§1.6)
class SawyerEnv {
 public:
  // the MT10 mocap workspace bounds (spec §1.4; each task's own are in its TaskSpec)
  static constexpr double kMocapLow[3] = {-0.5, 0.40, 0.05};
  static constexpr double kMocapHigh[3] = {0.5, 1.0, 0.5};
  static constexpr double kActionScale = 0.01;
  static constexpr int kFrameSkip = 5;
  static constexpr int kObsDim = 39;

  // takes ownership of `model` (this instance's copy) and binds the task to it
  SawyerEnv(std::unique_ptr<Task> task, mjModel* model, const std::string& scene);
  ~SawyerEnv();
  SawyerEnv(const SawyerEnv&) = delete;
  SawyerEnv& operator=(const SawyerEnv&) = delete;

  // reset with a task vector; writes the first observation (previous-frame half = current frame).
  // The 50-step hand hold starts from mj_resetData and its result does not depend on the task
  // vector, so by default it runs once and later resets copy the held mjData (bit-identical for
  // scenes whose hold touches no moved object; see set_cache_hold)
  void reset(const double* vec, double obs[39]);
  // false: run the full mj_resetData + 50-step hold at every reset
  void set_cache_hold(bool on) { cache_hold_ = on; }
  // one env step (5 mj_steps); writes the next observation and the task's reward/success
  void step(const double act[4], double obs[39], StepInfo* info);
  // the control half of step: mocap moved by the clipped action inside the workspace, the
  // gripper's two targets; no physics (bench env's raw bound runs this and the 5 mj_steps only)
  void apply_action(const double act[4]);

  // the 39-d observation of the current state (uses and does not update the previous frame)
  void observe(double obs[39]) const;

  Sim& sim() { return sim_; }
  const Sim& sim() const { return sim_; }
  Task& task() { return *task_; }
  const Task& task() const { return *task_; }
  // slots 0:18 of the last observation (the frame stack's "previous" half)
  double* prev_frame() { return prev_frame_; }
  int path_length() const { return path_length_; }
  void set_path_length(int n) { path_length_ = n; }
  // FNV-1a hash of the model as loaded (its MJB bytes): equal only for the same compiled scene
  uint64_t model_hash() const { return model_hash_; }

 private:
  // the constructor's checks and set-up on sim_.m (throws util::Error on a bad scene)
  void init(const std::string& scene);
  // free the data and the model (safe to call twice)
  void release();
  // set the weld data the way Meta-World's base does (spec §1.3): anchor 0, relpos 0, identity
  void reset_weld();
  // 50 x (mocap to hand_init, open gripper, 5 steps), then init_tcp
  void reset_hand();

  Sim sim_;
  std::unique_ptr<Task> task_;
  double prev_frame_[18];  // (18,) obs[0:18] of the previous step
  int path_length_ = 0;
  uint64_t model_hash_ = 0;
  bool cache_hold_ = true;
  mjData* hold_ = nullptr;          // the state right after the hand hold (when cached)
  double hold_tcp_[3] = {0, 0, 0};  // init_tcp of that state
};

}  // namespace env
