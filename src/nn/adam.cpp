// Adam over a flat float buffer, standard or TF-style epsilon.
#include "nn/adam.h"

#include <algorithm>
#include <cmath>

// GCC 12 flags its own <avx512fintrin.h> set1 helpers with -Wmaybe-uninitialized
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include "util/error.h"

namespace nn {

namespace {
constexpr size_t kChunk = 16384;  // fixed chunks for the OpenMP loop
}

Adam::Adam(size_t n, const AdamConfig& c) : cfg(c), m(n, 0.f), v(n, 0.f) {
  const bool ok =
      c.lr > 0 && c.beta1 >= 0 && c.beta1 < 1 && c.beta2 >= 0 && c.beta2 < 1 && c.eps > 0;
  if (!ok)
    util::fail("adam: bad config lr=%g beta1=%g beta2=%g eps=%g", c.lr, c.beta1, c.beta2, c.eps);
}

void Adam::begin_step() {
  ++t;
  const double bc1 = 1.0 - std::pow((double)cfg.beta1, (double)t);
  const double bc2 = 1.0 - std::pow((double)cfg.beta2, (double)t);
  // both forms as θ -= step_size · m / (√v + eps_hat): TF adds ε̂ to √v as is, the standard form
  // lr m̂ / (√v̂ + ε) = (lr √bc2 / bc1) m / (√v + ε √bc2)
  step_size_ = (float)(cfg.lr * std::sqrt(bc2) / bc1);
  eps_hat_ = cfg.tf_eps ? cfg.eps : (float)(cfg.eps * std::sqrt(bc2));
}

void Adam::step_range(float* params, const float* grads, size_t begin, size_t count) {
  const float b1 = cfg.beta1, b2 = cfg.beta2, a1 = 1.f - b1, a2 = 1.f - b2;
  const float ss = step_size_, eh = eps_hat_;
  float* mm = m.data() + begin;
  float* vv = v.data() + begin;
  float* p = params + begin;
  const float* g = grads + begin;
  size_t i = 0;
#ifdef __AVX512F__
  // GCC does not vectorise std::sqrt without -fno-math-errno: spell the exact IEEE vector sqrt
  const __m512 vb1 = _mm512_set1_ps(b1), vb2 = _mm512_set1_ps(b2), va1 = _mm512_set1_ps(a1);
  const __m512 va2 = _mm512_set1_ps(a2), vss = _mm512_set1_ps(ss), veh = _mm512_set1_ps(eh);
  for (; i + 16 <= count; i += 16) {
    const __m512 gi = _mm512_loadu_ps(g + i);
    const __m512 mi = _mm512_fmadd_ps(vb1, _mm512_loadu_ps(mm + i), _mm512_mul_ps(va1, gi));
    const __m512 vi =
        _mm512_fmadd_ps(vb2, _mm512_loadu_ps(vv + i), _mm512_mul_ps(va2, _mm512_mul_ps(gi, gi)));
    _mm512_storeu_ps(mm + i, mi);
    _mm512_storeu_ps(vv + i, vi);
    const __m512 den = _mm512_add_ps(_mm512_sqrt_ps(vi), veh);
    const __m512 upd = _mm512_div_ps(_mm512_mul_ps(vss, mi), den);
    _mm512_storeu_ps(p + i, _mm512_sub_ps(_mm512_loadu_ps(p + i), upd));
  }
#endif
  // the tail (or everything without AVX-512)
  for (; i < count; ++i) {
    const float gi = g[i];
    const float mi = b1 * mm[i] + a1 * gi;
    const float vi = b2 * vv[i] + a2 * gi * gi;
    mm[i] = mi;
    vv[i] = vi;
    p[i] -= ss * mi / (std::sqrt(vi) + eh);
  }
}

void Adam::step(float* params, const float* grads) {
  begin_step();
  const size_t n = m.size();
  const long nc = (long)((n + kChunk - 1) / kChunk);
#pragma omp parallel for schedule(static)
  for (long c = 0; c < nc; ++c) {
    const size_t b = (size_t)c * kChunk;
    step_range(params, grads, b, std::min(kChunk, n - b));
  }
}

void Adam::reset_range(size_t begin, size_t count) {
  std::fill(m.begin() + begin, m.begin() + begin + count, 0.f);
  std::fill(v.begin() + begin, v.begin() + begin + count, 0.f);
}

void adam_step_ref(const AdamConfig& c, size_t n, int64_t t, float* params, const float* grads,
                   float* m, float* v) {
  const double bc1 = 1.0 - std::pow((double)c.beta1, (double)t);
  const double bc2 = 1.0 - std::pow((double)c.beta2, (double)t);
  for (size_t i = 0; i < n; ++i) {
    const double g = grads[i];
    const double mi = c.beta1 * (double)m[i] + (1.0 - c.beta1) * g;
    const double vi = c.beta2 * (double)v[i] + (1.0 - c.beta2) * g * g;
    m[i] = (float)mi;
    v[i] = (float)vi;
    double upd;
    if (c.tf_eps)
      upd = c.lr * std::sqrt(bc2) / bc1 * mi / (std::sqrt(vi) + c.eps);
    else
      upd = c.lr * (mi / bc1) / (std::sqrt(vi / bc2) + c.eps);
    params[i] = (float)(params[i] - upd);
  }
}

}  // namespace nn
