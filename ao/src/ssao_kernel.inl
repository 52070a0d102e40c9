// softao — normal-oriented hemisphere SSAO (Crytek / Mittring, refined by Chapman), written once
// against the 8-lane wrapper. Included from ssao_scalar.cpp and ssao_avx2.cpp inside
//   namespace softao::ssao_<path> { using namespace simd_<path>; ... }
// Eight horizontally adjacent pixels per group; per-lane decisions are masks and selects.

#include "normal_code.inl"

namespace {

using ssao_detail::KernelParams;

inline vfloat load_group(const float* row, int x0, int count) {
  if (count == kLanes) return load(row + x0);
  return gather(row + x0, iota_i(), mask_first(count));
}

inline vmask is_foreground(vfloat depth) {
  return is_finite(depth) & (depth > splat(0.0f));
}

inline vfloat clamp01(vfloat v) {
  return min(max(v, splat(0.0f)), splat(1.0f));
}

// Per-pixel frame: P, the tangent basis (T, B, N) and the depth-comparison bias slope.
struct PixelGroup {
  vmask active;
  vfloat depth;
  vfloat px, py, pz;
  vfloat tx, ty, tz, bx, by, bz, nx, ny, nz;
  vfloat bias_per_depth;  // slope part of the bias per unit of sample depth
};

inline PixelGroup setup_group(const KernelParams& p, int x0, int y, int count, vfloat depth) {
  PixelGroup g;
  const vfloat zero = splat(0.0f);
  const vfloat one = splat(1.0f);
  g.active = is_foreground(depth);
  g.depth = select(g.active, depth, one);
  const vfloat centre_x = iota_f() + splat(static_cast<float>(x0) + 0.5f);
  const vfloat centre_y = splat(static_cast<float>(y) + 0.5f);
  const vfloat rx = (centre_x * splat(p.two_over_width) - one) * splat(p.tan_half_fov_x);
  const vfloat ry = (one - centre_y * splat(p.two_over_height)) * splat(p.tan_half_fov_y);
  g.px = rx * g.depth;
  g.py = ry * g.depth;
  g.pz = zero - g.depth;

  const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  vfloat nx, ny, nz;
  decode_normals(load_normal_codes(p.normal + row + x0, count), nx, ny, nz);
  const vfloat n_dot_r = nx * rx + ny * ry - nz;  // eye ray r = (rx, ry, -1)
  const vmask facing_away = n_dot_r > zero;       // turn the normal towards the eye
  g.nx = select(facing_away, zero - nx, nx);
  g.ny = select(facing_away, zero - ny, ny);
  g.nz = select(facing_away, zero - nz, nz);

  // Gram-Schmidt: the tile's rotation vector v = (c, s, 0) minus its part along N. When v is
  // (nearly) parallel to N, its perpendicular (-s, c, 0) is used instead.
  const int tile_row = y & (noise::kTileSize - 1);
  const vfloat c = load(p.noise_cos[tile_row]);
  const vfloat s = load(p.noise_sin[tile_row]);
  const vfloat v_dot_n = c * g.nx + s * g.ny;
  vfloat tx = c - g.nx * v_dot_n;
  vfloat ty = s - g.ny * v_dot_n;
  vfloat tz = zero - g.nz * v_dot_n;
  const vfloat t_squared = tx * tx + ty * ty + tz * tz;
  const vmask degenerate = t_squared < splat(1e-4f);
  const vfloat w_dot_n = g.ny * c - g.nx * s;  // w = (-s, c, 0)
  tx = select(degenerate, (zero - s) - g.nx * w_dot_n, tx);
  ty = select(degenerate, c - g.ny * w_dot_n, ty);
  tz = select(degenerate, zero - g.nz * w_dot_n, tz);
  const vfloat inv_t = one / sqrt(max(tx * tx + ty * ty + tz * tz, splat(1e-30f)));
  g.tx = tx * inv_t;
  g.ty = ty * inv_t;
  g.tz = tz * inv_t;
  g.bx = g.ny * g.tz - g.nz * g.ty;  // B = N x T
  g.by = g.nz * g.tx - g.nx * g.tz;
  g.bz = g.nx * g.ty - g.ny * g.tx;

  // Slope-scaled bias: snapping a sample to its pixel centre moves it up to ~0.7 px across the
  // surface, which changes the surface depth by pixel_size * tan(theta), theta the angle between
  // the normal and the eye ray (cos clamped at 0.1, about 84 degrees).
  const vfloat r_length = sqrt(rx * rx + ry * ry + one);
  const vfloat cos_theta = max(abs(n_dot_r) / r_length, splat(0.1f));
  const vfloat tan_theta = sqrt(max(one - cos_theta * cos_theta, zero)) / cos_theta;
  g.bias_per_depth = splat(p.slope_bias * p.pixel_size_at_depth1) * tan_theta;
  return g;
}

inline vfloat ssao_group(const KernelParams& p, const PixelGroup& g) {
  const vfloat zero = splat(0.0f);
  const vfloat one = splat(1.0f);
  const vfloat radius = splat(p.radius);
  const vfloat max_x = splat(static_cast<float>(p.width - 1));
  const vfloat max_y = splat(static_cast<float>(p.height - 1));
  const vfloat width = splat(static_cast<float>(p.width));
  const vfloat height = splat(static_cast<float>(p.height));
  const vint stride = splat_i(p.width);
  vfloat occlusion = zero;
  for (int i = 0; i < p.samples; ++i) {
    // S = P + R (T k.x + B k.y + N k.z)
    const vfloat kx = splat(p.kernel_x[i] * p.radius);
    const vfloat ky = splat(p.kernel_y[i] * p.radius);
    const vfloat kz = splat(p.kernel_z[i] * p.radius);
    const vfloat sx = g.px + g.tx * kx + g.bx * ky + g.nx * kz;
    const vfloat sy = g.py + g.ty * kx + g.by * ky + g.ny * kz;
    const vfloat sample_depth = zero - (g.pz + g.tz * kx + g.bz * ky + g.nz * kz);
    // Project S to the image; samples behind the eye or off screen count as open.
    const vmask in_front = sample_depth > splat(1e-6f);
    const vfloat safe_depth = select(in_front, sample_depth, one);
    const vfloat ndc_x = sx / (safe_depth * splat(p.tan_half_fov_x));
    const vfloat ndc_y = sy / (safe_depth * splat(p.tan_half_fov_y));
    const vfloat image_x = (ndc_x + one) * splat(p.half_width);
    const vfloat image_y = (one - ndc_y) * splat(p.half_height);
    const vmask valid = g.active & in_front & (image_x >= zero) & (image_y >= zero) &
                        (image_x < width) & (image_y < height);
    if (!any(valid)) continue;
    const vfloat qx = floor(min(max(image_x, zero), max_x));
    const vfloat qy = floor(min(max(image_y, zero), max_y));
    const vint index = to_int_trunc(qy) * stride + to_int_trunc(qx);
    const vfloat buffer_depth = gather(p.depth, index, valid);
    const vfloat bias = splat(p.constant_bias) + g.bias_per_depth * safe_depth;
    // Occluded: the visible surface there is in front of the sample point.
    const vmask occluded = valid & is_foreground(buffer_depth) & (buffer_depth < safe_depth - bias);
    // Range check: occluders much farther than R from P in depth fade out.
    const vfloat range = clamp01(radius / abs(g.depth - buffer_depth));
    const vfloat weight = range * range * (splat(3.0f) - splat(2.0f) * range);  // smoothstep
    occlusion = occlusion + select(occluded, weight, zero);
  }
  const vfloat k_a = clamp01(one - splat(p.scale) * occlusion);
  return select(g.active, k_a, one);
}

}  // namespace

void ssao_row(const KernelParams& p, int y, float* out_row) {
  const float* depth_row =
      p.depth + static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  for (int x0 = 0; x0 < p.width; x0 += kLanes) {
    const int count = p.width - x0 < kLanes ? p.width - x0 : kLanes;
    const vfloat depth = load_group(depth_row, x0, count);
    vfloat k_a = splat(1.0f);
    if (any(is_foreground(depth))) {  // all-background groups cost nothing
      k_a = ssao_group(p, setup_group(p, x0, y, count, depth));
    }
    if (count == kLanes) {
      store(out_row + x0, k_a);
    } else {
      store_masked(out_row + x0, mask_first(count), k_a);
    }
  }
}
