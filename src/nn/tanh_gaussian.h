// Tanh-squashed diagonal Gaussian policy head. Input: the actor's output row (2·A): the mean μ in
// columns [0, A) and the raw log-std in [A, 2A) (two 400→A heads are one 400→2A layer with their
// columns side by side). log σ = clip(raw, lo, hi) (the reference: [-10, 2]; mtrl: [-20, 2]), or
// the mtrl/peer form lo + ½(hi − lo)(tanh(raw) + 1) when tanh_log_std is set.
// Sample (reparameterised, ε supplied by the caller's RNG stream): u = μ + σ ε, a = tanh(u);
// log π(a) = Σ_i [−½ ε_i² − log σ_i − ½ log 2π − log(1 − tanh² u_i)], with the stable
// log(1 − tanh² u) = 2 (log 2 − u − softplus(−2u)). Mode (deterministic): a = tanh(μ).
// Computed in double internally; no state kept (backward recomputes from head and ε).
#pragma once

namespace nn {

struct TanhGaussianConfig {
  int A = 4;                  // action dims
  float log_std_min = -10.f;  // clip range of log σ
  float log_std_max = 2.f;
  bool tanh_log_std = false;  // false: clip (reference); true: tanh rescale (mtrl / PyTorch peer)
};

// a (N, A) and logp (N) from head (N, 2A) and eps (N, A); logp may be null
void tanh_gaussian_sample(const TanhGaussianConfig& c, int N, const float* head, const float* eps,
                          float* a, float* logp);

// deterministic action a (N, A) = tanh(μ)
void tanh_gaussian_mode(const TanhGaussianConfig& c, int N, const float* head, float* a);

// backward of sample: given da (N, A) = dL/da and dlogp (N) = dL/dlogπ (either may be null = 0),
// writes dhead (N, 2A): dL/dμ in [0, A), dL/d(raw log-std) in [A, 2A) (zero where clipped).
void tanh_gaussian_backward(const TanhGaussianConfig& c, int N, const float* head, const float* eps,
                            const float* da, const float* dlogp, float* dhead);

}  // namespace nn
