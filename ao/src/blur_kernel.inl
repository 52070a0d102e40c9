// softao — separable Gaussian / bilateral blur of the AO term, written once against the 8-lane
// wrapper. Included from blur_scalar.cpp and blur_avx2.cpp inside
//   namespace softao::blur_<path> { using namespace simd_<path>; ... }
// Weight of the tap at offset i with depth z_i around a centre of depth z_c:
//   spatial[|i|] * exp(-sharpness * ((z_i - z_c) / z_c)^2)
// Background and off-image taps weigh 0; background centres pass through untouched.

namespace {

using blur_detail::KernelParams;

inline m8 is_foreground(f32x8 depth) {
  return is_finite(depth) & (depth > splat(0.0f));
}

// Eight floats row[start .. start+7]; lanes outside [0, width) read as 0 (= background depth).
inline f32x8 load_span(const float* row, int start, int width) {
  if (start >= 0 && start + kLanes <= width) return load(row + start);
  const i32x8 index = iota_i() + splat_i(start);
  const m8 inside = ge_zero(index) & (index < splat_i(width));
  return gather(row, index, inside);
}

// exp(x) for x <= 0 from +, *, round and exponent bits only (Cephes expf polynomial, relative
// error ~2e-7), so both SIMD paths round identically; exp(0) is exactly 1.
inline f32x8 exp_non_positive(f32x8 x) {
  x = max(x, splat(-87.0f));  // below that the result is a denormal, flushed anyway
  const f32x8 n = round(x * splat(1.44269504088896341f));
  const f32x8 r = (x - n * splat(0.693359375f)) - n * splat(-2.12194440e-4f);
  f32x8 poly = splat(1.9875691500e-4f);
  poly = poly * r + splat(1.3981999507e-3f);
  poly = poly * r + splat(8.3334519073e-3f);
  poly = poly * r + splat(4.1665795894e-2f);
  poly = poly * r + splat(1.6666665459e-1f);
  poly = poly * r + splat(5.0000001201e-1f);
  const f32x8 e = (poly * (r * r) + r) + splat(1.0f);
  const f32x8 two_to_n = bitcast_f(shl(to_int_trunc(n) + splat_i(127), 23));
  return e * two_to_n;
}

// Accumulates one tap (ao and depth of the tap for all lanes).
struct Accumulator {
  f32x8 sum;
  f32x8 weight_sum;
};

inline void add_tap(const KernelParams& p, Accumulator& acc, f32x8 centre_depth, f32x8 depth_scale,
                    float spatial, f32x8 tap_ao, f32x8 tap_depth) {
  const m8 valid = is_foreground(tap_depth);
  f32x8 weight = splat(spatial);
  if (p.sharpness > 0.0f) {
    const f32x8 dz = tap_depth - centre_depth;
    weight = weight * exp_non_positive(splat(0.0f) - dz * dz * depth_scale);
  }
  weight = select(valid, weight, splat(0.0f));
  acc.sum = acc.sum + select(valid, weight * tap_ao, splat(0.0f));
  acc.weight_sum = acc.weight_sum + weight;
}

// The centre tap and the depth scale sharpness / z_c^2 for a group.
struct Centre {
  m8 foreground;
  f32x8 depth;
  f32x8 depth_scale;
  f32x8 ao;
};

inline Centre load_centre(const KernelParams& p, const float* in_row, const float* depth_row,
                          int x0) {
  Centre c;
  const f32x8 depth = load_span(depth_row, x0, p.width);
  c.foreground = is_foreground(depth);
  c.depth = select(c.foreground, depth, splat(1.0f));
  c.depth_scale = splat(p.sharpness) / (c.depth * c.depth);
  c.ao = load_span(in_row, x0, p.width);
  return c;
}

inline void store_group(float* out_row, int x0, int width, const Centre& c,
                        const Accumulator& acc) {
  const f32x8 blurred = select(c.foreground, acc.sum / acc.weight_sum, c.ao);
  const int count = width - x0 < kLanes ? width - x0 : kLanes;
  if (count == kLanes) {
    store(out_row + x0, blurred);
  } else {
    store_masked(out_row + x0, mask_first(count), blurred);
  }
}

}  // namespace

void blur_row_x(const KernelParams& p, const float* in, float* out, int y) {
  const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  const float* in_row = in + row;
  const float* depth_row = p.depth + row;
  for (int x0 = 0; x0 < p.width; x0 += kLanes) {
    const Centre c = load_centre(p, in_row, depth_row, x0);
    Accumulator acc{c.ao, splat(1.0f)};  // centre weight 1 (spatial 1, depth term 1)
    if (any(c.foreground)) {
      for (int i = 1; i <= p.radius; ++i) {
        for (int sign = -1; sign <= 1; sign += 2) {
          const int offset = sign * i;
          add_tap(p, acc, c.depth, c.depth_scale, p.spatial[i],
                  load_span(in_row, x0 + offset, p.width),
                  load_span(depth_row, x0 + offset, p.width));
        }
      }
    }
    store_group(out + row, x0, p.width, c, acc);
  }
}

void blur_row_y(const KernelParams& p, const float* in, float* out, int y) {
  const auto width = static_cast<std::size_t>(p.width);
  const std::size_t row = static_cast<std::size_t>(y) * width;
  for (int x0 = 0; x0 < p.width; x0 += kLanes) {
    const Centre c = load_centre(p, in + row, p.depth + row, x0);
    Accumulator acc{c.ao, splat(1.0f)};
    if (any(c.foreground)) {
      for (int i = 1; i <= p.radius; ++i) {
        for (int sign = -1; sign <= 1; sign += 2) {
          const int offset = sign * i;
          const int tap_y = y + offset;
          if (tap_y < 0 || tap_y >= p.height) continue;  // off-image rows weigh 0 for all lanes
          const std::size_t tap_row = static_cast<std::size_t>(tap_y) * width;
          add_tap(p, acc, c.depth, c.depth_scale, p.spatial[i],
                  load_span(in + tap_row, x0, p.width), load_span(p.depth + tap_row, x0, p.width));
        }
      }
    }
    store_group(out + row, x0, p.width, c, acc);
  }
}
