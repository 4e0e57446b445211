// The paper's "normalize activation" on the task vectors (§5.4, the policy-subspace study): every
// net reads u_t = w_t / ||w_t|| instead of the trainable w_t, so each task's policy lies on the
// unit sphere of w-space (the unit circle for K = 2), and the gradient flows through the
// normalisation:
//   dL/dw_t = (dL/du_t - u_t <u_t, dL/du_t>) / ||w_t||
// (the component along u_t vanishes: scaling w_t does not change u_t).
#pragma once

namespace paco {

// the smallest norm divided by (a zero row would have no direction; w never gets there in
// practice, its N(0, 1) init and the projected gradient keep it away)
constexpr float kMinWNorm = 1e-8f;

// u (T, K) = rows of w (T, K) scaled to unit length; norm (T) = max(||w_t||, kMinWNorm)
void normalize_w_rows(int T, int K, const float* w, float* u, float* norm);

// in place: g (T, K) = dL/du on entry, dL/dw on return (u and norm from normalize_w_rows)
void normalize_w_rows_backward(int T, int K, const float* u, const float* norm, float* g);

}  // namespace paco
