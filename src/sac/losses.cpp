#include "sac/losses.h"

#include <algorithm>

namespace sac {

void td_target(int T, const int* offset, const float* reward, const float* terminal,
               const float* tq0, const float* tq1, const float* logp_next, const float* alpha,
               float gamma, float* y) {
  for (int t = 0; t < T; ++t)
    for (int r = offset[t]; r < offset[t + 1]; ++r) {
      const float soft = std::min(tq0[r], tq1[r]) - alpha[t] * logp_next[r];
      y[r] = reward[r] + gamma * (1.f - terminal[r]) * soft;
    }
}

double critic_loss(int T, const int* offset, const float* q0, const float* q1, const float* y,
                   const float* mask, float* dq0, float* dq1, float* task_loss) {
  const int N = offset[T];
  const float invN = 1.0f / (float)N;
  double total = 0;
  for (int t = 0; t < T; ++t) {
    double c = 0;
    for (int r = offset[t]; r < offset[t + 1]; ++r) {
      const float d0 = q0[r] - y[r], d1 = q1[r] - y[r];
      const double term = (double)d0 * d0 + (double)d1 * d1;
      c += term;
      const bool on = mask[r] != 0.f;
      if (on) total += term;
      dq0[r] = on ? 2.f * invN * d0 : 0.f;
      dq1[r] = on ? 2.f * invN * d1 : 0.f;
    }
    const int n = offset[t + 1] - offset[t];
    task_loss[t] = n > 0 ? (float)(c / n) : 0.f;
  }
  return total / N;
}

double actor_loss(int T, const int* offset, const float* q0, const float* q1, const float* logp,
                  const float* alpha, const float* mask, float* dq0, float* dq1, float* dlogp,
                  float* task_loss) {
  const int N = offset[T];
  const float invN = 1.0f / (float)N;
  double total = 0;
  for (int t = 0; t < T; ++t) {
    double s = 0;
    for (int r = offset[t]; r < offset[t + 1]; ++r) {
      const bool first = q0[r] <= q1[r];
      const double term = (double)alpha[t] * logp[r] - (first ? q0[r] : q1[r]);
      s += term;
      const bool on = mask[r] != 0.f;
      if (on) total += term;
      dq0[r] = on && first ? -invN : 0.f;
      dq1[r] = on && !first ? -invN : 0.f;
      dlogp[r] = on ? alpha[t] * invN : 0.f;
    }
    const int n = offset[t + 1] - offset[t];
    task_loss[t] = n > 0 ? (float)(s / n) : 0.f;
  }
  return total / N;
}

double alpha_loss(int T, const int* offset, const float* logp, const float* log_alpha,
                  float target_entropy, float* dlog_alpha) {
  double total = 0;
  for (int t = 0; t < T; ++t) {
    double lp = 0;
    const int n = offset[t + 1] - offset[t];
    for (int r = offset[t]; r < offset[t + 1]; ++r) lp += logp[r];
    const double g = n > 0 ? -(lp / n + target_entropy) : 0.0;
    dlog_alpha[t] = (float)g;
    total += g * log_alpha[t];
  }
  return total;
}

}  // namespace sac
