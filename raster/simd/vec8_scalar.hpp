// softao — 8-lane SIMD types, scalar reference implementation.
//
// Kernel sources (*.inl) are written once against this interface and compiled twice: with this
// header (the reference path, any CPU) and with vec8_avx2.hpp (AVX2 + FMA translation units).
// Every operation here rounds exactly like its AVX2 twin — min/max return the second operand
// when either is NaN, as vminps/vmaxps do — so the two paths give bit-identical results as long
// as kernels use only these operations (and the build keeps -ffp-contract=off).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace softao::simd_scalar {

inline constexpr int kLanes = 8;
inline constexpr const char* kName = "scalar";

struct f32x8 {
  float v[8];
};
struct i32x8 {
  std::int32_t v[8];
};
struct m8 {
  bool v[8];
};

#define SOFTAO_LANES for (int i = 0; i < 8; ++i)

inline f32x8 splat(float a) {
  f32x8 r;
  SOFTAO_LANES r.v[i] = a;
  return r;
}
inline i32x8 splat_i(std::int32_t a) {
  i32x8 r;
  SOFTAO_LANES r.v[i] = a;
  return r;
}
inline f32x8 iota_f() {
  f32x8 r;
  SOFTAO_LANES r.v[i] = static_cast<float>(i);
  return r;
}
inline i32x8 iota_i() {
  i32x8 r;
  SOFTAO_LANES r.v[i] = i;
  return r;
}
inline f32x8 load(const float* p) {
  f32x8 r;
  std::memcpy(r.v, p, sizeof r.v);
  return r;
}
inline i32x8 load_i(const std::int32_t* p) {
  i32x8 r;
  std::memcpy(r.v, p, sizeof r.v);
  return r;
}
// Eight uint16 values zero-extended to int32 lanes.
inline i32x8 load_u16(const std::uint16_t* p) {
  i32x8 r;
  SOFTAO_LANES r.v[i] = p[i];
  return r;
}
inline void store(float* p, f32x8 a) {
  std::memcpy(p, a.v, sizeof a.v);
}
inline void store_i(std::int32_t* p, i32x8 a) {
  std::memcpy(p, a.v, sizeof a.v);
}
inline void store_masked(float* p, m8 m, f32x8 a) {
  SOFTAO_LANES if (m.v[i]) p[i] = a.v[i];
}
inline void store_masked_i(std::int32_t* p, m8 m, i32x8 a) {
  SOFTAO_LANES if (m.v[i]) p[i] = a.v[i];
}

inline f32x8 operator+(f32x8 a, f32x8 b) {
  SOFTAO_LANES a.v[i] += b.v[i];
  return a;
}
inline f32x8 operator-(f32x8 a, f32x8 b) {
  SOFTAO_LANES a.v[i] -= b.v[i];
  return a;
}
inline f32x8 operator*(f32x8 a, f32x8 b) {
  SOFTAO_LANES a.v[i] *= b.v[i];
  return a;
}
inline f32x8 operator/(f32x8 a, f32x8 b) {
  SOFTAO_LANES a.v[i] /= b.v[i];
  return a;
}
inline f32x8 min(f32x8 a, f32x8 b) {
  SOFTAO_LANES a.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return a;
}
inline f32x8 max(f32x8 a, f32x8 b) {
  SOFTAO_LANES a.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
  return a;
}
// a * b + c with one rounding (fmaf; glibc uses the FMA instruction where the CPU has it).
inline f32x8 fma(f32x8 a, f32x8 b, f32x8 c) {
  SOFTAO_LANES a.v[i] = std::fma(a.v[i], b.v[i], c.v[i]);
  return a;
}
inline f32x8 sqrt(f32x8 a) {
  SOFTAO_LANES a.v[i] = std::sqrt(a.v[i]);
  return a;
}
inline f32x8 abs(f32x8 a) {
  SOFTAO_LANES a.v[i] = std::fabs(a.v[i]);
  return a;
}
// Rounds to nearest, ties to even (the default MXCSR mode), as vroundps / vcvtps2dq do.
inline f32x8 round(f32x8 a) {
  SOFTAO_LANES a.v[i] = std::nearbyint(a.v[i]);
  return a;
}
inline f32x8 floor(f32x8 a) {
  SOFTAO_LANES a.v[i] = std::floor(a.v[i]);
  return a;
}

inline m8 operator<(f32x8 a, f32x8 b) {
  m8 r;
  SOFTAO_LANES r.v[i] = a.v[i] < b.v[i];
  return r;
}
inline m8 operator<=(f32x8 a, f32x8 b) {
  m8 r;
  SOFTAO_LANES r.v[i] = a.v[i] <= b.v[i];
  return r;
}
inline m8 operator>(f32x8 a, f32x8 b) {
  m8 r;
  SOFTAO_LANES r.v[i] = a.v[i] > b.v[i];
  return r;
}
inline m8 operator>=(f32x8 a, f32x8 b) {
  m8 r;
  SOFTAO_LANES r.v[i] = a.v[i] >= b.v[i];
  return r;
}
inline m8 operator==(f32x8 a, f32x8 b) {
  m8 r;
  SOFTAO_LANES r.v[i] = a.v[i] == b.v[i];
  return r;
}
inline m8 is_finite(f32x8 a) {
  m8 r;
  SOFTAO_LANES r.v[i] = std::isfinite(a.v[i]);
  return r;
}

inline m8 operator&(m8 a, m8 b) {
  SOFTAO_LANES a.v[i] = a.v[i] && b.v[i];
  return a;
}
inline m8 operator|(m8 a, m8 b) {
  SOFTAO_LANES a.v[i] = a.v[i] || b.v[i];
  return a;
}
inline m8 operator!(m8 a) {
  SOFTAO_LANES a.v[i] = !a.v[i];
  return a;
}
inline m8 andnot(m8 a, m8 b) {
  SOFTAO_LANES a.v[i] = !a.v[i] && b.v[i];
  return a;
}  // ~a & b
inline m8 mask_first(int n) {
  m8 r;
  SOFTAO_LANES r.v[i] = i < n;
  return r;
}  // lanes [0, n)
inline int bits(m8 a) {
  int r = 0;
  SOFTAO_LANES r |= a.v[i] ? (1 << i) : 0;
  return r;
}
inline bool any(m8 a) {
  return bits(a) != 0;
}
inline bool all(m8 a) {
  return bits(a) == 0xFF;
}

inline f32x8 select(m8 m, f32x8 a, f32x8 b) {
  SOFTAO_LANES b.v[i] = m.v[i] ? a.v[i] : b.v[i];
  return b;
}
inline i32x8 select(m8 m, i32x8 a, i32x8 b) {
  SOFTAO_LANES b.v[i] = m.v[i] ? a.v[i] : b.v[i];
  return b;
}

inline i32x8 operator+(i32x8 a, i32x8 b) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) +
                                                  static_cast<std::uint32_t>(b.v[i]));
  return a;
}
inline i32x8 operator-(i32x8 a, i32x8 b) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) -
                                                  static_cast<std::uint32_t>(b.v[i]));
  return a;
}
inline i32x8 operator*(i32x8 a, i32x8 b) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) *
                                                  static_cast<std::uint32_t>(b.v[i]));
  return a;
}
inline i32x8 operator&(i32x8 a, i32x8 b) {
  SOFTAO_LANES a.v[i] &= b.v[i];
  return a;
}
inline i32x8 operator|(i32x8 a, i32x8 b) {
  SOFTAO_LANES a.v[i] |= b.v[i];
  return a;
}
inline i32x8 operator^(i32x8 a, i32x8 b) {
  SOFTAO_LANES a.v[i] ^= b.v[i];
  return a;
}
inline i32x8 shr_logical(i32x8 a, int n) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) >> n);
  return a;
}
inline i32x8 shl(i32x8 a, int n) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) << n);
  return a;
}
inline i32x8 min_i(i32x8 a, i32x8 b) {
  SOFTAO_LANES a.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return a;
}
inline i32x8 max_i(i32x8 a, i32x8 b) {
  SOFTAO_LANES a.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
  return a;
}
inline m8 operator>(i32x8 a, i32x8 b) {
  m8 r;
  SOFTAO_LANES r.v[i] = a.v[i] > b.v[i];
  return r;
}
inline m8 operator<(i32x8 a, i32x8 b) {
  m8 r;
  SOFTAO_LANES r.v[i] = a.v[i] < b.v[i];
  return r;
}
inline m8 operator==(i32x8 a, i32x8 b) {
  m8 r;
  SOFTAO_LANES r.v[i] = a.v[i] == b.v[i];
  return r;
}
inline m8 ge_zero(i32x8 a) {
  m8 r;
  SOFTAO_LANES r.v[i] = a.v[i] >= 0;
  return r;
}

inline f32x8 to_float(i32x8 a) {
  f32x8 r;
  SOFTAO_LANES r.v[i] = static_cast<float>(a.v[i]);
  return r;
}
// Truncating conversion; lanes must be in int32 range (callers clamp first).
inline i32x8 to_int_trunc(f32x8 a) {
  i32x8 r;
  SOFTAO_LANES r.v[i] = static_cast<std::int32_t>(a.v[i]);
  return r;
}
inline f32x8 bitcast_f(i32x8 a) {
  f32x8 r;
  std::memcpy(r.v, a.v, sizeof r.v);
  return r;
}
inline i32x8 bitcast_i(f32x8 a) {
  i32x8 r;
  std::memcpy(r.v, a.v, sizeof r.v);
  return r;
}

// base[idx] for active lanes, 0 for inactive ones (inactive indices are never read).
inline f32x8 gather(const float* base, i32x8 idx, m8 active) {
  f32x8 r;
  SOFTAO_LANES r.v[i] = active.v[i] ? base[idx.v[i]] : 0.0f;
  return r;
}
inline i32x8 gather_i(const std::int32_t* base, i32x8 idx, m8 active) {
  i32x8 r;
  SOFTAO_LANES r.v[i] = active.v[i] ? base[idx.v[i]] : 0;
  return r;
}
inline float lane(f32x8 a, int i) {
  return a.v[i];
}
inline std::int32_t lane(i32x8 a, int i) {
  return a.v[i];
}

#undef SOFTAO_LANES

}  // namespace softao::simd_scalar
