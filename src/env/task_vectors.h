// Task vectors: Meta-World's MT10(seed=0) pre-sampled variations regenerated with a
// numpy-legacy-compatible generator (spec §1.8), and fresh draws with rejection.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "env/task.h"
#include "util/rng.h"

namespace env {

constexpr int kGoalsPerTask = 50;  // Meta-World's _N_GOALS

// numpy's legacy RandomState for an integer seed: MT19937 + 53-bit doubles
struct NumpyLegacyRng {
  std::mt19937 mt;
  explicit NumpyLegacyRng(uint32_t seed) : mt(seed) {}
  // random_sample(): ((a >> 5) * 67108864 + (b >> 6)) / 2^53
  double next_double();
  // np.random.uniform(low, high) of a float32 Box, element by element
  void uniform(const TaskSpec& spec, double* out);
};

// one task vector from spec's bounds (float32-rounded) with its rejection rule, drawing from any
// source of uniform [0, 1) doubles
template <typename Draw>
void draw_task_vector(const TaskSpec& spec, Draw&& u01, double* out) {
  for (;;) {
    for (int i = 0; i < spec.vec_dim; ++i) {
      double lo = (double)spec.vec_low[i], hi = (double)spec.vec_high[i];
      // volatile: no fused multiply-add (-march=native), numpy rounds the product first
      volatile double scaled = (hi - lo) * u01();
      out[i] = lo + scaled;
    }
    if (spec.reject_min_xy <= 0) return;
    // np.linalg.norm(v[0:2] - v[3:5]) < r: redraw the whole vector
    double dx = out[0] - out[3], dy = out[1] - out[4];
    if (!(std::sqrt(dx * dx + dy * dy) < spec.reject_min_xy)) return;
  }
}

// the sampling facts of the ten MT10 tasks (vector size, float32 bounds, rejection; spec §2), in
// MT10 order: the draws of all ten share one stream, so all ten are needed even before every
// task's code exists. Each task's TaskSpec must agree (a test checks it).
struct SamplingSpec {
  const char* name;
  int vec_dim;
  float low[6];
  float high[6];
  double reject_min_xy;
};
extern const SamplingSpec kMT10Sampling[10];

// Meta-World's MT10(seed) vectors: (10 tasks x 50, 6) doubles (unused slots 0), MT10 order
std::vector<double> mt10_task_vectors(uint32_t seed);

// a fresh vector from an instance stream (used by the "fresh" variation mode)
void fresh_task_vector(const TaskSpec& spec, util::Rng& rng, double* out);

}  // namespace env
