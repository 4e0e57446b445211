// Loss maskout and w-reset as pure functions (paper §4.2; reference facts: paco_reference.md §2).
// A task whose per-task loss J_tau exceeds epsilon (or is not finite) is "extreme": its samples are
// left out of that update, and after the update w-reset moves its w into the convex hull of the
// healthy tasks' w.
#pragma once
#include <cstdint>

#include "util/rng.h"

namespace paco {

// how the convex weights beta of a w-reset are drawn
enum class ResetBeta {
  dirichlet,          // uniform on the simplex, Dirichlet(1) (the paper)
  uniform_normalised  // u ~ U(0,1)^n, beta = u / sum(u) (the reference code)
};
// "dirichlet" / "uniform-normalised" -> enum; anything else -> util::Error
ResetBeta parse_reset_beta(const char* name);

// extreme[t] = 1 where loss[t] > threshold or loss[t] is NaN/inf; returns how many are extreme
int mark_extreme(const float* loss, int num_tasks, double threshold, uint8_t* extreme);

// the outcome of one w-reset pass
struct ResetOutcome {
  int num_reset = 0;          // tasks whose w was replaced
  bool all_exploded = false;  // every task was extreme: nothing reset (reported, not hidden)
};

// w-reset: each extreme task eta gets w_eta = sum_j beta_j w_j over the healthy tasks j, with its
// own beta draw (task order, one rng stream). Healthy rows of w are never written.
// w: (T, K) row-major; beta_scratch: (T) workspace, so nothing is allocated.
ResetOutcome reset_extreme_w(float* w, int num_tasks, int K, const uint8_t* extreme, ResetBeta kind,
                             util::Rng* rng, double* beta_scratch);

}  // namespace paco
