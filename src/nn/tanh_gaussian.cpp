// Tanh-squashed Gaussian head: sample, mode, log-prob and backward.
#include "nn/tanh_gaussian.h"

#include <cmath>

namespace nn {

namespace {

constexpr double kLog2 = 0.69314718055994530942;
constexpr double kHalfLog2Pi = 0.91893853320467274178;

double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }

// log σ from the raw head value and d(log σ)/d(raw)
void log_std_of(const TanhGaussianConfig& c, double raw, double& log_std, double& dlog_std) {
  const double lo = c.log_std_min, hi = c.log_std_max;
  if (c.tanh_log_std) {
    const double th = std::tanh(raw);
    log_std = lo + 0.5 * (hi - lo) * (th + 1.0);
    dlog_std = 0.5 * (hi - lo) * (1.0 - th * th);
  } else if (raw < lo) {
    log_std = lo, dlog_std = 0.0;
  } else if (raw > hi) {
    log_std = hi, dlog_std = 0.0;
  } else {
    log_std = raw, dlog_std = 1.0;
  }
}

// log(1 - tanh²(u)), stable for large |u|
double log1m_tanh2(double u) { return 2.0 * (kLog2 - u - softplus(-2.0 * u)); }

}  // namespace

void tanh_gaussian_sample(const TanhGaussianConfig& c, int N, const float* head, const float* eps,
                          float* a, float* logp) {
  const int A = c.A;
  // rows are independent: threads over rows for a batch (not for a handful of acting rows)
#pragma omp parallel for schedule(static) if (N >= 256)
  for (int r = 0; r < N; ++r) {
    const float* mu = head + (size_t)r * 2 * A;
    const float* raw = mu + A;
    double lp = 0;
    for (int i = 0; i < A; ++i) {
      double ls, dls;
      log_std_of(c, raw[i], ls, dls);
      const double e = eps[(size_t)r * A + i];
      const double u = mu[i] + std::exp(ls) * e;
      a[(size_t)r * A + i] = (float)std::tanh(u);
      lp += -0.5 * e * e - ls - kHalfLog2Pi - log1m_tanh2(u);
    }
    if (logp) logp[r] = (float)lp;
  }
}

void tanh_gaussian_mode(const TanhGaussianConfig& c, int N, const float* head, float* a) {
  const int A = c.A;
  for (int r = 0; r < N; ++r)
    for (int i = 0; i < A; ++i) a[(size_t)r * A + i] = std::tanh(head[(size_t)r * 2 * A + i]);
}

void tanh_gaussian_backward(const TanhGaussianConfig& c, int N, const float* head, const float* eps,
                            const float* da, const float* dlogp, float* dhead) {
  const int A = c.A;
#pragma omp parallel for schedule(static) if (N >= 256)
  for (int r = 0; r < N; ++r) {
    const float* mu = head + (size_t)r * 2 * A;
    const float* raw = mu + A;
    const double gl = dlogp ? dlogp[r] : 0.0;
    for (int i = 0; i < A; ++i) {
      double ls, dls;
      log_std_of(c, raw[i], ls, dls);
      const double e = eps[(size_t)r * A + i];
      const double sigma = std::exp(ls);
      const double u = mu[i] + sigma * e;
      const double th = std::tanh(u);
      // dL/du: through a = tanh(u) (1 - tanh² from the stable log form) and through
      // -log(1 - tanh² u), whose derivative is 2 tanh(u)
      const double ga = da ? da[(size_t)r * A + i] : 0.0;
      const double du = ga * std::exp(log1m_tanh2(u)) + gl * 2.0 * th;
      // u = μ + σ ε: du/dμ = 1, du/dlogσ = σ ε; logπ has -log σ directly
      dhead[(size_t)r * 2 * A + i] = (float)du;
      dhead[(size_t)r * 2 * A + A + i] = (float)((du * sigma * e - gl) * dls);
    }
  }
}

}  // namespace nn
