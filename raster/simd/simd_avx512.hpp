// softao — 16-lane SIMD types, AVX-512 implementation. Include only from *_avx512.cpp
// translation units (compiled with -mavx512f -mavx512bw -mavx512dq -mavx512vl -mfma).
//
// The same interface as simd_scalar.hpp / simd_avx2.hpp, twice as wide, with every operation
// rounding like its 8-lane twins (vminps/vmaxps NaN rules, ordered quiet compares, truncating
// conversion), so a kernel whose lanes are independent gives bit-identical per-pixel results on
// all three paths. Masks live in k-registers: select, masked loads and masked stores are single
// instructions here, where AVX2 needs blends and vmaskmov.
#pragma once
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace softao::simd_avx512 {

inline constexpr int kLanes = 16;
inline constexpr const char* kName = "avx512";

struct vfloat {
  __m512 v;
};
struct vint {
  __m512i v;
};
struct vmask {
  __mmask16 v;
};

inline vfloat splat(float a) {
  return {_mm512_set1_ps(a)};
}
inline vint splat_i(std::int32_t a) {
  return {_mm512_set1_epi32(a)};
}
inline vfloat iota_f() {
  return {_mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)};
}
inline vint iota_i() {
  return {_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)};
}
inline vfloat load(const float* p) {
  return {_mm512_loadu_ps(p)};
}
inline vint load_i(const std::int32_t* p) {
  return {_mm512_loadu_si512(p)};
}
// Sixteen uint16 values zero-extended to int32 lanes.
inline vint load_u16(const std::uint16_t* p) {
  return {_mm512_cvtepu16_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)))};
}
inline void store(float* p, vfloat a) {
  _mm512_storeu_ps(p, a.v);
}
inline void store_i(std::int32_t* p, vint a) {
  _mm512_storeu_si512(p, a.v);
}
inline void store_masked(float* p, vmask m, vfloat a) {
  _mm512_mask_storeu_ps(p, m.v, a.v);
}
inline void store_masked_i(std::int32_t* p, vmask m, vint a) {
  _mm512_mask_storeu_epi32(p, m.v, a.v);
}

inline vfloat operator+(vfloat a, vfloat b) {
  return {_mm512_add_ps(a.v, b.v)};
}
inline vfloat operator-(vfloat a, vfloat b) {
  return {_mm512_sub_ps(a.v, b.v)};
}
inline vfloat operator*(vfloat a, vfloat b) {
  return {_mm512_mul_ps(a.v, b.v)};
}
inline vfloat operator/(vfloat a, vfloat b) {
  return {_mm512_div_ps(a.v, b.v)};
}
inline vfloat min(vfloat a, vfloat b) {
  return {_mm512_min_ps(a.v, b.v)};
}
inline vfloat max(vfloat a, vfloat b) {
  return {_mm512_max_ps(a.v, b.v)};
}
inline vfloat fma(vfloat a, vfloat b, vfloat c) {
  return {_mm512_fmadd_ps(a.v, b.v, c.v)};
}
inline vfloat sqrt(vfloat a) {
  return {_mm512_sqrt_ps(a.v)};
}
inline vfloat abs(vfloat a) {
  return {_mm512_castsi512_ps(
      _mm512_and_si512(_mm512_castps_si512(a.v), _mm512_set1_epi32(0x7FFFFFFF)))};
}
inline vfloat round(vfloat a) {
  return {_mm512_roundscale_ps(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)};
}
inline vfloat floor(vfloat a) {
  return {_mm512_roundscale_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)};
}

inline vmask operator<(vfloat a, vfloat b) {
  return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)};
}
inline vmask operator<=(vfloat a, vfloat b) {
  return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ)};
}
inline vmask operator>(vfloat a, vfloat b) {
  return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ)};
}
inline vmask operator>=(vfloat a, vfloat b) {
  return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ)};
}
inline vmask operator==(vfloat a, vfloat b) {
  return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ)};
}
inline vmask is_finite(vfloat a) {  // |a| < inf, false for NaN
  return {_mm512_cmp_ps_mask(abs(a).v, _mm512_set1_ps(__builtin_inff()), _CMP_LT_OQ)};
}

inline vmask operator&(vmask a, vmask b) {
  return {static_cast<__mmask16>(a.v & b.v)};
}
inline vmask operator|(vmask a, vmask b) {
  return {static_cast<__mmask16>(a.v | b.v)};
}
inline vmask operator!(vmask a) {
  return {static_cast<__mmask16>(~a.v)};
}
inline vmask andnot(vmask a, vmask b) {
  return {static_cast<__mmask16>(~a.v & b.v)};
}
inline vmask mask_first(int n) {
  if (n <= 0) return {0};
  if (n >= kLanes) return {0xFFFF};
  return {static_cast<__mmask16>((1u << n) - 1u)};
}
inline int bits(vmask a) {
  return static_cast<int>(a.v);
}
inline bool any(vmask a) {
  return a.v != 0;
}
inline bool all(vmask a) {
  return a.v == 0xFFFF;
}

inline vfloat select(vmask m, vfloat a, vfloat b) {
  return {_mm512_mask_blend_ps(m.v, b.v, a.v)};
}
inline vint select(vmask m, vint a, vint b) {
  return {_mm512_mask_blend_epi32(m.v, b.v, a.v)};
}

inline vint operator+(vint a, vint b) {
  return {_mm512_add_epi32(a.v, b.v)};
}
inline vint operator-(vint a, vint b) {
  return {_mm512_sub_epi32(a.v, b.v)};
}
inline vint operator*(vint a, vint b) {
  return {_mm512_mullo_epi32(a.v, b.v)};
}
inline vint operator&(vint a, vint b) {
  return {_mm512_and_si512(a.v, b.v)};
}
inline vint operator|(vint a, vint b) {
  return {_mm512_or_si512(a.v, b.v)};
}
inline vint operator^(vint a, vint b) {
  return {_mm512_xor_si512(a.v, b.v)};
}
inline vint shr_logical(vint a, int n) {
  return {_mm512_srli_epi32(a.v, static_cast<unsigned>(n))};
}
inline vint shr_arith(vint a, int n) {
  return {_mm512_srai_epi32(a.v, static_cast<unsigned>(n))};
}
inline vint shl(vint a, int n) {
  return {_mm512_slli_epi32(a.v, static_cast<unsigned>(n))};
}
inline vint min_i(vint a, vint b) {
  return {_mm512_min_epi32(a.v, b.v)};
}
inline vint max_i(vint a, vint b) {
  return {_mm512_max_epi32(a.v, b.v)};
}
inline vmask operator>(vint a, vint b) {
  return {_mm512_cmpgt_epi32_mask(a.v, b.v)};
}
inline vmask operator<(vint a, vint b) {
  return {_mm512_cmplt_epi32_mask(a.v, b.v)};
}
inline vmask operator==(vint a, vint b) {
  return {_mm512_cmpeq_epi32_mask(a.v, b.v)};
}
inline vmask ge_zero(vint a) {
  return {_mm512_cmpge_epi32_mask(a.v, _mm512_setzero_si512())};
}

inline vfloat to_float(vint a) {
  // The zero-masked form with every lane on: the same vcvtdq2ps, without GCC 12's plain form
  // passing _mm512_undefined_ps() through, which -Wuninitialized flags at -O1 (GCC bug 105593).
  return {_mm512_maskz_cvtepi32_ps(0xFFFF, a.v)};
}
inline vint to_int_trunc(vfloat a) {
  return {_mm512_cvttps_epi32(a.v)};
}
inline vfloat bitcast_f(vint a) {
  return {_mm512_castsi512_ps(a.v)};
}
inline vint bitcast_i(vfloat a) {
  return {_mm512_castps_si512(a.v)};
}

// A non-temporal store (no read-for-ownership); `p` must be 16-byte aligned (all that
// std::allocator guarantees), so it is four 128-bit streams.
inline void stream(float* p, vfloat a) {
  _mm_stream_ps(p, _mm512_castps512_ps128(a.v));
  _mm_stream_ps(p + 4, _mm512_extractf32x4_ps(a.v, 1));
  _mm_stream_ps(p + 8, _mm512_extractf32x4_ps(a.v, 2));
  _mm_stream_ps(p + 12, _mm512_extractf32x4_ps(a.v, 3));
}
// The same, p aligned to the vector (64 bytes): one non-temporal store.
inline void stream_aligned(float* p, vfloat a) {
  _mm512_stream_ps(p, a.v);
}
// Orders earlier stream() stores before later stores (another thread reads them next).
inline void stream_fence() {
  _mm_sfence();
}
// Lanes [a, b] split by parity: even = a0 a2 ... b14, odd = a1 a3 ... b15.
inline void deinterleave(vfloat a, vfloat b, vfloat& even, vfloat& odd) {
  const __m512i even_index =
      _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd_index = _mm512_add_epi32(even_index, _mm512_set1_epi32(1));
  even.v = _mm512_permutex2var_ps(a.v, even_index, b.v);
  odd.v = _mm512_permutex2var_ps(a.v, odd_index, b.v);
}
// kLanes (x, y, z) triples from the 3 * kLanes floats at p, split into three vectors: three
// loads and six two-source permutes instead of three gathers.
// The first `count` triples only, with masked loads, where fewer remain: no read past them, and
// the other lanes are 0.
inline void load_xyz(const float* p, int count, vfloat& x, vfloat& y, vfloat& z) {
  const int floats = 3 * count;  // the masks of the three 16-float loads
  const auto first = [floats](int at) {
    const int n = floats - at < 0 ? 0 : (floats - at > 16 ? 16 : floats - at);
    return static_cast<__mmask16>((1u << n) - 1u);
  };
  const __m512 a = _mm512_maskz_loadu_ps(first(0), p);
  const __m512 b = _mm512_maskz_loadu_ps(first(16), p + 16);
  const __m512 c = _mm512_maskz_loadu_ps(first(32), p + 32);
  // First from a:b (indices 0-31), then the lanes past 31 from c (16 + its index).
  const __m512i x_ab = _mm512_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 0, 0, 0, 0, 0);
  const __m512i x_c = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 17, 20, 23, 26, 29);
  const __m512i y_ab = _mm512_setr_epi32(1, 4, 7, 10, 13, 16, 19, 22, 25, 28, 31, 0, 0, 0, 0, 0);
  const __m512i y_c = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 18, 21, 24, 27, 30);
  const __m512i z_ab = _mm512_setr_epi32(2, 5, 8, 11, 14, 17, 20, 23, 26, 29, 0, 0, 0, 0, 0, 0);
  const __m512i z_c = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 16, 19, 22, 25, 28, 31);
  x.v = _mm512_permutex2var_ps(_mm512_permutex2var_ps(a, x_ab, b), x_c, c);
  y.v = _mm512_permutex2var_ps(_mm512_permutex2var_ps(a, y_ab, b), y_c, c);
  z.v = _mm512_permutex2var_ps(_mm512_permutex2var_ps(a, z_ab, b), z_c, c);
}
inline vfloat gather(const float* base, vint idx, vmask active) {
  return {_mm512_mask_i32gather_ps(_mm512_setzero_ps(), active.v, idx.v, base, 4)};
}
inline vint gather_i(const std::int32_t* base, vint idx, vmask active) {
  return {_mm512_mask_i32gather_epi32(_mm512_setzero_si512(), active.v, idx.v, base, 4)};
}
#include "transpose8.inl"

// Records [0, count) of 8 floats at p (32-byte aligned), record i from lane i of f[0..7]: the AVX2
// 8×8 transpose on each half of the lanes, and one whole-record store each, masked off (no
// access) from record `count` on.
inline void store_records8(float* p, const vfloat (&f)[8], int count) {
  for (int half = 0; half < 2 && 8 * half < count; ++half) {
    __m256 g[8];
    for (int k = 0; k < 8; ++k) {
      g[k] = half == 0 ? _mm512_castps512_ps256(f[k].v) : _mm512_extractf32x8_ps(f[k].v, 1);
    }
    store_transposed8(p + std::ptrdiff_t{64} * half, g, count - 8 * half);
  }
}
// Floats 0-3 at base + stride · idx[i] into lane i of f0-f3: a 16-byte load per lane and a
// transpose within each 128-bit lane, rather than four gathers.
inline void load_records4(const float* base, int stride, vint idx, vfloat& f0, vfloat& f1,
                          vfloat& f2, vfloat& f3) {
  alignas(64) std::int32_t at[16];
  _mm512_store_si512(at, idx.v);
  const auto rec = [&](int l) { return _mm_loadu_ps(base + std::ptrdiff_t{stride} * at[l]); };
  // a holds records 0, 4, 8, 12 in its 128-bit lanes; b 1, 5, 9, 13; c 2, 6, ...; d 3, 7, ...
  __m512 q[4];
  for (int k = 0; k < 4; ++k) {
    __m512 v = _mm512_castps128_ps512(rec(k));
    v = _mm512_insertf32x4(v, rec(k + 4), 1);
    v = _mm512_insertf32x4(v, rec(k + 8), 2);
    q[k] = _mm512_insertf32x4(v, rec(k + 12), 3);
  }
  const __m512 lo01 = _mm512_unpacklo_ps(q[0], q[1]), lo23 = _mm512_unpacklo_ps(q[2], q[3]);
  const __m512 hi01 = _mm512_unpackhi_ps(q[0], q[1]), hi23 = _mm512_unpackhi_ps(q[2], q[3]);
  f0.v = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(lo01), _mm512_castps_pd(lo23)));
  f1.v = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(lo01), _mm512_castps_pd(lo23)));
  f2.v = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(hi01), _mm512_castps_pd(hi23)));
  f3.v = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(hi01), _mm512_castps_pd(hi23)));
}
inline float lane(vfloat a, int i) {
  alignas(64) float t[kLanes];
  _mm512_store_ps(t, a.v);
  return t[i];
}
inline std::int32_t lane(vint a, int i) {
  alignas(64) std::int32_t t[kLanes];
  _mm512_store_si512(t, a.v);
  return t[i];
}

// The low 16 bits of lanes [0, n) to p[0], ..., p[n - 1]; p[n..15] are not touched.
inline void store_u16_first(std::uint16_t* p, vint a, int n) {
  const __mmask16 m = n >= kLanes ? __mmask16{0xFFFF} : static_cast<__mmask16>((1u << n) - 1u);
  _mm256_mask_storeu_epi16(p, m, _mm512_cvtepi32_epi16(a.v));
}
// The smallest lane (lanes must not be NaN; the sign of a zero result may differ by path).
inline float reduce_min(vfloat a) {
  return _mm512_reduce_min_ps(a.v);
}
// The first lane, as a scalar.
inline std::int32_t first_lane(vint a) {
  return _mm_cvtsi128_si32(_mm512_castsi512_si128(a.v));
}
// Tile rows in vectors: kLanes / 8 = 2 rows of 8 floats, row r at p + r * stride.
inline vfloat load_rows8(const float* p, std::size_t stride) {
  return {_mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(p)),
                             _mm256_loadu_ps(p + stride), 1)};
}
// Writes the lanes of `a` selected by `m` into 2 rows of 8 floats at p and p + stride; the
// others are not touched (masked stores, no read).
inline void merge_rows8(float* p, std::size_t stride, vmask m, vfloat a) {
  _mm256_mask_storeu_ps(p, static_cast<__mmask8>(m.v), _mm512_castps512_ps256(a.v));
  _mm256_mask_storeu_ps(p + stride, static_cast<__mmask8>(m.v >> 8),
                        _mm512_extractf32x8_ps(a.v, 1));
}
// The same, named for rows that are not loaded again while they are being drawn (the ids).
inline void store_rows8(float* p, std::size_t stride, vmask m, vfloat a) {
  merge_rows8(p, stride, m, a);
}

// ---- doubles: the kLanes lanes of a vfloat as two halves of 8 (lane i here is lane i there) ----
// For kernels that need double precision per lane (the face normals); every operation rounds as
// its scalar twin does (IEEE add, mul and div; float <-> double conversions in the MXCSR
// rounding mode; ordered quiet compares).
struct vdouble {
  __m512d lo, hi;
};
struct vdmask {
  __mmask8 lo, hi;
};
inline vdouble splat_d(double a) {
  const __m512d v = _mm512_set1_pd(a);
  return {v, v};
}
inline vdouble to_double(vfloat a) {
  return {_mm512_cvtps_pd(_mm512_castps512_ps256(a.v)),
          _mm512_cvtps_pd(_mm512_extractf32x8_ps(a.v, 1))};
}
inline vfloat to_float(vdouble a) {
  return {
      _mm512_insertf32x8(_mm512_castps256_ps512(_mm512_cvtpd_ps(a.lo)), _mm512_cvtpd_ps(a.hi), 1)};
}
inline vdouble operator+(vdouble a, vdouble b) {
  return {_mm512_add_pd(a.lo, b.lo), _mm512_add_pd(a.hi, b.hi)};
}
inline vdouble operator-(vdouble a, vdouble b) {
  return {_mm512_sub_pd(a.lo, b.lo), _mm512_sub_pd(a.hi, b.hi)};
}
inline vdouble operator*(vdouble a, vdouble b) {
  return {_mm512_mul_pd(a.lo, b.lo), _mm512_mul_pd(a.hi, b.hi)};
}
inline vdouble operator/(vdouble a, vdouble b) {
  return {_mm512_div_pd(a.lo, b.lo), _mm512_div_pd(a.hi, b.hi)};
}
inline vdouble operator-(vdouble a) {  // flips the sign bit, as scalar negation does
  const __m512d sign = _mm512_set1_pd(-0.0);
  return {_mm512_xor_pd(a.lo, sign), _mm512_xor_pd(a.hi, sign)};
}
inline vdouble abs(vdouble a) {  // clears the sign bit, as std::fabs does
  return {_mm512_abs_pd(a.lo), _mm512_abs_pd(a.hi)};
}
inline vdmask operator>(vdouble a, vdouble b) {
  return {_mm512_cmp_pd_mask(a.lo, b.lo, _CMP_GT_OQ), _mm512_cmp_pd_mask(a.hi, b.hi, _CMP_GT_OQ)};
}
inline vdmask is_finite(vdouble a) {  // |a| < inf, false for NaN
  const __m512d inf = _mm512_set1_pd(__builtin_inf());
  return {_mm512_cmp_pd_mask(_mm512_abs_pd(a.lo), inf, _CMP_LT_OQ),
          _mm512_cmp_pd_mask(_mm512_abs_pd(a.hi), inf, _CMP_LT_OQ)};
}
inline vdmask operator&(vdmask a, vdmask b) {
  return {static_cast<__mmask8>(a.lo & b.lo), static_cast<__mmask8>(a.hi & b.hi)};
}
inline vdouble select(vdmask m, vdouble a, vdouble b) {
  return {_mm512_mask_blend_pd(m.lo, b.lo, a.lo), _mm512_mask_blend_pd(m.hi, b.hi, a.hi)};
}

}  // namespace softao::simd_avx512
