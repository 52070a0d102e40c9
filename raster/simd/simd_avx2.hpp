// softao — 8-lane SIMD types, AVX2 implementation. Include only from *_avx2.cpp translation
// units (compiled with -mavx2 -mfma). Same interface and rounding as simd_scalar.hpp.
#pragma once
#include <immintrin.h>

#include <cstddef>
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
inline vint shr_arith(vint a, int n) {
  return {_mm256_srai_epi32(a.v, n)};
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

// A non-temporal store (no read-for-ownership); `p` must be 16-byte aligned, which is all
// std::vector's allocator guarantees, so it is two 128-bit streams.
inline void stream(float* p, vfloat a) {
  _mm_stream_ps(p, _mm256_castps256_ps128(a.v));
  _mm_stream_ps(p + 4, _mm256_extractf128_ps(a.v, 1));
}
// The same, p aligned to the vector (32 bytes): one non-temporal store.
inline void stream_aligned(float* p, vfloat a) {
  _mm256_stream_ps(p, a.v);
}
// Orders earlier stream() stores before later stores (another thread reads them next).
inline void stream_fence() {
  _mm_sfence();
}
// Lanes [a, b] split by parity: even = a0 a2 ... b6, odd = a1 a3 ... b7. The in-lane shuffle
// leaves the 64-bit halves as a0a2 b0b2 a4a6 b4b6; the cross-lane permute puts them in order.
inline void deinterleave(vfloat a, vfloat b, vfloat& even, vfloat& odd) {
  const __m256 e = _mm256_shuffle_ps(a.v, b.v, _MM_SHUFFLE(2, 0, 2, 0));
  const __m256 o = _mm256_shuffle_ps(a.v, b.v, _MM_SHUFFLE(3, 1, 3, 1));
  even.v = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(e), _MM_SHUFFLE(3, 1, 2, 0)));
  odd.v = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(o), _MM_SHUFFLE(3, 1, 2, 0)));
}
// kLanes (x, y, z) triples from the 3 * kLanes floats at p, split into three vectors. Each
// component takes its lanes from the three loads at positions that differ mod 8, so two blends
// gather them into one register and one permute orders them: no gathers.
// The first `count` triples only, with masked loads, where fewer remain: no read past them, and
// the other lanes are 0.
inline void load_xyz(const float* p, int count, vfloat& x, vfloat& y, vfloat& z) {
  __m256 a, b, c;
  if (count == 8) {
    a = _mm256_loadu_ps(p), b = _mm256_loadu_ps(p + 8), c = _mm256_loadu_ps(p + 16);
  } else {
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256i floats = _mm256_set1_epi32(3 * count);
    a = _mm256_maskload_ps(p, _mm256_cmpgt_epi32(floats, lane));
    b = _mm256_maskload_ps(
        p + 8, _mm256_cmpgt_epi32(floats, _mm256_add_epi32(lane, _mm256_set1_epi32(8))));
    c = _mm256_maskload_ps(
        p + 16, _mm256_cmpgt_epi32(floats, _mm256_add_epi32(lane, _mm256_set1_epi32(16))));
  }
  // x: a0 a3 a6 | b1 b4 b7 | c2 c5; y: a1 a4 a7 | b2 b5 | c0 c3 c6; z: a2 a5 | b0 b3 b6 | c1 c4 c7.
  const __m256 x_abc = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x92), c, 0x24);
  const __m256 y_abc = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x24), c, 0x49);
  const __m256 z_abc = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x49), c, 0x92);
  x.v = _mm256_permutevar8x32_ps(x_abc, _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5));
  y.v = _mm256_permutevar8x32_ps(y_abc, _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6));
  z.v = _mm256_permutevar8x32_ps(z_abc, _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7));
}
inline vfloat gather(const float* base, vint idx, vmask active) {
  return {_mm256_mask_i32gather_ps(_mm256_setzero_ps(), base, idx.v, active.v, 4)};
}
inline vint gather_i(const std::int32_t* base, vint idx, vmask active) {
  return {_mm256_mask_i32gather_epi32(_mm256_setzero_si256(), base, idx.v,
                                      _mm256_castps_si256(active.v), 4)};
}
#include "transpose8.inl"

// Records [0, count) of 8 floats at p (32-byte aligned), record i from lane i of f[0..7]: an 8×8
// transpose and one whole-record store each, masked off (no access) from record `count` on.
inline void store_records8(float* p, const vfloat (&f)[8], int count) {
  const __m256 g[8] = {f[0].v, f[1].v, f[2].v, f[3].v, f[4].v, f[5].v, f[6].v, f[7].v};
  store_transposed8(p, g, count);
}
// Floats 0-3 at base + stride · idx[i] into lane i of f0-f3: a 16-byte load per lane and a
// transpose, rather than four gathers.
inline void load_records4(const float* base, int stride, vint idx, vfloat& f0, vfloat& f1,
                          vfloat& f2, vfloat& f3) {
  alignas(32) std::int32_t at[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(at), idx.v);
  const auto rec = [&](int l) { return _mm_loadu_ps(base + std::ptrdiff_t{stride} * at[l]); };
  const __m256 r04 = _mm256_insertf128_ps(_mm256_castps128_ps256(rec(0)), rec(4), 1);
  const __m256 r15 = _mm256_insertf128_ps(_mm256_castps128_ps256(rec(1)), rec(5), 1);
  const __m256 r26 = _mm256_insertf128_ps(_mm256_castps128_ps256(rec(2)), rec(6), 1);
  const __m256 r37 = _mm256_insertf128_ps(_mm256_castps128_ps256(rec(3)), rec(7), 1);
  const __m256 lo01 = _mm256_unpacklo_ps(r04, r15), lo23 = _mm256_unpacklo_ps(r26, r37);
  const __m256 hi01 = _mm256_unpackhi_ps(r04, r15), hi23 = _mm256_unpackhi_ps(r26, r37);
  f0.v = _mm256_castpd_ps(_mm256_unpacklo_pd(_mm256_castps_pd(lo01), _mm256_castps_pd(lo23)));
  f1.v = _mm256_castpd_ps(_mm256_unpackhi_pd(_mm256_castps_pd(lo01), _mm256_castps_pd(lo23)));
  f2.v = _mm256_castpd_ps(_mm256_unpacklo_pd(_mm256_castps_pd(hi01), _mm256_castps_pd(hi23)));
  f3.v = _mm256_castpd_ps(_mm256_unpackhi_pd(_mm256_castps_pd(hi01), _mm256_castps_pd(hi23)));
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

// ---- additions for the raster resolve and the shading pass --------------------------------

// The low 16 bits of lanes [0, n) to p[0], ..., p[n - 1]; p[n..7] are not touched.
inline void store_u16_first(std::uint16_t* p, vint a, int n) {
  const __m128i low16 = _mm_set1_epi32(0xFFFF);
  const __m128i lo = _mm_and_si128(_mm256_castsi256_si128(a.v), low16);
  const __m128i hi = _mm_and_si128(_mm256_extracti128_si256(a.v, 1), low16);
  const __m128i packed = _mm_packus_epi32(lo, hi);
  if (n >= 8) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), packed);
    return;
  }
  alignas(16) std::uint16_t t[8];
  _mm_store_si128(reinterpret_cast<__m128i*>(t), packed);
  for (int i = 0; i < n; ++i) p[i] = t[i];
}
// The smallest lane (lanes must not be NaN; the sign of a zero result may differ by path).
inline float reduce_min(vfloat a) {
  __m128 m = _mm_min_ps(_mm256_castps256_ps128(a.v), _mm256_extractf128_ps(a.v, 1));
  m = _mm_min_ps(m, _mm_movehl_ps(m, m));
  m = _mm_min_ss(m, _mm_shuffle_ps(m, m, 1));
  return _mm_cvtss_f32(m);
}
// The low three bytes of lanes [0, n) to p[0 .. 3n): packed r | g << 8 | b << 16 pixels as RGB.
inline void store_rgb24_first(std::uint8_t* p, vint a, int n) {
  // Drop every fourth byte within each 128-bit half: 12 packed bytes per half.
  const __m256i pack = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0,
                                        1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  const __m256i packed = _mm256_shuffle_epi8(a.v, pack);
  const __m128i lo = _mm256_castsi256_si128(packed), hi = _mm256_extracti128_si256(packed, 1);
  if (n >= 8) {
    // 16 bytes at p (the last 4 are rewritten below), then exactly 12 bytes at p + 12.
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), lo);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(p + 12), hi);
    const std::int32_t tail = _mm_extract_epi32(hi, 2);
    __builtin_memcpy(p + 20, &tail, sizeof tail);
    return;
  }
  alignas(16) std::uint8_t t[32];
  _mm_store_si128(reinterpret_cast<__m128i*>(t), lo);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(t + 12), hi);
  for (int i = 0; i < 3 * n; ++i) p[i] = t[i];
}
// The first lane, as a scalar.
inline std::int32_t first_lane(vint a) {
  return _mm256_cvtsi256_si32(a.v);
}
// Tile rows in vectors: kLanes / 8 rows of 8 floats, row r at p + r * stride (here one row).
inline vfloat load_rows8(const float* p, std::size_t /*stride*/) {
  return load(p);
}
// Writes the lanes of `a` selected by `m` into kLanes / 8 rows of 8 floats at p + r * stride;
// the others keep their values. A blend and a full store: the depth test has loaded the row.
inline void merge_rows8(float* p, std::size_t /*stride*/, vmask m, vfloat a) {
  store(p, select(m, a, load(p)));
}
// The same without reading the rows: a masked store. For rows that are not loaded again while
// they are being drawn (the ids: only the resolve reads them, after the tile), whereas a load
// right after a masked store to the same row cannot take its data from the store.
inline void store_rows8(float* p, std::size_t /*stride*/, vmask m, vfloat a) {
  store_masked(p, m, a);
}

// ---- doubles: the kLanes lanes of a vfloat as two halves of 4 (lane i here is lane i there) ----
// For kernels that need double precision per lane (the face normals); every operation rounds as
// its scalar twin does (IEEE add, mul and div; float <-> double conversions in the MXCSR
// rounding mode; ordered quiet compares).
struct vdouble {
  __m256d lo, hi;
};
struct vdmask {
  __m256d lo, hi;
};  // all-ones / all-zeros lanes
inline vdouble splat_d(double a) {
  const __m256d v = _mm256_set1_pd(a);
  return {v, v};
}
inline vdouble to_double(vfloat a) {
  return {_mm256_cvtps_pd(_mm256_castps256_ps128(a.v)),
          _mm256_cvtps_pd(_mm256_extractf128_ps(a.v, 1))};
}
inline vfloat to_float(vdouble a) {
  return {_mm256_insertf128_ps(_mm256_castps128_ps256(_mm256_cvtpd_ps(a.lo)), _mm256_cvtpd_ps(a.hi),
                               1)};
}
inline vdouble operator+(vdouble a, vdouble b) {
  return {_mm256_add_pd(a.lo, b.lo), _mm256_add_pd(a.hi, b.hi)};
}
inline vdouble operator-(vdouble a, vdouble b) {
  return {_mm256_sub_pd(a.lo, b.lo), _mm256_sub_pd(a.hi, b.hi)};
}
inline vdouble operator*(vdouble a, vdouble b) {
  return {_mm256_mul_pd(a.lo, b.lo), _mm256_mul_pd(a.hi, b.hi)};
}
inline vdouble operator/(vdouble a, vdouble b) {
  return {_mm256_div_pd(a.lo, b.lo), _mm256_div_pd(a.hi, b.hi)};
}
inline vdouble operator-(vdouble a) {  // flips the sign bit, as scalar negation does
  const __m256d sign = _mm256_set1_pd(-0.0);
  return {_mm256_xor_pd(a.lo, sign), _mm256_xor_pd(a.hi, sign)};
}
inline vdouble abs(vdouble a) {  // clears the sign bit, as std::fabs does
  const __m256d sign = _mm256_set1_pd(-0.0);
  return {_mm256_andnot_pd(sign, a.lo), _mm256_andnot_pd(sign, a.hi)};
}
inline vdmask operator>(vdouble a, vdouble b) {
  return {_mm256_cmp_pd(a.lo, b.lo, _CMP_GT_OQ), _mm256_cmp_pd(a.hi, b.hi, _CMP_GT_OQ)};
}
inline vdmask is_finite(vdouble a) {  // |a| < inf, false for NaN
  const __m256d sign = _mm256_set1_pd(-0.0), inf = _mm256_set1_pd(__builtin_inf());
  return {_mm256_cmp_pd(_mm256_andnot_pd(sign, a.lo), inf, _CMP_LT_OQ),
          _mm256_cmp_pd(_mm256_andnot_pd(sign, a.hi), inf, _CMP_LT_OQ)};
}
inline vdmask operator&(vdmask a, vdmask b) {
  return {_mm256_and_pd(a.lo, b.lo), _mm256_and_pd(a.hi, b.hi)};
}
inline vdouble select(vdmask m, vdouble a, vdouble b) {
  return {_mm256_blendv_pd(b.lo, a.lo, m.lo), _mm256_blendv_pd(b.hi, a.hi, m.hi)};
}

}  // namespace softao::simd_avx2
