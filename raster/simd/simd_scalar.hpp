// softao — 8-lane SIMD types, scalar reference implementation.
//
// Kernel sources (*.inl) are written once against this interface and compiled twice: with this
// header (the reference path, any CPU) and with simd_avx2.hpp (AVX2 + FMA translation units).
// Every operation here rounds exactly like its AVX2 twin — min/max return the second operand
// when either is NaN, as vminps/vmaxps do — so the two paths give bit-identical results as long
// as kernels use only these operations (and the build keeps -ffp-contract=off).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace softao::simd_scalar {

inline constexpr int kLanes = 8;
inline constexpr const char* kName = "scalar";

struct vfloat {
  float v[8];
};
struct vint {
  std::int32_t v[8];
};
struct vmask {
  bool v[8];
};

#define SOFTAO_LANES for (int i = 0; i < 8; ++i)

inline vfloat splat(float a) {
  vfloat r;
  SOFTAO_LANES r.v[i] = a;
  return r;
}
inline vint splat_i(std::int32_t a) {
  vint r;
  SOFTAO_LANES r.v[i] = a;
  return r;
}
inline vfloat iota_f() {
  vfloat r;
  SOFTAO_LANES r.v[i] = static_cast<float>(i);
  return r;
}
inline vint iota_i() {
  vint r;
  SOFTAO_LANES r.v[i] = i;
  return r;
}
inline vfloat load(const float* p) {
  vfloat r;
  std::memcpy(r.v, p, sizeof r.v);
  return r;
}
inline vint load_i(const std::int32_t* p) {
  vint r;
  std::memcpy(r.v, p, sizeof r.v);
  return r;
}
// Eight uint16 values zero-extended to int32 lanes.
inline vint load_u16(const std::uint16_t* p) {
  vint r;
  SOFTAO_LANES r.v[i] = p[i];
  return r;
}
inline void store(float* p, vfloat a) {
  std::memcpy(p, a.v, sizeof a.v);
}
inline void store_i(std::int32_t* p, vint a) {
  std::memcpy(p, a.v, sizeof a.v);
}
inline void store_masked(float* p, vmask m, vfloat a) {
  SOFTAO_LANES if (m.v[i]) p[i] = a.v[i];
}
inline void store_masked_i(std::int32_t* p, vmask m, vint a) {
  SOFTAO_LANES if (m.v[i]) p[i] = a.v[i];
}

inline vfloat operator+(vfloat a, vfloat b) {
  SOFTAO_LANES a.v[i] += b.v[i];
  return a;
}
inline vfloat operator-(vfloat a, vfloat b) {
  SOFTAO_LANES a.v[i] -= b.v[i];
  return a;
}
inline vfloat operator*(vfloat a, vfloat b) {
  SOFTAO_LANES a.v[i] *= b.v[i];
  return a;
}
inline vfloat operator/(vfloat a, vfloat b) {
  SOFTAO_LANES a.v[i] /= b.v[i];
  return a;
}
inline vfloat min(vfloat a, vfloat b) {
  SOFTAO_LANES a.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return a;
}
inline vfloat max(vfloat a, vfloat b) {
  SOFTAO_LANES a.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
  return a;
}
// a * b + c with one rounding (fmaf; glibc uses the FMA instruction where the CPU has it).
inline vfloat fma(vfloat a, vfloat b, vfloat c) {
  SOFTAO_LANES a.v[i] = std::fma(a.v[i], b.v[i], c.v[i]);
  return a;
}
inline vfloat sqrt(vfloat a) {
  SOFTAO_LANES a.v[i] = std::sqrt(a.v[i]);
  return a;
}
inline vfloat abs(vfloat a) {
  SOFTAO_LANES a.v[i] = std::fabs(a.v[i]);
  return a;
}
// Rounds to nearest, ties to even (the default MXCSR mode), as vroundps / vcvtps2dq do.
inline vfloat round(vfloat a) {
  SOFTAO_LANES a.v[i] = std::nearbyint(a.v[i]);
  return a;
}
inline vfloat floor(vfloat a) {
  SOFTAO_LANES a.v[i] = std::floor(a.v[i]);
  return a;
}

inline vmask operator<(vfloat a, vfloat b) {
  vmask r;
  SOFTAO_LANES r.v[i] = a.v[i] < b.v[i];
  return r;
}
inline vmask operator<=(vfloat a, vfloat b) {
  vmask r;
  SOFTAO_LANES r.v[i] = a.v[i] <= b.v[i];
  return r;
}
inline vmask operator>(vfloat a, vfloat b) {
  vmask r;
  SOFTAO_LANES r.v[i] = a.v[i] > b.v[i];
  return r;
}
inline vmask operator>=(vfloat a, vfloat b) {
  vmask r;
  SOFTAO_LANES r.v[i] = a.v[i] >= b.v[i];
  return r;
}
inline vmask operator==(vfloat a, vfloat b) {
  vmask r;
  SOFTAO_LANES r.v[i] = a.v[i] == b.v[i];
  return r;
}
inline vmask is_finite(vfloat a) {
  vmask r;
  SOFTAO_LANES r.v[i] = std::isfinite(a.v[i]);
  return r;
}

inline vmask operator&(vmask a, vmask b) {
  SOFTAO_LANES a.v[i] = a.v[i] && b.v[i];
  return a;
}
inline vmask operator|(vmask a, vmask b) {
  SOFTAO_LANES a.v[i] = a.v[i] || b.v[i];
  return a;
}
inline vmask operator!(vmask a) {
  SOFTAO_LANES a.v[i] = !a.v[i];
  return a;
}
inline vmask andnot(vmask a, vmask b) {
  SOFTAO_LANES a.v[i] = !a.v[i] && b.v[i];
  return a;
}  // ~a & b
inline vmask mask_first(int n) {
  vmask r;
  SOFTAO_LANES r.v[i] = i < n;
  return r;
}  // lanes [0, n)
inline int bits(vmask a) {
  int r = 0;
  SOFTAO_LANES r |= a.v[i] ? (1 << i) : 0;
  return r;
}
inline bool any(vmask a) {
  return bits(a) != 0;
}
inline bool all(vmask a) {
  return bits(a) == 0xFF;
}

inline vfloat select(vmask m, vfloat a, vfloat b) {
  SOFTAO_LANES b.v[i] = m.v[i] ? a.v[i] : b.v[i];
  return b;
}
inline vint select(vmask m, vint a, vint b) {
  SOFTAO_LANES b.v[i] = m.v[i] ? a.v[i] : b.v[i];
  return b;
}

inline vint operator+(vint a, vint b) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) +
                                                  static_cast<std::uint32_t>(b.v[i]));
  return a;
}
inline vint operator-(vint a, vint b) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) -
                                                  static_cast<std::uint32_t>(b.v[i]));
  return a;
}
inline vint operator*(vint a, vint b) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) *
                                                  static_cast<std::uint32_t>(b.v[i]));
  return a;
}
inline vint operator&(vint a, vint b) {
  SOFTAO_LANES a.v[i] &= b.v[i];
  return a;
}
inline vint operator|(vint a, vint b) {
  SOFTAO_LANES a.v[i] |= b.v[i];
  return a;
}
inline vint operator^(vint a, vint b) {
  SOFTAO_LANES a.v[i] ^= b.v[i];
  return a;
}
inline vint shr_logical(vint a, int n) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) >> n);
  return a;
}
inline vint shr_arith(vint a, int n) {  // sign-filling, as vpsrad does
  SOFTAO_LANES a.v[i] = a.v[i] >> n;
  return a;
}
inline vint shl(vint a, int n) {
  SOFTAO_LANES a.v[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v[i]) << n);
  return a;
}
inline vint min_i(vint a, vint b) {
  SOFTAO_LANES a.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return a;
}
inline vint max_i(vint a, vint b) {
  SOFTAO_LANES a.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
  return a;
}
inline vmask operator>(vint a, vint b) {
  vmask r;
  SOFTAO_LANES r.v[i] = a.v[i] > b.v[i];
  return r;
}
inline vmask operator<(vint a, vint b) {
  vmask r;
  SOFTAO_LANES r.v[i] = a.v[i] < b.v[i];
  return r;
}
inline vmask operator==(vint a, vint b) {
  vmask r;
  SOFTAO_LANES r.v[i] = a.v[i] == b.v[i];
  return r;
}
inline vmask ge_zero(vint a) {
  vmask r;
  SOFTAO_LANES r.v[i] = a.v[i] >= 0;
  return r;
}

inline vfloat to_float(vint a) {
  vfloat r;
  SOFTAO_LANES r.v[i] = static_cast<float>(a.v[i]);
  return r;
}
// Truncating conversion; lanes must be in int32 range (callers clamp first).
inline vint to_int_trunc(vfloat a) {
  vint r;
  SOFTAO_LANES r.v[i] = static_cast<std::int32_t>(a.v[i]);
  return r;
}
inline vfloat bitcast_f(vint a) {
  vfloat r;
  std::memcpy(r.v, a.v, sizeof r.v);
  return r;
}
inline vint bitcast_i(vfloat a) {
  vint r;
  std::memcpy(r.v, a.v, sizeof r.v);
  return r;
}

// A store that need not keep the line in cache (a plain store here); `p` is 16-byte aligned.
inline void stream(float* p, vfloat a) {
  store(p, a);
}
inline void stream_aligned(float* p, vfloat a) {
  store(p, a);
}
// Orders earlier stream() stores before later stores.
inline void stream_fence() {}
// Lanes [a, b] split by parity: even = a0 a2 ... b(n-2), odd = a1 a3 ... b(n-1).
inline void deinterleave(vfloat a, vfloat b, vfloat& even, vfloat& odd) {
  for (std::size_t i = 0; i < kLanes / 2; ++i) {
    even.v[i] = a.v[2 * i];
    odd.v[i] = a.v[2 * i + 1];
    even.v[kLanes / 2 + i] = b.v[2 * i];
    odd.v[kLanes / 2 + i] = b.v[2 * i + 1];
  }
}
// kLanes (x, y, z) triples from the 3 * kLanes floats at p, split into three vectors.
inline void load_xyz(const float* p, int count, vfloat& x, vfloat& y, vfloat& z) {
  SOFTAO_LANES {
    x.v[i] = y.v[i] = z.v[i] = 0.0f;
    if (i < count) {
      const float* triple = p + std::ptrdiff_t{3} * i;
      x.v[i] = triple[0];
      y.v[i] = triple[1];
      z.v[i] = triple[2];
    }
  }
}
inline vfloat gather(const float* base, vint idx, vmask active) {
  vfloat r;
  SOFTAO_LANES r.v[i] = active.v[i] ? base[idx.v[i]] : 0.0f;
  return r;
}
inline vint gather_i(const std::int32_t* base, vint idx, vmask active) {
  vint r;
  SOFTAO_LANES r.v[i] = active.v[i] ? base[idx.v[i]] : 0;
  return r;
}
// Records [0, count) of 8 floats at p, record i from lane i of f[0..7].
inline void store_records8(float* p, const vfloat (&f)[8], int count) {
  SOFTAO_LANES {
    if (i >= count) break;
    for (int k = 0; k < 8; ++k) p[std::ptrdiff_t{8} * i + k] = f[k].v[i];
  }
}
// Floats 0-3 at base + stride · idx[i] into lane i of f0-f3.
inline void load_records4(const float* base, int stride, vint idx, vfloat& f0, vfloat& f1,
                          vfloat& f2, vfloat& f3) {
  SOFTAO_LANES {
    const float* r = base + std::ptrdiff_t{stride} * idx.v[i];
    f0.v[i] = r[0];
    f1.v[i] = r[1];
    f2.v[i] = r[2];
    f3.v[i] = r[3];
  }
}
inline float lane(vfloat a, int i) {
  return a.v[i];
}
inline std::int32_t lane(vint a, int i) {
  return a.v[i];
}

// ---- additions for the raster resolve and the shading pass --------------------------------

// The low 16 bits of lanes [0, n) to p[0], ..., p[n - 1]; p[n..7] are not touched.
inline void store_u16_first(std::uint16_t* p, vint a, int n) {
  for (int i = 0; i < n && i < 8; ++i) p[i] = static_cast<std::uint16_t>(a.v[i]);
}
// The smallest lane (lanes must not be NaN; the sign of a zero result may differ by path).
inline float reduce_min(vfloat a) {
  float r = a.v[0];
  for (int i = 1; i < 8; ++i) r = a.v[i] < r ? a.v[i] : r;
  return r;
}
// The low three bytes of lanes [0, n) to p[0 .. 3n): packed r | g << 8 | b << 16 pixels as RGB.
inline void store_rgb24_first(std::uint8_t* p, vint a, int n) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(n) && i < 8; ++i) {
    p[3 * i] = static_cast<std::uint8_t>(a.v[i]);
    p[3 * i + 1] = static_cast<std::uint8_t>(a.v[i] >> 8);
    p[3 * i + 2] = static_cast<std::uint8_t>(a.v[i] >> 16);
  }
}
// The first lane, as a scalar.
inline std::int32_t first_lane(vint a) {
  return a.v[0];
}
// Tile rows in vectors: kLanes / 8 rows of 8 floats, row r at p + r * stride (here one row).
inline vfloat load_rows8(const float* p, std::size_t /*stride*/) {
  return load(p);
}
// Writes the lanes of `a` selected by `m` into kLanes / 8 rows of 8 floats at p + r * stride;
// the others keep their values.
inline void merge_rows8(float* p, std::size_t /*stride*/, vmask m, vfloat a) {
  store(p, select(m, a, load(p)));
}
// The same, named for rows that are not loaded again while they are being drawn (the ids).
inline void store_rows8(float* p, std::size_t stride, vmask m, vfloat a) {
  merge_rows8(p, stride, m, a);
}

// ---- doubles: the lanes of a vfloat in double precision (the face normals) ----
struct vdouble {
  double v[8];
};
struct vdmask {
  bool v[8];
};
inline vdouble splat_d(double a) {
  vdouble r;
  SOFTAO_LANES r.v[i] = a;
  return r;
}
inline vdouble to_double(vfloat a) {
  vdouble r;
  SOFTAO_LANES r.v[i] = static_cast<double>(a.v[i]);
  return r;
}
inline vfloat to_float(vdouble a) {
  vfloat r;
  SOFTAO_LANES r.v[i] = static_cast<float>(a.v[i]);
  return r;
}
inline vdouble operator+(vdouble a, vdouble b) {
  vdouble r;
  SOFTAO_LANES r.v[i] = a.v[i] + b.v[i];
  return r;
}
inline vdouble operator-(vdouble a, vdouble b) {
  vdouble r;
  SOFTAO_LANES r.v[i] = a.v[i] - b.v[i];
  return r;
}
inline vdouble operator*(vdouble a, vdouble b) {
  vdouble r;
  SOFTAO_LANES r.v[i] = a.v[i] * b.v[i];
  return r;
}
inline vdouble operator/(vdouble a, vdouble b) {
  vdouble r;
  SOFTAO_LANES r.v[i] = a.v[i] / b.v[i];
  return r;
}
inline vdouble operator-(vdouble a) {
  vdouble r;
  SOFTAO_LANES r.v[i] = -a.v[i];
  return r;
}
inline vdouble abs(vdouble a) {
  vdouble r;
  SOFTAO_LANES r.v[i] = std::fabs(a.v[i]);
  return r;
}
inline vdmask operator>(vdouble a, vdouble b) {
  vdmask r;
  SOFTAO_LANES r.v[i] = a.v[i] > b.v[i];
  return r;
}
inline vdmask is_finite(vdouble a) {
  vdmask r;
  SOFTAO_LANES r.v[i] = std::fabs(a.v[i]) < __builtin_inf();
  return r;
}
inline vdmask operator&(vdmask a, vdmask b) {
  vdmask r;
  SOFTAO_LANES r.v[i] = a.v[i] && b.v[i];
  return r;
}
inline vdouble select(vdmask m, vdouble a, vdouble b) {
  vdouble r;
  SOFTAO_LANES r.v[i] = m.v[i] ? a.v[i] : b.v[i];
  return r;
}

#undef SOFTAO_LANES

}  // namespace softao::simd_scalar
