// Task vectors: Meta-World's pre-sampled variations of MT10(seed), MT50(seed) and MT1(task, seed)
// regenerated with a numpy-legacy-compatible generator (MT10 spec §1.8, mt50_task_vectors.md), and
// fresh draws with rejection. The sampling facts of all fifty tasks live in one table here, so the
// vectors do not depend on any task's code existing.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "env/task.h"
#include "util/rng.h"

namespace env {

constexpr int kGoalsPerTask = 50;  // Meta-World's _N_GOALS

// the sampling facts of one task (mt50_task_vectors.md §4): vector size, float32 bounds (as gym's
// Box stores them) and the redraw rule "redraw the whole vector while |v[0:2] - ref| < r", with
// ref = v[3:5], or a fixed point where the task compares with one (sweep-into's goal)
struct SamplingSpec {
  const char* name;  // Meta-World name without "-v2"
  int vec_dim;       // 3 or 6
  float low[6];      // unused slots 0
  float high[6];
  double reject_min_xy;        // r (0 = no redraw rule)
  const double* reject_point;  // fixed 2-D ref; nullptr = v[3:5]
};

// all fifty in MT50 order (row i is env::mt50_name(i)), and the MT10 ten in MT10 order (copies of
// their MT50 rows); each task's TaskSpec must agree with its row (tests check it)
extern const SamplingSpec kMT50Sampling[50];
extern const SamplingSpec kMT10Sampling[10];
// the row of a task name ("-v2" optional); nullptr if it is not a Meta-World V2 name
const SamplingSpec* sampling_spec(const std::string& name);

// one task vector from the bounds with the redraw rule, drawing from any source of uniform [0, 1)
// doubles: element i = low_i + (high_i - low_i) * u, the product rounded before the add (numpy)
template <typename Draw>
void draw_task_vector(const SamplingSpec& spec, Draw&& u01, double* out) {
  for (;;) {
    for (int i = 0; i < spec.vec_dim; ++i) {
      double lo = (double)spec.low[i], hi = (double)spec.high[i];
      // volatile: no fused multiply-add (-march=native), numpy rounds the product first
      volatile double scaled = (hi - lo) * u01();
      out[i] = lo + scaled;
    }
    if (spec.reject_min_xy <= 0) return;
    // np.linalg.norm(v[0:2] - ref) < r: redraw the whole vector
    const double* ref = spec.reject_point ? spec.reject_point : out + 3;
    double dx = out[0] - ref[0], dy = out[1] - ref[1];
    if (!(std::sqrt(dx * dx + dy * dy) < spec.reject_min_xy)) return;
  }
}

// the same from a task's own TaskSpec (its bounds and a v[3:5] redraw rule)
SamplingSpec as_sampling_spec(const TaskSpec& spec);
template <typename Draw>
void draw_task_vector(const TaskSpec& spec, Draw&& u01, double* out) {
  draw_task_vector(as_sampling_spec(spec), u01, out);
}

// numpy's legacy RandomState for an integer seed: MT19937 + 53-bit doubles
struct NumpyLegacyRng {
  std::mt19937 mt;
  explicit NumpyLegacyRng(uint32_t seed) : mt(seed) {}
  // random_sample(): ((a >> 5) * 67108864 + (b >> 6)) / 2^53
  double next_double();
  // np.random.uniform(low, high) of a float32 Box, element by element, with the redraw rule
  void uniform(const SamplingSpec& spec, double* out);
  void uniform(const TaskSpec& spec, double* out);
};

// Meta-World's benchmark construction for the listed tasks (MT50 indices, in benchmark order):
// one numpy global stream seeded once, 50 resets per env in list order. Returns
// (tasks x 50, 6) doubles, row t * 50 + g, unused slots 0.
std::vector<double> benchmark_task_vectors(const std::vector<int>& mt50_indices, uint32_t seed);
// MT10(seed): the ten in MT10 order
std::vector<double> mt10_task_vectors(uint32_t seed);
// MT50(seed): the fifty in MT50 order (the stream runs through all fifty)
std::vector<double> mt50_task_vectors(uint32_t seed);
// MT1(task, seed): one env's stream from the seed (an unknown name throws util::Error)
std::vector<double> mt1_task_vectors(const std::string& task, uint32_t seed);

// a fresh vector from an instance stream (the "fresh" variation mode)
void fresh_task_vector(const SamplingSpec& spec, util::Rng& rng, double* out);
// the same with the task's row of the sampling table (its TaskSpec's bounds if it has none)
void fresh_task_vector(const TaskSpec& spec, util::Rng& rng, double* out);

}  // namespace env
