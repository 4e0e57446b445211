// Row normalisation of the task vectors and its gradient (plain loops: T·K values, negligible).
#include "paco/w_normalize.h"

#include <algorithm>
#include <cmath>

namespace paco {

void normalize_w_rows(int T, int K, const float* w, float* u, float* norm) {
  for (int t = 0; t < T; ++t) {
    // the norm in double, then one float division per value
    double ss = 0;
    for (int k = 0; k < K; ++k) ss += (double)w[t * K + k] * w[t * K + k];
    const float n = std::max((float)std::sqrt(ss), kMinWNorm);
    norm[t] = n;
    for (int k = 0; k < K; ++k) u[t * K + k] = w[t * K + k] / n;
  }
}

void normalize_w_rows_backward(int T, int K, const float* u, const float* norm, float* g) {
  for (int t = 0; t < T; ++t) {
    // remove the radial component, then the 1/||w|| of the Jacobian
    double along = 0;
    for (int k = 0; k < K; ++k) along += (double)u[t * K + k] * g[t * K + k];
    for (int k = 0; k < K; ++k)
      g[t * K + k] = (float)(((double)g[t * K + k] - u[t * K + k] * along) / norm[t]);
  }
}

}  // namespace paco
