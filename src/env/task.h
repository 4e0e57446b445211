// One Meta-World V2 task on top of the Sawyer base (spec §2): its variation ranges, reset, object
// observation, V2 reward and success, and its scripted expert (spec §5). One .cpp per task.
//
// How to add a task: write src/env/task_<name>.cpp with a Task subclass and a factory
// `std::unique_ptr<Task> make_<name>_task()` (declared in registry.h), author models/<scene>.xml
// with Meta-World's names, and add one line to the table in registry.cpp.
#pragma once
#include <memory>
#include <string>

#include "env/sawyer.h"

namespace env {

// immutable facts of a task (spec §1.4, §1.8, §2)
struct TaskSpec {
  const char* name;          // Meta-World name without "-v2" ("reach", "door-open", ...)
  const char* scene_file;    // our scene, relative to models/ ("reach.xml")
  const char* genuine_file;  // the genuine file, relative to <assets>/sawyer_xyz/
  double hand_init[3];       // hand_init_pos
  int vec_dim;               // task-vector size: 3 or 6
  float vec_low[6];          // _random_reset_space bounds (float32, as gym stores them)
  float vec_high[6];
  double reject_min_xy;  // redraw while |v[0:2] - v[3:5]| < this (0 = no rejection)
  double goal_low[3];    // goal_space (observation bounds of obs[36:39])
  double goal_high[3];
  // mocap (= hand) bounds, spec §1.4; some MT50 tasks lower z to -0.15 (MT50 spec P2.0.1)
  double mocap_low[3] = {-0.5, 0.40, 0.05};
  double mocap_high[3] = {0.5, 1.0, 0.5};
};

// what a step reports besides the observation (Meta-World's info keys, spec §1.7)
struct StepInfo {
  double reward = 0;     // in [0, 10]; also Meta-World's unscaled_reward
  bool success = false;  // per-step success
  double near_object = 0;
  double grasp_success = 0;
  double grasp_reward = 0;
  double in_place_reward = 0;
  double obj_to_target = 0;
};

// per-episode quantities of a task, as a flat array of doubles (for checkpoints)
struct EpisodeState {
  double* data;
  int n;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const TaskSpec& spec() const = 0;

  // look up the bodies/sites/joints/geoms this task reads (Meta-World's names) in a new model;
  // a missing name throws util::Error naming the scene file and the name (use sim.body(...) etc.)
  virtual void bind(const Sim& sim) = 0;
  // runs after mj_resetData, before the base's 50-step hand hold (default: nothing; the coffee
  // tasks move our free hand out of the falling mug's way)
  virtual void before_hold(Sim& sim) { (void)sim; }
  // runs after the base's 50-step hand hold: place objects from the task vector `vec`
  // (spec.vec_dim numbers), set target_, record initial quantities; call sim.forward() after
  // placing (as v3 does)
  virtual void reset(Sim& sim, const double* vec) = 0;
  // obs[4:7] (the task's object point) and obs[7:11] (its quaternion convention, spec §1.6)
  virtual void object_obs(const Sim& sim, double pos[3], double quat[4]) const = 0;
  // obs[11:14] and obs[14:18]: a second object's position and quaternion (zeros unless the
  // task has one, MT10 spec §1.6)
  virtual void object2_obs(const Sim& sim, double pos[3], double quat[4]) const {
    (void)sim;
    for (int k = 0; k < 3; ++k) pos[k] = 0;
    for (int k = 0; k < 4; ++k) quat[k] = 0;
  }
  // reward, per-step success and info after a step; obs is the observation just built
  virtual StepInfo evaluate(const Sim& sim, const double act[4], const double obs[39]) = 0;
  // scripted expert (stateless, spec §5): action from the observation; components may exceed
  // [-1, 1] (the env clips xyz; the actuator ctrlrange clamps the gripper)
  virtual void expert(const double obs[39], double act[4]) const = 0;
  // the task's per-episode state (everything reset() records besides target_), for checkpoints
  virtual EpisodeState episode_state() = 0;

  // the goal position obs[36:39] (_target_pos)
  const double* target() const { return target_; }
  double* target_mut() { return target_; }

 protected:
  double target_[3] = {0, 0, 0};
};

}  // namespace env
