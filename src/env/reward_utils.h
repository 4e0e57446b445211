// Meta-World V2 reward helpers (spec §1.9): tolerance, Hamacher product, rectangular-prism
// tolerance and the base gripper caging reward C(...). Plain functions of numbers, except
// gripper_caging which reads the pads and tcp of a Sim.
#pragma once
#include "env/sawyer.h"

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
