#include "paco/stability.h"

#include <cmath>
#include <cstring>

#include "util/error.h"

namespace paco {

ResetBeta parse_reset_beta(const char* name) {
  if (std::strcmp(name, "dirichlet") == 0) return ResetBeta::dirichlet;
  if (std::strcmp(name, "uniform-normalised") == 0) return ResetBeta::uniform_normalised;
  util::fail("reset_beta '%s' is not dirichlet or uniform-normalised", name);
}

int mark_extreme(const float* loss, int num_tasks, double threshold, uint8_t* extreme) {
  int n = 0;
  for (int t = 0; t < num_tasks; ++t) {
    // a non-finite loss is extreme too (NaN > eps is false, so test it explicitly)
    const bool bad = !std::isfinite(loss[t]) || (double)loss[t] > threshold;
    extreme[t] = bad ? 1 : 0;
    n += bad;
  }
  return n;
}

ResetOutcome reset_extreme_w(float* w, int num_tasks, int K, const uint8_t* extreme, ResetBeta kind,
                             util::Rng* rng, double* beta) {
  ResetOutcome out;
  int healthy = 0, bad = 0;
  for (int t = 0; t < num_tasks; ++t) (extreme[t] ? bad : healthy)++;
  if (bad == 0) return out;
  if (healthy == 0) {
    out.all_exploded = true;
    return out;
  }
  for (int eta = 0; eta < num_tasks; ++eta) {
    if (!extreme[eta]) continue;
    // draw the convex weights over the healthy tasks
    double sum = 0;
    for (int j = 0; j < num_tasks; ++j) {
      beta[j] = 0;
      if (extreme[j]) continue;
      double u = rng->uniform();
      if (kind == ResetBeta::dirichlet) u = -std::log(1.0 - u);  // Exp(1): normalised = Dir(1)
      beta[j] = u;
      sum += u;
    }
    if (!(sum > 0)) {  // all draws were 0 (probability ~0): fall back to the centroid
      for (int j = 0; j < num_tasks; ++j) beta[j] = extreme[j] ? 0 : 1;
      sum = healthy;
    }
    // w_eta = sum_j beta_j w_j, accumulated in double over j in task order
    for (int k = 0; k < K; ++k) {
      double acc = 0;
      for (int j = 0; j < num_tasks; ++j)
        if (!extreme[j]) acc += beta[j] / sum * (double)w[j * K + k];
      w[eta * K + k] = (float)acc;
    }
    ++out.num_reset;
  }
  return out;
}

}  // namespace paco
