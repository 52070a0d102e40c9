// softao — the G-buffer's packed unit normals (softao/gbuffer.hpp, "Normal codes"), written once
// against the 8-lane wrapper. Included inside a kernel namespace after `using namespace
// simd_<path>;`, so every path (and the public scalar functions in normal_code.cpp, which include
// it with the scalar wrapper) encodes and decodes with the same operations in the same order and
// gets the same bits.
//
// The code is the octahedral projection (Cigolle et al. 2014, "oct32"): n / (|x| + |y| + |z|)
// onto the octahedron, the lower half folded over the upper, then u and v as signed 16-bit
// fixed point in [-32767, 32767] (u in the low half-word). kNoNormal, u = v = -32768, never
// comes out of the encoder: it marks background and decodes to (0, 0, 0). Needs
// <softao/gbuffer.hpp>.

namespace {

inline constexpr float kNormalCodeScale = 32767.0f;
inline constexpr float kNormalCodeInverseScale = 1.0f / 32767.0f;

// Codes of the octahedron points (u, v) (|u| + |v| <= 1), of the lower hemisphere where `lower`.
inline vint encode_octahedron(vfloat u, vfloat v, vmask lower) {
  const vfloat zero = splat(0.0f), one = splat(1.0f), minus_one = splat(-1.0f);
  // The lower hemisphere folds across the diagonals: (1 - |v|, 1 - |u|) with u's and v's signs
  // (+ for 0, so -0 and +0 fold alike).
  const vfloat folded_u = (one - abs(v)) * select(u >= zero, one, minus_one);
  const vfloat folded_v = (one - abs(u)) * select(v >= zero, one, minus_one);
  u = select(lower, folded_u, u);
  v = select(lower, folded_v, v);
  // |u|, |v| <= 1, so the rounded products lie in [-32767, 32767].
  const vint qu = to_int_trunc(round(u * splat(kNormalCodeScale)));
  const vint qv = to_int_trunc(round(v * splat(kNormalCodeScale)));
  return (qu & splat_i(0xFFFF)) | shl(qv, 16);
}

// Codes of unit normals (x, y, z). A zero or non-finite normal gives (0, 0, 1)'s code: the
// callers pass unit normals, and a defined code keeps any input from producing a background one.
inline vint encode_normals(vfloat x, vfloat y, vfloat z) {
  const vfloat zero = splat(0.0f), one = splat(1.0f);
  const vfloat l1 = (abs(x) + abs(y)) + abs(z);
  const vmask usable = (l1 > zero) & is_finite(l1);
  const vfloat safe = select(usable, l1, one);
  const vfloat u = select(usable, x / safe, zero), v = select(usable, y / safe, zero);
  return encode_octahedron(u, v, usable & (z < zero));
}

// Codes of directions (x, y, z) of any length, in double: the face normals, straight from their
// cross products. The octahedral projection divides by the L1 norm anyway, so normalising first
// (a square root and a division per lane, then two float divisions) only added roundings: here u
// and v are rounded to float once. A zero or non-finite direction gives (0, 0, 1)'s code.
inline vint encode_directions(vdouble x, vdouble y, vdouble z) {
  const vdouble zero = splat_d(0.0), one = splat_d(1.0);
  const vdouble l1 = (abs(x) + abs(y)) + abs(z);
  const vdmask usable = (l1 > zero) & is_finite(l1);
  const vdouble inverse = one / select(usable, l1, one);
  const vfloat u = to_float(select(usable, x * inverse, zero));
  const vfloat v = to_float(select(usable, y * inverse, zero));
  // z's side from z / l1, in [-1, 1]: z itself may be too small for a float (or flushed to zero).
  // Where z / l1 is, it lies on the equator, where both sides' codes agree to a rounding.
  const vmask lower = to_float(select(usable, z * inverse, one)) < splat(0.0f);
  return encode_octahedron(u, v, lower);
}

// The first `count` (<= kLanes) codes from p, the other lanes background, never read.
inline vint load_normal_codes(const std::uint32_t* p, int count) {
  const auto* codes = reinterpret_cast<const std::int32_t*>(p);
  if (count == kLanes) return load_i(codes);
  const vmask lanes = mask_first(count);
  return select(lanes, gather_i(codes, iota_i(), lanes),
                splat_i(static_cast<std::int32_t>(::softao::kNoNormal)));
}

// Unit normals of `code`s; (0, 0, 0) for kNoNormal.
inline void decode_normals(vint code, vfloat& x, vfloat& y, vfloat& z) {
  const vfloat zero = splat(0.0f), one = splat(1.0f);
  const vfloat u = to_float(shr_arith(shl(code, 16), 16)) * splat(kNormalCodeInverseScale);
  const vfloat v = to_float(shr_arith(code, 16)) * splat(kNormalCodeInverseScale);
  const vfloat w = (one - abs(u)) - abs(v);
  // Unfolding: where w < 0 the point moves back by -w along each axis, towards zero.
  const vfloat t = max(zero - w, zero);
  const vfloat ox = select(u >= zero, u - t, u + t);
  const vfloat oy = select(v >= zero, v - t, v + t);
  // Never a zero length: w = 0 only where |u| + |v| = 1. On the octahedron |ox| + |oy| + |w| = 1,
  // so the length is at least 1/sqrt(3).
  const vfloat inverse = one / sqrt((ox * ox + oy * oy) + w * w);
  const vmask background = code == splat_i(static_cast<std::int32_t>(::softao::kNoNormal));
  x = select(background, zero, ox * inverse);
  y = select(background, zero, oy * inverse);
  z = select(background, zero, w * inverse);
}

}  // namespace
