// Small statistics over a few numbers (benchmark repeats, evaluation episodes, seeds of a method).
#pragma once
#include <algorithm>
#include <vector>

namespace util {

// median (the mean of the two middle values for an even count; 0 for none)
inline double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const size_t n = values.size();
  std::sort(values.begin(), values.end());
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// the mean and the sample standard deviation (divisor n - 1) of n values; mean NaN for none, std
// NaN for fewer than two
struct MeanStd {
  double mean = 0, std = 0;
  int n = 0;
};
MeanStd mean_std(const std::vector<double>& values);

// the regularised incomplete beta function I_x(a, b) for a, b > 0, x in [0, 1] (a continued
// fraction, Lentz's method; about 1e-14 relative for a, b below 1e3, the log-gamma prefactor's
// cancellation costing digits beyond: ~1e-11 at a = 5e5); NaN outside that domain
double incomplete_beta(double x, double a, double b);

// P(T <= t) for Student's t distribution with dof > 0 degrees of freedom (dof need not be an
// integer: Welch's test gives fractional ones); NaN for dof <= 0 or a NaN argument
double student_t_cdf(double t, double dof);

// Welch's unequal-variance t-test of mean(a) - mean(b): t, the Welch-Satterthwaite degrees of
// freedom and the two-sided p. valid = false (and t, dof, p NaN) when a or b has fewer than two
// values, or both have zero spread and equal means; zero spread with different means gives
// t = +-inf, p = 0
struct WelchTest {
  double t = 0, dof = 0, p = 0;
  bool valid = false;
};
WelchTest welch_t_test(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace util
