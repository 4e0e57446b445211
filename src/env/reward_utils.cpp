#include "env/reward_utils.h"

#include <algorithm>
#include <cmath>

namespace env {

double tolerance(double x, double lo, double hi, double margin, Sigmoid kind) {
  if (lo <= x && x <= hi) return 1.0;
  if (!(margin > 0)) return 0.0;
  double d = (x < lo ? lo - x : x - hi) / margin;
  // value 0.1 at d = 1: long_tail 1/(1 + 9 d^2), gaussian 0.1^(d^2)
  if (kind == Sigmoid::long_tail) return 1.0 / (1.0 + 9.0 * d * d);
  return std::exp(-0.5 * d * d * (-2.0 * std::log(0.1)));
}

double hamacher(double a, double b) {
  double den = a + b - a * b;
  return den > 0 ? a * b / den : 0.0;
}

double rect_prism_tol(const double c[3], const double zero[3], const double one[3]) {
  // inside test per axis, corners in either order
  for (int i = 0; i < 3; ++i) {
    double lo = std::min(zero[i], one[i]), hi = std::max(zero[i], one[i]);
    if (c[i] < lo || c[i] > hi) return 1.0;
  }
  double p = 1.0;
  for (int i = 0; i < 3; ++i) p *= (c[i] - zero[i]) / (one[i] - zero[i]);
  return p;
}

double norm3(const double a[3]) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

double dist3(const double a[3], const double b[3]) {
  double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  return norm3(d);
}

double dist_xz(const double a[3], const double b[3]) {
  double dx = a[0] - b[0], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dz * dz);
}

double dist_xy(const double a[3], const double b[3]) {
  double dx = a[0] - b[0], dy = a[1] - b[1];
  return std::sqrt(dx * dx + dy * dy);
}

double gripper_caging(const Sim& sim, const double act[4], const double obj_pos[3],
                      const double obj_init[3], const CagingParams& p) {
  const double* lp = sim.body_pos(sim.ids.leftpad);
  const double* rp = sim.body_pos(sim.ids.rightpad);
  // y caging: each pad within [r, s] of the object in y, margin from the initial layout
  double cy[2];
  const double* pads[2] = {lp, rp};
  for (int k = 0; k < 2; ++k) {
    double x = std::fabs(pads[k][1] - obj_pos[1]);
    double m = std::fabs(std::fabs(pads[k][1] - obj_init[1]) - p.pad_success_thresh);
    cy[k] = tolerance(x, p.obj_radius, p.pad_success_thresh, m, Sigmoid::long_tail);
  }
  double caging_y = hamacher(cy[0], cy[1]);

  // xz caging: tcp over the object in x and z
  double tcp[3];
  sim.tcp_center(tcp);
  double xz_margin = dist_xz(obj_init, sim.init_tcp) - p.xz_thresh;
  double caging_xz =
      tolerance(dist_xz(tcp, obj_pos), 0, p.xz_thresh, xz_margin, Sigmoid::long_tail);

  // gripping counts only once the object is caged
  double closed = std::min(std::max(0.0, act[3]), p.desired_effort) / p.desired_effort;
  double caging = hamacher(caging_y, caging_xz);
  double gripping = caging > 0.97 ? closed : 0.0;
  double out = hamacher(caging, gripping);
  if (p.high_density) out = (out + caging) / 2;
  if (p.medium_density) {
    double margin = std::fabs(dist3(obj_init, sim.init_tcp) - p.obj_reach_radius);
    double reach =
        tolerance(dist3(obj_pos, tcp), 0, p.obj_reach_radius, margin, Sigmoid::long_tail);
    out = (out + reach) / 2;
  }
  return out;
}

ButtonReading read_button(const Sim& sim, const double obs[39], const double target[3], int axis,
                          double near_radius, double pressed_margin) {
  const double* p = obs + 4;
  double tcp[3];
  sim.tcp_center(tcp);
  ButtonReading b;
  b.tcp_to_obj = dist3(p, tcp);
  b.obj_to_target = std::fabs(target[axis] - p[axis]);
  b.near = tolerance(b.tcp_to_obj, 0, near_radius, dist3(p, sim.init_tcp), Sigmoid::long_tail);
  b.pressed = tolerance(b.obj_to_target, 0, 0.005, pressed_margin, Sigmoid::long_tail);
  return b;
}

double button_push_reward(const ButtonReading& b, const double obs[39]) {
  double r = 2 * hamacher(std::max(obs[3], 0.0), b.near);
  if (b.tcp_to_obj <= 0.05) r += 8 * b.pressed;
  return r;
}

StepInfo button_info(const ButtonReading& b, double reward, double success_radius,
                     const double obs[39]) {
  StepInfo info;
  info.reward = reward;
  info.success = b.obj_to_target <= success_radius;
  info.near_object = b.tcp_to_obj <= 0.05;
  info.grasp_success = obs[3] > 0;
  info.grasp_reward = b.near;
  info.in_place_reward = b.pressed;
  info.obj_to_target = b.obj_to_target;
  return info;
}

bool touching_both_pads(const Sim& sim, int obj_geom) {
  return sim.touching(obj_geom, sim.ids.leftpad_geom) &&
         sim.touching(obj_geom, sim.ids.rightpad_geom);
}

}  // namespace env
