// softao — 8-lane SIMD types, AVX2 implementation. Include only from *_avx2.cpp translation
// units (compiled with -mavx2 -mfma). Same interface and rounding as vec8_scalar.hpp.
#pragma once
#include <immintrin.h>

#include <cstdint>

namespace softao::simd_avx2 {

inline constexpr int kLanes = 8;
inline constexpr const char* kName = "avx2";

struct f32x8 {
  __m256 v;
};
struct i32x8 {
  __m256i v;
};
struct m8 {
  __m256 v;
};  // all-ones / all-zeros lanes

inline f32x8 splat(float a) {
  return {_mm256_set1_ps(a)};
}
inline i32x8 splat_i(std::int32_t a) {
  return {_mm256_set1_epi32(a)};
}
inline f32x8 iota_f() {
  return {_mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7)};
}
inline i32x8 iota_i() {
  return {_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)};
}
inline f32x8 load(const float* p) {
  return {_mm256_loadu_ps(p)};
}
inline i32x8 load_i(const std::int32_t* p) {
  return {_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))};
}
// Eight uint16 values zero-extended to int32 lanes.
inline i32x8 load_u16(const std::uint16_t* p) {
  return {_mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)))};
}
inline void store(float* p, f32x8 a) {
  _mm256_storeu_ps(p, a.v);
}
inline void store_i(std::int32_t* p, i32x8 a) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), a.v);
}
inline void store_masked(float* p, m8 m, f32x8 a) {
  _mm256_maskstore_ps(p, _mm256_castps_si256(m.v), a.v);
}
inline void store_masked_i(std::int32_t* p, m8 m, i32x8 a) {
  _mm256_maskstore_epi32(p, _mm256_castps_si256(m.v), a.v);
}

inline f32x8 operator+(f32x8 a, f32x8 b) {
  return {_mm256_add_ps(a.v, b.v)};
}
inline f32x8 operator-(f32x8 a, f32x8 b) {
  return {_mm256_sub_ps(a.v, b.v)};
}
inline f32x8 operator*(f32x8 a, f32x8 b) {
  return {_mm256_mul_ps(a.v, b.v)};
}
inline f32x8 operator/(f32x8 a, f32x8 b) {
  return {_mm256_div_ps(a.v, b.v)};
}
inline f32x8 min(f32x8 a, f32x8 b) {
  return {_mm256_min_ps(a.v, b.v)};
}
inline f32x8 max(f32x8 a, f32x8 b) {
  return {_mm256_max_ps(a.v, b.v)};
}
inline f32x8 fma(f32x8 a, f32x8 b, f32x8 c) {
  return {_mm256_fmadd_ps(a.v, b.v, c.v)};
}
inline f32x8 sqrt(f32x8 a) {
  return {_mm256_sqrt_ps(a.v)};
}
inline f32x8 abs(f32x8 a) {
  return {_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)};
}
inline f32x8 round(f32x8 a) {
  return {_mm256_round_ps(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)};
}
inline f32x8 floor(f32x8 a) {
  return {_mm256_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)};
}

inline m8 operator<(f32x8 a, f32x8 b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)};
}
inline m8 operator<=(f32x8 a, f32x8 b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)};
}
inline m8 operator>(f32x8 a, f32x8 b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)};
}
inline m8 operator>=(f32x8 a, f32x8 b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)};
}
inline m8 operator==(f32x8 a, f32x8 b) {
  return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)};
}
inline m8 is_finite(f32x8 a) {  // |a| < inf, false for NaN
  return {_mm256_cmp_ps(abs(a).v, _mm256_set1_ps(__builtin_inff()), _CMP_LT_OQ)};
}

inline m8 operator&(m8 a, m8 b) {
  return {_mm256_and_ps(a.v, b.v)};
}
inline m8 operator|(m8 a, m8 b) {
  return {_mm256_or_ps(a.v, b.v)};
}
inline m8 operator!(m8 a) {
  return {_mm256_xor_ps(a.v, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))};
}
inline m8 andnot(m8 a, m8 b) {
  return {_mm256_andnot_ps(a.v, b.v)};
}
inline m8 mask_first(int n) {
  return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(n), iota_i().v))};
}
inline int bits(m8 a) {
  return _mm256_movemask_ps(a.v);
}
inline bool any(m8 a) {
  return _mm256_movemask_ps(a.v) != 0;
}
inline bool all(m8 a) {
  return _mm256_movemask_ps(a.v) == 0xFF;
}

inline f32x8 select(m8 m, f32x8 a, f32x8 b) {
  return {_mm256_blendv_ps(b.v, a.v, m.v)};
}
inline i32x8 select(m8 m, i32x8 a, i32x8 b) {
  return {_mm256_castps_si256(
      _mm256_blendv_ps(_mm256_castsi256_ps(b.v), _mm256_castsi256_ps(a.v), m.v))};
}

inline i32x8 operator+(i32x8 a, i32x8 b) {
  return {_mm256_add_epi32(a.v, b.v)};
}
inline i32x8 operator-(i32x8 a, i32x8 b) {
  return {_mm256_sub_epi32(a.v, b.v)};
}
inline i32x8 operator*(i32x8 a, i32x8 b) {
  return {_mm256_mullo_epi32(a.v, b.v)};
}
inline i32x8 operator&(i32x8 a, i32x8 b) {
  return {_mm256_and_si256(a.v, b.v)};
}
inline i32x8 operator|(i32x8 a, i32x8 b) {
  return {_mm256_or_si256(a.v, b.v)};
}
inline i32x8 operator^(i32x8 a, i32x8 b) {
  return {_mm256_xor_si256(a.v, b.v)};
}
inline i32x8 shr_logical(i32x8 a, int n) {
  return {_mm256_srli_epi32(a.v, n)};
}
inline i32x8 shl(i32x8 a, int n) {
  return {_mm256_slli_epi32(a.v, n)};
}
inline i32x8 min_i(i32x8 a, i32x8 b) {
  return {_mm256_min_epi32(a.v, b.v)};
}
inline i32x8 max_i(i32x8 a, i32x8 b) {
  return {_mm256_max_epi32(a.v, b.v)};
}
inline m8 operator>(i32x8 a, i32x8 b) {
  return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(a.v, b.v))};
}
inline m8 operator<(i32x8 a, i32x8 b) {
  return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(b.v, a.v))};
}
inline m8 operator==(i32x8 a, i32x8 b) {
  return {_mm256_castsi256_ps(_mm256_cmpeq_epi32(a.v, b.v))};
}
inline m8 ge_zero(i32x8 a) {
  return {_mm256_castsi256_ps(_mm256_cmpgt_epi32(a.v, _mm256_set1_epi32(-1)))};
}

inline f32x8 to_float(i32x8 a) {
  return {_mm256_cvtepi32_ps(a.v)};
}
inline i32x8 to_int_trunc(f32x8 a) {
  return {_mm256_cvttps_epi32(a.v)};
}
inline f32x8 bitcast_f(i32x8 a) {
  return {_mm256_castsi256_ps(a.v)};
}
inline i32x8 bitcast_i(f32x8 a) {
  return {_mm256_castps_si256(a.v)};
}

inline f32x8 gather(const float* base, i32x8 idx, m8 active) {
  return {_mm256_mask_i32gather_ps(_mm256_setzero_ps(), base, idx.v, active.v, 4)};
}
inline i32x8 gather_i(const std::int32_t* base, i32x8 idx, m8 active) {
  return {_mm256_mask_i32gather_epi32(_mm256_setzero_si256(), base, idx.v,
                                      _mm256_castps_si256(active.v), 4)};
}
inline float lane(f32x8 a, int i) {
  alignas(32) float t[8];
  _mm256_store_ps(t, a.v);
  return t[i];
}
inline std::int32_t lane(i32x8 a, int i) {
  alignas(32) std::int32_t t[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(t), a.v);
  return t[i];
}

}  // namespace softao::simd_avx2
