// A rotation matrix to a quaternion the way Meta-World's (x, y, z, w) observations convert it
// (MT50 spec P4.0.1), for tasks that observe a body's orientation.
#pragma once
#include <cmath>

namespace env {

// a rotation matrix (row-major) to (x, y, z, w) by the trace/diagonal method: the component
// picked by the largest of (trace, m00, m11, m22) comes out positive (MT50 spec P4.0.1)
inline void mat_to_quat_xyzw(const double* m, double q[4]) {
  double tr = m[0] + m[4] + m[8];
  if (tr >= m[0] && tr >= m[4] && tr >= m[8]) {
    double w = std::sqrt(1 + tr) / 2;
    q[0] = (m[7] - m[5]) / (4 * w), q[1] = (m[2] - m[6]) / (4 * w);
    q[2] = (m[3] - m[1]) / (4 * w), q[3] = w;
  } else if (m[0] >= m[4] && m[0] >= m[8]) {
    double x = std::sqrt(1 + m[0] - m[4] - m[8]) / 2;
    q[0] = x, q[1] = (m[1] + m[3]) / (4 * x);
    q[2] = (m[2] + m[6]) / (4 * x), q[3] = (m[7] - m[5]) / (4 * x);
  } else if (m[4] >= m[8]) {
    double y = std::sqrt(1 + m[4] - m[0] - m[8]) / 2;
    q[0] = (m[1] + m[3]) / (4 * y), q[1] = y;
    q[2] = (m[5] + m[7]) / (4 * y), q[3] = (m[2] - m[6]) / (4 * y);
  } else {
    double z = std::sqrt(1 + m[8] - m[0] - m[4]) / 2;
    q[0] = (m[2] + m[6]) / (4 * z), q[1] = (m[5] + m[7]) / (4 * z);
    q[2] = z, q[3] = (m[3] - m[1]) / (4 * z);
  }
}

}  // namespace env
