// One of Meta-World's MT10(seed=0) task vectors for tests: task in MT10 order, goal 0..49. The
// table lives for the whole run, so the pointer stays valid (a pointer into the temporary that
// env::mt10_task_vectors(0) returns would dangle once the statement ends).
#pragma once
#include <cstddef>
#include <vector>

#include "env/task_vectors.h"

inline const double* seed0_vector(int task, int goal) {
  static const std::vector<double> all = env::mt10_task_vectors(0);
  return &all[((size_t)task * env::kGoalsPerTask + goal) * 6];
}
