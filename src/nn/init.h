// Weight initialisers (the reference's choices, paco_reference.md §1.3) over row-major (in, out)
// weight matrices, plus the paper's identical initialisation of the K parameter sets.
// Every draw comes from the caller's util::Rng stream, in a fixed element order.
#pragma once
#include <cstddef>

#include "util/rng.h"

namespace nn {

enum class InitKind {
  zeros,               // all 0
  xavier_uniform,      // U(±gain·√(6 / (in + out)))
  uniform_fan_in,      // U(±1/√in) (= variance scaling uniform, fan_in, gain √(1/3))
  uniform,             // U(±c)
  truncnormal_fan_in,  // variance scaling truncated normal: N(0, σ²) cut at ±2σ,
                       // σ = gain/√in / 0.87962566103423978 (std of N(0,1) cut at ±2)
};

// one initialiser with its parameter (gain for xavier / truncnormal, c for uniform)
struct InitSpec {
  InitKind kind = InitKind::zeros;
  float param = 1.0f;
};

// fill W (in, out) with the given initialiser
void init_matrix(util::Rng& rng, const InitSpec& spec, float* W, int in, int out);
// fill a bias (n) — zeros or uniform(±c), or uniform_fan_in with the layer's in
void init_vector(util::Rng& rng, const InitSpec& spec, float* b, int n, int fan_in);

// the individual draws
void init_xavier_uniform(util::Rng& rng, float* W, int in, int out, float gain = 1.0f);
void init_uniform(util::Rng& rng, float* x, size_t n, float bound);
void init_truncnormal(util::Rng& rng, float* x, size_t n, float stddev);  // cut at ±2·stddev

// identical initialisation: copy set 0 (set_size floats at sets[0]) into sets 1..K-1
void init_identical_sets(float* sets, int K, size_t set_size);

}  // namespace nn
