// softao — 8-lane SIMD types, AVX2 implementation. Include only from *_avx2.cpp translation
// units (compiled with -mavx2 -mfma). Same interface and rounding as simd_scalar.hpp.
#pragma once
#include <immintrin.h>

#include <cstdint>

namespace softao::simd_avx2 {

inline constexpr int kLanes = 8;
inline constexpr const char* kName = "avx2";

struct vfloat {
  __m256 v;
};
struct vint {
  __m256i v;
};
struct vmask {
  __m256 v;
};  // all-ones / all-zeros lanes

inline vfloat splat(float a) {
  return {_mm256_set1_ps(a)};
}
inline vint splat_i(std::int32_t a) {
  return {_mm256_set1_epi32(a)};
}
inline vfloat iota_f() {
  return {_mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7)};
}
inline vint iota_i() {
  return {_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)};
}
inline vfloat load(const float* p) {
  return {_mm256_loadu_ps(p)};
}
inline vint load_i(const std::int32_t* p) {
  return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))};
}
// Eight uint16 values zero-extended to int32 lanes.
inline vint load_u16(const std::uint16_t* p) {
  return {_mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)))};
}
inline void store(float* p, vfloat a) {
  _mm256_storeu_ps(p, a.v);
}
inline void store_i(std::int32_t* p, vint a) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), a.v);
}
inline void store_masked(float* p, vmask m, vfloat a) {
  _mm256_maskstore_ps(p, _mm256_castps_si256(m.v), a.v);
}
inline void store_masked_i(std::int32_t* p, vmask m, vint a) {
  _mm256_maskstore_epi32(p, _mm256_castps_si256(m.v), a.v);
}

inline vfloat operator+(vfloat a, vfloat b) {
  return {_mm256_add_ps(a.v, b.v)};
}
inline vfloat operator-(vfloat a, vfloat b) {
  return {_mm256_sub_ps(a.v, b.v)};
}
inline vfloat operator*(vfloat a, vfloat b) {
  return {_mm256_mul_ps(a.v, b.v)};
}
inline vfloat operator/(vfloat a, vfloat b) {
  return {_mm256_div_ps(a.v, b.v)};
}
inline vfloat min(vfloat a, vfloat b) {
  return {_mm256_min_ps(a.v, b.v)};
}
inline vfloat max(vfloat a, vfloat b) {
  return {_mm256_max_ps(a.v, b.v)};
}
inline vfloat fma(vfloat a, vfloat b, vfloat c) {
  return {_mm256_fmadd_ps(a.v, b.v, c.v)};
}
inline vfloat sqrt(vfloat a) {
  return {_mm256_sqrt_ps(a.v)};
}
inline vfloat abs(vfloat a) {
  return {_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)};
}
inline vfloat round(vfloat a) {
  return {_mm256_round_ps(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)};
}
inline vfloat floor(vfloat a) {
  return {_mm256_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)};
}

inline vmask operator<(vfloat a, vfloat b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)};
}
inline vmask operator<=(vfloat a, vfloat b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)};
}
inline vmask operator>(vfloat a, vfloat b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)};
}
inline vmask operator>=(vfloat a, vfloat b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)};
}
inline vmask operator==(vfloat a, vfloat b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)};
}
inline vmask is_finite(vfloat a) {  // |a| < inf, false for NaN
  return {_mm256_cmp_ps(abs(a).v, _mm256_set1_ps(__builtin_inff()), _CMP_LT_OQ)};
}

inline vmask operator&(vmask a, vmask b) {
  return {_mm256_and_ps(a.v, b.v)};
}
inline vmask operator|(vmask a, vmask b) {
  return {_mm256_or_ps(a.v, b.v)};
}
inline vmask operator!(vmask a) {
  return {_mm256_xor_ps(a.v, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))};
}
inline vmask andnot(vmask a, vmask b) {
  return {_mm256_andnot_ps(a.v, b.v)};
}
inline vmask mask_first(int n) {
  return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(n), iota_i().v))};
}
inline int bits(vmask a) {
  return _mm256_movemask_ps(a.v);
}
inline bool any(vmask a) {
  return _mm256_movemask_ps(a.v) != 0;
}
inline bool all(vmask a) {
  return _mm256_movemask_ps(a.v) == 0xFF;
}

inline vfloat select(vmask m, vfloat a, vfloat b) {
  return {_mm256_blendv_ps(b.v, a.v, m.v)};
}
inline vint select(vmask m, vint a, vint b) {
  return {_mm256_castps_si256(
      _mm256_blendv_ps(_mm256_castsi256_ps(b.v), _mm256_castsi256_ps(a.v), m.v))};
}

inline vint operator+(vint a, vint b) {
  return {_mm256_add_epi32(a.v, b.v)};
}
inline vint operator-(vint a, vint b) {
  return {_mm256_sub_epi32(a.v, b.v)};
}
inline vint operator*(vint a, vint b) {
  return {_mm256_mullo_epi32(a.v, b.v)};
}
inline vint operator&(vint a, vint b) {
  return {_mm256_and_si256(a.v, b.v)};
}
inline vint operator|(vint a, vint b) {
  return {_mm256_or_si256(a.v, b.v)};
}
inline vint operator^(vint a, vint b) {
  return {_mm256_xor_si256(a.v, b.v)};
}
inline vint shr_logical(vint a, int n) {
  return {_mm256_srli_epi32(a.v, n)};
}
inline vint shl(vint a, int n) {
  return {_mm256_slli_epi32(a.v, n)};
}
inline vint min_i(vint a, vint b) {
  return {_mm256_min_epi32(a.v, b.v)};
}
inline vint max_i(vint a, vint b) {
  return {_mm256_max_epi32(a.v, b.v)};
}
inline vmask operator>(vint a, vint b) {
  return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(a.v, b.v))};
}
inline vmask operator<(vint a, vint b) {
  return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(b.v, a.v))};
}
inline vmask operator==(vint a, vint b) {
  return {_mm256_castsi256_ps(_mm256_cmpeq_epi32(a.v, b.v))};
}
inline vmask ge_zero(vint a) {
  return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(a.v, _mm256_set1_epi32(-1)))};
}

inline vfloat to_float(vint a) {
  return {_mm256_cvtepi32_ps(a.v)};
}
inline vint to_int_trunc(vfloat a) {
  return {_mm256_cvttps_epi32(a.v)};
}
inline vfloat bitcast_f(vint a) {
  return {_mm256_castsi256_ps(a.v)};
}
inline vint bitcast_i(vfloat a) {
  return {_mm256_castps_si256(a.v)};
}

inline vfloat gather(const float* base, vint idx, vmask active) {
  return {_mm256_mask_i32gather_ps(_mm256_setzero_ps(), base, idx.v, active.v, 4)};
}
inline vint gather_i(const std::int32_t* base, vint idx, vmask active) {
  return {_mm256_mask_i32gather_epi32(_mm256_setzero_si256(), base, idx.v,
                                      _mm256_castps_si256(active.v), 4)};
}
inline float lane(vfloat a, int i) {
  alignas(32) float t[8];
  _mm256_store_ps(t, a.v);
  return t[i];
}
inline std::int32_t lane(vint a, int i) {
  alignas(32) std::int32_t t[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(t), a.v);
  return t[i];
}

}  // namespace softao::simd_avx2
