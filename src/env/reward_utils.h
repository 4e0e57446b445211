// Meta-World V2 reward helpers (spec §1.9): tolerance, Hamacher product, rectangular-prism
// tolerance and the base gripper caging reward C(...). Plain functions of numbers, except
// gripper_caging which reads the pads and tcp of a Sim.
#pragma once
#include "env/sawyer.h"
#include "env/task.h"

namespace env {

enum class Sigmoid { long_tail, gaussian };

// tol(x; [lo, hi], margin, kind): 1 inside the bounds, s(d) outside with value 0.1 at d = 1.
// margin 0 gives a step; a negative margin (an error in Meta-World, unreachable in MT10) is
// treated as 0
double tolerance(double x, double lo, double hi, double margin, Sigmoid kind);
// H(a, b) = ab / (a + b - ab), 0 when the denominator is not positive
double hamacher(double a, double b);
// product over axes of (c - zero)/(one - zero) if c lies inside the box spanned by zero and one
// (inclusive), else 1
double rect_prism_tol(const double c[3], const double zero[3], const double one[3]);

// parameters of the base caging reward C(a, p; r, s, rho, xi, high, medium, e)
struct CagingParams {
  double obj_radius;          // r
  double pad_success_thresh;  // s
  double obj_reach_radius;    // rho
  double xz_thresh;           // xi
  bool high_density = false;
  bool medium_density = false;
  // desired gripper effort e: closed = min(max(0, a3), e) / e (MT50 spec P1.0.2; 1 in MT10)
  double desired_effort = 1.0;
};

// base gripper caging reward (spec §1.9 steps 1-8); obj_init = o0, sim.init_tcp = t0
double gripper_caging(const Sim& sim, const double act[4], const double obj_pos[3],
                      const double obj_init[3], const CagingParams& p);

// the readings of the button rewards (button-press-topdown and -topdown-wall, button-press,
// button-press-wall, coffee-button): the fingertips' distance to the observed point p = obs[4:7],
// p's distance to the target along the press axis, and V2's two tolerances of them (near: within
// near_radius of p, margin |p - init_tcp|; pressed: within 5 mm, margin pressed_margin)
struct ButtonReading {
  double tcp_to_obj;
  double obj_to_target;
  double near;
  double pressed;
};
ButtonReading read_button(const Sim& sim, const double obs[39], const double target[3], int axis,
                          double near_radius, double pressed_margin);
// button-press and coffee-button: 2 H(open, near), plus 8 pressed within 5 cm (V2 calls the
// first factor "closed" but feeds it the openness: an open gripper earns more)
double button_push_reward(const ButtonReading& b, const double obs[39]);
// the step info of a button task: success when p is within success_radius of the target
StepInfo button_info(const ButtonReading& b, double reward, double success_radius,
                     const double obs[39]);

// both pads touch the geom (summed normal force > 0 with leftpad_geom and with rightpad_geom)
bool touching_both_pads(const Sim& sim, int obj_geom);

// small vector helpers used by the reward code
double norm3(const double a[3]);
double dist3(const double a[3], const double b[3]);
// |(a - b)_xz|
double dist_xz(const double a[3], const double b[3]);
// |(a - b)_xy|
double dist_xy(const double a[3], const double b[3]);

}  // namespace env
