// Small statistics over a few numbers (benchmark repeats, evaluation episodes).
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

}  // namespace util
