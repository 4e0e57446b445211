// Weight initialisers drawn from a util::Rng stream in a fixed element order.
#include "nn/init.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace nn {

void init_uniform(util::Rng& rng, float* x, size_t n, float bound) {
  for (size_t i = 0; i < n; ++i) x[i] = (float)rng.uniform(-bound, bound);
}

void init_xavier_uniform(util::Rng& rng, float* W, int in, int out, float gain) {
  init_uniform(rng, W, (size_t)in * out, gain * std::sqrt(6.0f / (float)(in + out)));
}

void init_truncnormal(util::Rng& rng, float* x, size_t n, float stddev) {
  // rejection: redraw standard normals outside ±2
  for (size_t i = 0; i < n; ++i) {
    double z;
    do z = rng.normal();
    while (std::fabs(z) > 2.0);
    x[i] = (float)(stddev * z);
  }
}

void init_matrix(util::Rng& rng, const InitSpec& spec, float* W, int in, int out) {
  const size_t n = (size_t)in * out;
  switch (spec.kind) {
    case InitKind::zeros:
      std::fill(W, W + n, 0.f);
      return;
    case InitKind::xavier_uniform:
      init_xavier_uniform(rng, W, in, out, spec.param);
      return;
    case InitKind::uniform_fan_in:
      init_uniform(rng, W, n, 1.0f / std::sqrt((float)in));
      return;
    case InitKind::uniform:
      init_uniform(rng, W, n, spec.param);
      return;
    case InitKind::truncnormal_fan_in:
      // 0.8796...: std of N(0,1) truncated to ±2, so the drawn std is gain/√in
      init_truncnormal(rng, W, n, spec.param / std::sqrt((float)in) / 0.87962566103423978f);
      return;
  }
  util::fail("init: unknown initialiser");
}

void init_vector(util::Rng& rng, const InitSpec& spec, float* b, int n, int fan_in) {
  switch (spec.kind) {
    case InitKind::zeros:
      std::fill(b, b + n, 0.f);
      return;
    case InitKind::uniform_fan_in:
      init_uniform(rng, b, n, 1.0f / std::sqrt((float)fan_in));
      return;
    case InitKind::uniform:
      init_uniform(rng, b, n, spec.param);
      return;
    default:
      util::fail("init: bias initialiser must be zeros, uniform or uniform_fan_in");
  }
}

void init_identical_sets(float* sets, int K, size_t set_size) {
  for (int k = 1; k < K; ++k) std::copy(sets, sets + set_size, sets + k * set_size);
}

}  // namespace nn
