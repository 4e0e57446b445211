// Adam over one flat float buffer (β1 0.9, β2 0.999, bias correction), no allocation in step().
// Two epsilon conventions:
//   standard (PyTorch):   θ -= lr · m̂ / (√v̂ + ε),  m̂ = m/(1−β1ᵗ), v̂ = v/(1−β2ᵗ)  (ε 1e-8)
//   tf (TF / ALF AdamTF): θ -= lr_t · m / (√v + ε̂), lr_t = lr·√(1−β2ᵗ)/(1−β1ᵗ)  (ALF: ε̂ 1e-7)
// i.e. TF adds ε̂ to the uncorrected √v, which equals the standard form with ε = ε̂/√(1−β2ᵗ):
// a larger effective ε early in training. Elementwise, OpenMP over fixed chunks (deterministic).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "util/aligned.h"

namespace nn {

struct AdamConfig {
  float lr = 3e-4f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-8f;    // 1e-7 is ALF's AdamTF value with tf_eps
  bool tf_eps = false;  // see the header comment
};

class Adam {
 public:
  Adam() = default;
  Adam(size_t n, const AdamConfig& cfg);  // zero moments, step 0

  // one step: params (n) -= update(grads (n)); increments step first
  void step(float* params, const float* grads);
  // the same on a sub-range [begin, begin+count) of the buffer with the current step's bias
  // correction (call begin_step() once, then any disjoint ranges): for fusing into other loops
  void begin_step();
  void step_range(float* params, const float* grads, size_t begin, size_t count);
  // reset the moments of a sub-range (e.g. a w row after a reset, if configured)
  void reset_range(size_t begin, size_t count);

  size_t size() const { return m.size(); }
  AdamConfig cfg;
  util::FloatBuffer m;  // (n) first moment (checkpointed)
  util::FloatBuffer v;  // (n) second moment (checkpointed)
  int64_t t = 0;        // steps taken (checkpointed)

 private:
  float step_size_ = 0, eps_hat_ = 0;  // per-step constants from begin_step
};

// the plain reference step (double arithmetic) for tests
void adam_step_ref(const AdamConfig& cfg, size_t n, int64_t t, float* params, const float* grads,
                   float* m, float* v);

}  // namespace nn
