// Mean and sample spread, the Student-t CDF (through the regularised incomplete beta) and
// Welch's t-test.
#include "util/stats.h"

#include <cmath>
#include <limits>

namespace util {

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// the continued fraction of I_x(a, b) (modified Lentz), valid for x < (a + 1) / (a + b + 2)
double beta_continued_fraction(double x, double a, double b) {
  const double tiny = 1e-300, eps = 1e-15;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1 / d;
  double f = d;
  for (int m = 1; m <= 100000; ++m) {
    // the even step d_{2m}, then the odd step d_{2m+1} of the fraction
    for (int odd = 0; odd < 2; ++odd) {
      const double num = odd ? -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))
                             : m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
      d = 1 + num * d;
      if (std::fabs(d) < tiny) d = tiny;
      c = 1 + num / c;
      if (std::fabs(c) < tiny) c = tiny;
      d = 1 / d;
      f *= c * d;
      if (odd && std::fabs(c * d - 1) < eps) return f;
    }
  }
  return f;
}
}  // namespace

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd r;
  r.n = (int)v.size();
  if (v.empty()) {
    r.mean = r.std = kNaN;
    return r;
  }
  double s = 0;
  for (double x : v) s += x;
  r.mean = s / v.size();
  if (v.size() < 2) {
    r.std = kNaN;
    return r;
  }
  double ss = 0;
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  r.std = std::sqrt(ss / (v.size() - 1));
  return r;
}

double incomplete_beta(double x, double a, double b) {
  if (!(a > 0 && b > 0 && x >= 0 && x <= 1)) return kNaN;
  if (x == 0 || x == 1) return x;
  // x^a (1-x)^b / (a B(a, b)), in logs
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  // the fraction converges fast below the mean; above it use I_x(a, b) = 1 - I_{1-x}(b, a)
  if (x < (a + 1) / (a + b + 2)) return front * beta_continued_fraction(x, a, b) / a;
  return 1 - front * beta_continued_fraction(1 - x, b, a) / b;
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0) || std::isnan(t)) return kNaN;
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  // P(|T| > |t|) = I_{dof / (dof + t^2)}(dof / 2, 1 / 2)
  const double tail = incomplete_beta(dof / (dof + t * t), 0.5 * dof, 0.5);
  return t >= 0 ? 1 - 0.5 * tail : 0.5 * tail;
}

WelchTest welch_t_test(const std::vector<double>& a, const std::vector<double>& b) {
  WelchTest w;
  w.t = w.dof = w.p = kNaN;
  if (a.size() < 2 || b.size() < 2) return w;
  const MeanStd ma = mean_std(a), mb = mean_std(b);
  // the squared standard errors of the two means
  const double sa = ma.std * ma.std / ma.n, sb = mb.std * mb.std / mb.n;
  const double se2 = sa + sb, diff = ma.mean - mb.mean;
  if (se2 == 0) {
    if (diff == 0) return w;
    w.t = diff > 0 ? INFINITY : -INFINITY;
    w.dof = (double)(ma.n + mb.n - 2);
    w.p = 0;
    w.valid = true;
    return w;
  }
  w.t = diff / std::sqrt(se2);
  w.dof = se2 * se2 / (sa * sa / (ma.n - 1) + sb * sb / (mb.n - 1));
  w.p = std::fabs(w.t) == INFINITY ? 0
                                   : incomplete_beta(w.dof / (w.dof + w.t * w.t), 0.5 * w.dof, 0.5);
  w.valid = true;
  return w;
}

}  // namespace util
