// softao — Blinn-Phong shading of 8 pixels at a time, written once against the 8-lane wrapper.
// Included from shade_scalar.cpp and shade_avx2.cpp inside
//   namespace softao::shade_<path> { using namespace simd_<path>; ... }
// colour = base * (ambient * k_A + light_color * max(n.l, 0)) + light_color * specular_term,
// specular_term = specular * max(n.h, 0)^shininess where n.l > 0, h = normalize(l + v);
// 8-bit sRGB through a table indexed by round(clamp(colour, 0, 1) * 4096).

#include "normal_code.inl"

namespace {

using shade_detail::KernelParams;

// 2^y for y in [-126, 126] (clamped), from +, *, round and exponent bits (Cephes exp2f
// polynomial, relative error ~2e-7).
inline vfloat exp2_clamped(vfloat y) {
  y = min(max(y, splat(-126.0f)), splat(126.0f));
  const vfloat n = round(y);
  const vfloat f = y - n;  // in [-0.5, 0.5]
  vfloat poly = splat(1.535336188319500e-4f);
  poly = poly * f + splat(1.339887440266574e-3f);
  poly = poly * f + splat(9.618437357674640e-3f);
  poly = poly * f + splat(5.550332471162809e-2f);
  poly = poly * f + splat(2.402264791363012e-1f);
  poly = poly * f + splat(6.931472028550421e-1f);
  poly = poly * f + splat(1.0f);
  return poly * bitcast_f(shl(to_int_trunc(n) + splat_i(127), 23));
}

// log2(x) for normal positive x (Cephes logf polynomial, mantissa in [sqrt(1/2), sqrt(2))).
inline vfloat log2_positive(vfloat x) {
  const vint bits = bitcast_i(x);
  vint exponent = shr_logical(bits, 23) - splat_i(127);
  vfloat m = bitcast_f((bits & splat_i(0x007FFFFF)) | splat_i(0x3F800000));  // [1, 2)
  const vmask high = m > splat(1.41421356f);
  m = select(high, m * splat(0.5f), m);
  exponent = select(high, exponent + splat_i(1), exponent);
  const vfloat t = m - splat(1.0f);
  const vfloat t2 = t * t;
  vfloat poly = splat(7.0376836292e-2f);
  poly = poly * t + splat(-1.1514610310e-1f);
  poly = poly * t + splat(1.1676998740e-1f);
  poly = poly * t + splat(-1.2420140846e-1f);
  poly = poly * t + splat(1.4249322787e-1f);
  poly = poly * t + splat(-1.6668057665e-1f);
  poly = poly * t + splat(2.0000714765e-1f);
  poly = poly * t + splat(-2.4999993993e-1f);
  poly = poly * t + splat(3.3333331174e-1f);
  const vfloat ln_m = t + (poly * t * t2 - splat(0.5f) * t2);
  return ln_m * splat(1.44269504088896341f) + to_float(exponent);
}

// x^shininess for x in [0, 1]: repeated squaring for integer exponents (the default 32 is five
// squarings), exp2(s log2 x) otherwise; 0^s = 0 for s > 0, x^0 = 1.
inline vfloat power(const KernelParams& p, vfloat x) {
  if (p.shininess_integer >= 0) {
    vfloat result = splat(1.0f);
    vfloat square = x;
    for (int e = p.shininess_integer; e != 0; e >>= 1) {
      if (e & 1) result = result * square;
      if (e > 1) square = square * square;
    }
    return result;
  }
  const vmask normal = x >= splat(1.17549435e-38f);
  const vfloat safe = select(normal, x, splat(1.0f));
  return select(normal, exp2_clamped(splat(p.shininess) * log2_positive(safe)), splat(0.0f));
}

// Table index for a linear channel value: round(clamp(c, 0, 1) * 4096); NaN -> 0.
inline vint srgb_index(vfloat c) {
  const vfloat clamped = min(max(c, splat(0.0f)), splat(1.0f));  // max(NaN, 0) = 0
  return to_int_trunc(clamped * splat(static_cast<float>(shade_detail::kSrgbTableSize)) +
                      splat(0.5f));
}

// The inputs of one group of 8 pixels, read straight from the G-buffer or from a padded copy.
struct GroupInput {
  const std::uint32_t* normal;  // codes
  const float* ao;              // may be null
  const std::uint16_t* material;
};

// Base colours of 8 pixels (0 where unlit). Material regions are large, so when all 8 pixels
// share one material its colour is read once instead of gathered.
inline void base_colours(const KernelParams& p, vint material, vmask lit, vfloat base[3]) {
  const std::int32_t first = first_lane(material);
  if (all(lit & (material == splat_i(first)))) {
    base[0] = splat(p.base_r[first]);
    base[1] = splat(p.base_g[first]);
    base[2] = splat(p.base_b[first]);
    return;
  }
  const vint id = select(lit, material, splat_i(0));
  base[0] = gather(p.base_r, id, lit);
  base[1] = gather(p.base_g, id, lit);
  base[2] = gather(p.base_b, id, lit);
}

// Packed r | g << 8 | b << 16 sRGB of 8 pixels starting at column x0.
inline vint shade_group(const KernelParams& p, const GroupInput& in, int x0, float ray_y) {
  const vint material = load_u16(in.material);
  const vmask lit = material < splat_i(p.material_count);
  vfloat nx, ny, nz;
  decode_normals(load_i(reinterpret_cast<const std::int32_t*>(in.normal)), nx, ny, nz);
  const vfloat lx = splat(p.light[0]), ly = splat(p.light[1]), lz = splat(p.light[2]);

  // The view vector v = -normalize(ray), then the half vector's direction l + v.
  const vfloat rx =
      ((iota_f() + splat(static_cast<float>(x0) + 0.5f)) * splat(p.inv_w) - splat(1.0f)) *
      splat(p.sx);
  const vfloat ry = splat(ray_y);
  const vfloat inv_len = splat(1.0f) / sqrt(rx * rx + ry * ry + splat(1.0f));
  const vfloat hx = lx - rx * inv_len, hy = ly - ry * inv_len, hz = lz + inv_len;
  const vfloat n_dot_h =
      (nx * hx + ny * hy + nz * hz) / sqrt(hx * hx + hy * hy + hz * hz);  // 0/0 -> NaN -> 0
  const vfloat diffuse = max(nx * lx + ny * ly + nz * lz, splat(0.0f));
  const vfloat highlight = splat(p.specular) * power(p, max(n_dot_h, splat(0.0f)));
  const vfloat specular = select(diffuse > splat(0.0f), highlight, splat(0.0f));
  const vfloat k_a = in.ao ? load(in.ao) : splat(1.0f);

  vfloat base[3];
  base_colours(p, material, lit, base);
  vint packed = splat_i(0);
  for (int channel = 0; channel < 3; ++channel) {
    const vfloat light_color = splat(p.light_color[channel]);
    const vfloat colour =
        base[channel] * (splat(p.ambient[channel]) * k_a + light_color * diffuse) +
        light_color * specular;
    const vint encoded = gather_i(p.srgb, srgb_index(colour), mask_first(kLanes));
    packed = packed | shl(encoded, 8 * channel);
  }
  return select(lit, packed, splat_i(p.background));
}

void write_pixels(std::uint8_t* row, int x0, int count, vint packed) {
  store_rgb24_first(row + 3 * x0, packed, count);
}

}  // namespace

void shade_rows(const KernelParams& p, int y_begin, int y_end) {
  const auto width = static_cast<std::size_t>(p.width);
  for (int y = y_begin; y < y_end; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * width;
    const float ray_y = (1.0f - (static_cast<float>(y) + 0.5f) * p.inv_h) * p.sy;
    std::uint8_t* out_row = p.out + static_cast<std::size_t>(y) * p.out_stride;
    for (int x0 = 0; x0 < p.width; x0 += kLanes) {
      const std::size_t i = row + static_cast<std::size_t>(x0);
      const int count = p.width - x0 < kLanes ? p.width - x0 : kLanes;
      if (count == kLanes) {
        const GroupInput in{p.normal + i, p.ao ? p.ao + i : nullptr, p.material + i};
        write_pixels(out_row, x0, count, shade_group(p, in, x0, ray_y));
        continue;
      }
      // The row's last, partial group: padded copies, the padding is background.
      std::uint32_t normal[kLanes];
      float ao[kLanes] = {};
      std::uint16_t material[kLanes];
      for (int k = 0; k < kLanes; ++k) {
        normal[k] = kNoNormal;
        material[k] = 0xFFFF;
      }
      const auto bytes = static_cast<std::size_t>(count) * sizeof(float);
      std::memcpy(normal, p.normal + i, bytes);
      if (p.ao) std::memcpy(ao, p.ao + i, bytes);
      std::memcpy(material, p.material + i,
                  static_cast<std::size_t>(count) * sizeof(std::uint16_t));
      const GroupInput in{normal, p.ao ? ao : nullptr, material};
      write_pixels(out_row, x0, count, shade_group(p, in, x0, ray_y));
    }
  }
}
