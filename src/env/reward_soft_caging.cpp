#include "env/reward_soft_caging.h"

#include <cmath>

#include "env/reward_utils.h"

namespace env {

double soft_caging(const Sim& sim, const double obj_pos[3], const double obj_init[3],
                   double obj_radius, double grip_bound, double xz_thresh) {
  const double* lp = sim.body_pos(sim.ids.leftpad);
  const double* rp = sim.body_pos(sim.ids.rightpad);
  // signed pad offsets (positive while the object is between the pads) and their margins
  double d_left = lp[1] - obj_pos[1];
  double d_right = obj_pos[1] - rp[1];
  double m_left = std::fabs(std::fabs(d_left) - 0.05);
  double m_right = std::fabs(std::fabs(d_right) - 0.05);
  double y_caging = hamacher(tolerance(d_right, obj_radius, 0.05, m_right, Sigmoid::long_tail),
                             tolerance(d_left, obj_radius, 0.05, m_left, Sigmoid::long_tail));
  double y_gripping =
      hamacher(tolerance(d_right, obj_radius, grip_bound, m_right, Sigmoid::long_tail),
               tolerance(d_left, obj_radius, grip_bound, m_left, Sigmoid::long_tail));
  // the tcp over the object in x and z, margin from the initial layout
  double tcp[3];
  sim.tcp_center(tcp);
  double xz = tolerance(dist_xz(tcp, obj_pos), 0, xz_thresh,
                        dist_xz(obj_init, sim.init_tcp) - xz_thresh, Sigmoid::long_tail);
  // gripping counts only once the object is caged
  double caging = hamacher(y_caging, xz);
  double gripping = caging > 0.95 ? y_gripping : 0.0;
  return (caging + gripping) / 2;
}

}  // namespace env
