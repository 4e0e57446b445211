// A float vector of the widest kind the build target has, with the handful of operations the
// tile GEMM needs: AVX-512 (16 lanes), AVX2 + FMA (8 lanes), or a plain 4-lane struct the compiler
// vectorises as it can. "n" arguments are the valid lanes of a partial vector (1 .. kLanes);
// partial loads never touch memory past the valid lanes.
#pragma once

// GCC 12 flags its own <avx512fintrin.h> set1 helpers with -Wmaybe-uninitialized
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

namespace nn::simd {

#if defined(__AVX512F__)
constexpr int kLanes = 16;
constexpr const char* kIsa = "avx512";
struct V {
  __m512 v;
};
inline __mmask16 lane_mask(int n) { return (__mmask16)((1u << n) - 1u); }
inline V zero() { return {_mm512_setzero_ps()}; }
inline V bcast(float x) { return {_mm512_set1_ps(x)}; }
inline V load(const float* p) { return {_mm512_loadu_ps(p)}; }
inline V load_n(const float* p, int n) { return {_mm512_maskz_loadu_ps(lane_mask(n), p)}; }
inline void store(float* p, V a) { _mm512_storeu_ps(p, a.v); }
inline void store_n(float* p, V a, int n) { _mm512_mask_storeu_ps(p, lane_mask(n), a.v); }
inline V fmadd(V a, V b, V c) { return {_mm512_fmadd_ps(a.v, b.v, c.v)}; }
inline V add(V a, V b) { return {_mm512_add_ps(a.v, b.v)}; }
// max(0, a) in this operand order keeps a NaN (max_ps returns its second operand then)
inline V relu(V a) { return {_mm512_max_ps(_mm512_setzero_ps(), a.v)}; }
// a where m > 0, else 0 (the ReLU mask of a backward: m is the layer's post-ReLU output)
inline V keep_where_positive(V a, V m) {
  return {_mm512_maskz_mov_ps(_mm512_cmp_ps_mask(m.v, _mm512_setzero_ps(), _CMP_GT_OQ), a.v)};
}
// horizontal sum in a fixed order (lanes pairwise, halves first)
// (zero-masked shuffles: the plain ones and _mm512_reduce_add_ps trip GCC 12's -Wuninitialized)
inline float hsum(V a) {
  const __mmask16 all = 0xffff;
  __m512 s = _mm512_add_ps(a.v, _mm512_maskz_shuffle_f32x4(all, a.v, a.v, 0x4e));  // halves
  s = _mm512_add_ps(s, _mm512_maskz_shuffle_f32x4(all, s, s, 0xb1));  // 128-bit quarters
  s = _mm512_add_ps(s, _mm512_maskz_permute_ps(all, s, 0x4e));        // pairs
  s = _mm512_add_ps(s, _mm512_maskz_permute_ps(all, s, 0xb1));        // neighbours
  return _mm512_cvtss_f32(s);
}

#elif defined(__AVX2__) && defined(__FMA__)
constexpr int kLanes = 8;
constexpr const char* kIsa = "avx2";
struct V {
  __m256 v;
};
inline __m256i lane_mask(int n) {
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}
inline V zero() { return {_mm256_setzero_ps()}; }
inline V bcast(float x) { return {_mm256_set1_ps(x)}; }
inline V load(const float* p) { return {_mm256_loadu_ps(p)}; }
inline V load_n(const float* p, int n) { return {_mm256_maskload_ps(p, lane_mask(n))}; }
inline void store(float* p, V a) { _mm256_storeu_ps(p, a.v); }
inline void store_n(float* p, V a, int n) { _mm256_maskstore_ps(p, lane_mask(n), a.v); }
inline V fmadd(V a, V b, V c) { return {_mm256_fmadd_ps(a.v, b.v, c.v)}; }
inline V add(V a, V b) { return {_mm256_add_ps(a.v, b.v)}; }
inline V relu(V a) { return {_mm256_max_ps(_mm256_setzero_ps(), a.v)}; }
inline V keep_where_positive(V a, V m) {
  return {_mm256_and_ps(a.v, _mm256_cmp_ps(m.v, _mm256_setzero_ps(), _CMP_GT_OQ))};
}
inline float hsum(V a) {
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(a.v), _mm256_extractf128_ps(a.v, 1));
  const __m128 t = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(t, _mm_movehdup_ps(t)));
}

#else
constexpr int kLanes = 4;
constexpr const char* kIsa = "generic";
struct V {
  float v[4];
};
inline V zero() { return {{0.f, 0.f, 0.f, 0.f}}; }
inline V bcast(float x) { return {{x, x, x, x}}; }
inline V load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
inline V load_n(const float* p, int n) {
  V r = zero();
  for (int i = 0; i < n; ++i) r.v[i] = p[i];
  return r;
}
inline void store(float* p, V a) {
  for (int i = 0; i < 4; ++i) p[i] = a.v[i];
}
inline void store_n(float* p, V a, int n) {
  for (int i = 0; i < n; ++i) p[i] = a.v[i];
}
inline V fmadd(V a, V b, V c) {
  V r;
  for (int i = 0; i < 4; ++i) r.v[i] = __builtin_fmaf(a.v[i], b.v[i], c.v[i]);
  return r;
}
inline V add(V a, V b) {
  V r;
  for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] + b.v[i];
  return r;
}
inline V relu(V a) {
  V r;
  for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] < 0.f ? 0.f : a.v[i];
  return r;
}
inline V keep_where_positive(V a, V m) {
  V r;
  for (int i = 0; i < 4; ++i) r.v[i] = m.v[i] > 0.f ? a.v[i] : 0.f;
  return r;
}
inline float hsum(V a) { return (a.v[0] + a.v[2]) + (a.v[1] + a.v[3]); }
#endif

}  // namespace nn::simd
