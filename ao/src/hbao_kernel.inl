// softao — HBAO kernel (Bavoil & Sainz 2008), written once against the 8-lane wrapper.
// Included from hbao_scalar.cpp and hbao_avx2.cpp inside
//   namespace softao::hbao_<path> { using namespace simd_<path>; ... }
// Eight horizontally adjacent pixels are marched together; every per-lane decision is a mask and
// a select, and the only branches are on whole groups (all lanes done), so both paths execute
// the same operations in the same order and give bit-identical results.

#include "normal_code.inl"

namespace {

using hbao_detail::KernelParams;

// Eight floats of `row` from x0, lanes past `count` read as 0 (background).
inline vfloat load_group(const float* row, int x0, int count) {
  if (count == kLanes) return load(row + x0);
  return gather(row + x0, iota_i(), mask_first(count));
}

inline vmask is_foreground(vfloat depth) {
  return is_finite(depth) & (depth > splat(0.0f));
}

// Per-call constants as vectors, built once per row: the march loop then reads them from
// registers (or one load) instead of re-converting and re-broadcasting params every step.
struct MarchConstants {
  const float* depth;
  vint width;
  vfloat last_column, last_row;  // clamp bounds of the snapped sample, as floats
  vfloat ray_step_x, ray_origin_x, ray_step_y, ray_origin_y;
  vfloat radius_squared, minus_inv_radius_squared;
};

inline MarchConstants make_constants(const KernelParams& p) {
  MarchConstants k;
  k.depth = p.depth;
  k.width = splat_i(p.width);
  k.last_column = splat(static_cast<float>(p.width - 1));
  k.last_row = splat(static_cast<float>(p.height - 1));
  k.ray_step_x = splat(p.ray_step_x);
  k.ray_origin_x = splat(p.ray_origin_x);
  k.ray_step_y = splat(p.ray_step_y);
  k.ray_origin_y = splat(p.ray_origin_y);
  k.radius_squared = splat(p.radius_squared);
  k.minus_inv_radius_squared = splat(-p.inv_radius_squared);
  return k;
}

// The per-pixel state that stays fixed while the directions are marched.
struct PixelGroup {
  vmask active;               // foreground with a projected radius of at least one pixel
  vfloat depth;               // z of P (linear depth)
  vfloat centre_x, centre_y;  // pixel centre, image coordinates
  vfloat px, py;              // P.x, P.y (P.z = -depth)
  vfloat minus_px, minus_py;  // -P.x, -P.y: the FMA addends of every sample's S - P
  vfloat rx, ry;              // eye ray r = P / z (r.z = -1)
  vfloat nx, ny, nz;          // face normal, turned to face the camera
  vfloat n_dot_r;             // N . r  (<= 0)
  vfloat step_count;          // n = min(steps, floor(Rpx)) as a float
  vfloat step_pixels;         // Rpx / (n + 1)
  vfloat jitter_distance;     // jitter * step_pixels: the first step's offset
  // Distance of step n, fma(n, step_pixels, jitter_distance): step s <= n exactly when its
  // distance <= this (the FMA rounds monotonically and steps are >= 0.5 px apart).
  vfloat last_distance;
  vfloat rotation_cos, rotation_sin, jitter;
};

inline PixelGroup setup_group(const KernelParams& p, int x0, int y, int count, vfloat depth) {
  PixelGroup g;
  const vmask foreground = is_foreground(depth);
  const vfloat safe_depth = select(foreground, depth, splat(1.0f));
  const vfloat radius_pixels =
      min(splat(p.radius * p.focal_pixels) / safe_depth, splat(hbao_detail::kMaxRadiusPixels));
  g.active = foreground & (radius_pixels >= splat(1.0f));
  g.depth = safe_depth;
  g.centre_x = iota_f() + splat(static_cast<float>(x0) + 0.5f);
  g.centre_y = splat(static_cast<float>(y) + 0.5f);
  // Same affine form as the samples' reconstruction, so S at P's own pixel is exactly P.
  g.rx = fma(iota_f() + splat(static_cast<float>(x0)), splat(p.ray_step_x), splat(p.ray_origin_x));
  g.ry = fma(splat(static_cast<float>(y)), splat(p.ray_step_y), splat(p.ray_origin_y));
  g.px = g.rx * safe_depth;
  g.py = g.ry * safe_depth;
  g.minus_px = splat(0.0f) - g.px;
  g.minus_py = splat(0.0f) - g.py;

  const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  vfloat nx, ny, nz;
  decode_normals(load_normal_codes(p.normal + row + x0, count), nx, ny, nz);
  // N . r with r.z = -1; a normal facing away from the eye is turned around (then the tangent
  // below always points along the march direction).
  vfloat n_dot_r = nx * g.rx + ny * g.ry - nz;
  const vmask facing_away = n_dot_r > splat(0.0f);
  const vfloat zero = splat(0.0f);
  g.nx = select(facing_away, zero - nx, nx);
  g.ny = select(facing_away, zero - ny, ny);
  g.nz = select(facing_away, zero - nz, nz);
  g.n_dot_r = select(facing_away, zero - n_dot_r, n_dot_r);

  g.step_count = min(splat(static_cast<float>(p.steps)), floor(radius_pixels));
  g.step_pixels = radius_pixels / (g.step_count + splat(1.0f));
  const int tile_row = y & (noise::kTileSize - 1);
  g.rotation_cos = load(p.noise_cos[tile_row]);
  g.rotation_sin = load(p.noise_sin[tile_row]);
  g.jitter = load(p.noise_jitter[tile_row]);
  g.jitter_distance = g.jitter * g.step_pixels;
  g.last_distance = fma(g.step_count, g.step_pixels, g.jitter_distance);
  return g;
}

// sin(h0) for h0 = min(t + bias, pi/2), t the elevation of the face tangent along the march.
// The tangent T = (N.Rv) r - (N.r) Rv is exact under perspective: it lies in the face plane
// (T.N = 0) and in the slice plane spanned by the eye ray r and its per-pixel change Rv.
inline vfloat initial_sin_horizon(const KernelParams& p, const PixelGroup& g, vfloat dir_x,
                                  vfloat dir_y) {
  const vfloat ray_step_x = dir_x * splat(p.ray_step_x);
  const vfloat ray_step_y = dir_y * splat(p.ray_step_y);
  const vfloat n_dot_step = g.nx * ray_step_x + g.ny * ray_step_y;
  const vfloat tx = n_dot_step * g.rx - g.n_dot_r * ray_step_x;
  const vfloat ty = n_dot_step * g.ry - g.n_dot_r * ray_step_y;
  const vfloat tz = splat(0.0f) - n_dot_step;  // r.z = -1, Rv.z = 0
  const vfloat txy_squared = tx * tx + ty * ty;
  const vfloat inv_length = splat(1.0f) / sqrt(max(txy_squared + tz * tz, splat(1e-30f)));
  const vfloat sin_t = tz * inv_length;
  const vfloat cos_t = sqrt(txy_squared) * inv_length;
  const vfloat sin_h = sin_t * splat(p.cos_bias) + cos_t * splat(p.sin_bias);
  const vfloat cos_h = cos_t * splat(p.cos_bias) - sin_t * splat(p.sin_bias);
  return select(cos_h < splat(0.0f), splat(1.0f), sin_h);  // t + bias past pi/2: clamp
}

// Distance in pixels along (dir_x, dir_y) from the pixel centre to the image border: samples at
// or beyond it are off screen, and so is every later one on the same ray.
inline vfloat distance_to_border(const KernelParams& p, const PixelGroup& g, vfloat dir_x,
                                 vfloat dir_y) {
  const vfloat zero = splat(0.0f), huge = splat(3.0e38f);
  const vfloat to_x =
      select(dir_x > zero, splat(static_cast<float>(p.width)) - g.centre_x, zero - g.centre_x);
  const vfloat to_y =
      select(dir_y > zero, splat(static_cast<float>(p.height)) - g.centre_y, zero - g.centre_y);
  const vfloat tx = select(dir_x == zero, huge, to_x / select(dir_x == zero, splat(1.0f), dir_x));
  const vfloat ty = select(dir_y == zero, huge, to_y / select(dir_y == zero, splat(1.0f), dir_y));
  return min(tx, ty);
}

// The march state of one direction for all lanes.
struct March {
  vfloat dir_x, dir_y;
  // Samples at distance >= limit are off screen or past the last step: the smaller of the
  // distance to the border and the float just above last_distance (positive, so +1 ulp).
  vfloat limit;
  vfloat sin_h;  // current horizon
  vfloat ao;     // attenuated horizon sum
  vmask alive;
};

inline March start_march(const KernelParams& p, const PixelGroup& g, vfloat dir_x, vfloat dir_y) {
  March m;
  m.dir_x = dir_x;
  m.dir_y = dir_y;
  m.limit = min(distance_to_border(p, g, dir_x, dir_y),
                bitcast_f(bitcast_i(g.last_distance) + splat_i(1)));
  m.sin_h = initial_sin_horizon(p, g, dir_x, dir_y);
  m.ao = splat(0.0f);
  m.alive = g.active;
  return m;
}

// One step of one direction. Eye-ray reconstruction is affine in the snapped pixel:
// ray_x(q + 0.5) = q * ray_step_x + ray_origin_x, evaluated with one FMA (both paths).
inline void march_step(const MarchConstants& k, const PixelGroup& g, vfloat distance, March& m) {
  m.alive = m.alive & (distance < m.limit);
  const vfloat sample_x = fma(m.dir_x, distance, g.centre_x);
  const vfloat sample_y = fma(m.dir_y, distance, g.centre_y);
  // Snap to the pixel holding the point (clamped: the index must stay in the image).
  const vfloat qx = floor(min(max(sample_x, splat(0.0f)), k.last_column));
  const vfloat qy = floor(min(max(sample_y, splat(0.0f)), k.last_row));
  const vint index = to_int_trunc(qy) * k.width + to_int_trunc(qx);
  const vfloat sample_depth = gather(k.depth, index, m.alive);
  // Background (0), NaN and negative depths fail this; +Inf fails the radius test below.
  const vmask occluder = m.alive & (sample_depth > splat(0.0f));
  const vfloat vx = fma(fma(qx, k.ray_step_x, k.ray_origin_x), sample_depth, g.minus_px);
  const vfloat vy = fma(fma(qy, k.ray_step_y, k.ray_origin_y), sample_depth, g.minus_py);
  const vfloat vz = g.depth - sample_depth;  // S.z - P.z, positive towards the eye
  const vfloat distance_squared = fma(vx, vx, fma(vy, vy, vz * vz));
  const vfloat sin_s = vz / sqrt(max(distance_squared, splat(1e-30f)));
  const vmask raise = occluder & (distance_squared < k.radius_squared) & (sin_s > m.sin_h);
  const vfloat falloff = fma(distance_squared, k.minus_inv_radius_squared, splat(1.0f));
  m.ao = m.ao + select(raise, falloff * (sin_s - m.sin_h), splat(0.0f));
  m.sin_h = select(raise, sin_s, m.sin_h);
}

// Marches kCount directions together: their steps are independent, so interleaving them hides
// the gather and sqrt/divide latencies of one behind the other. kCount is a compile-time
// constant so the march states stay in registers.
template <int kCount>
inline vfloat march_directions(const KernelParams& p, const MarchConstants& k, const PixelGroup& g,
                               March* m) {
  for (int s = 1; s <= p.steps; ++s) {
    const vfloat distance = fma(splat(static_cast<float>(s)), g.step_pixels, g.jitter_distance);
    vmask any_alive = m[0].alive;
    for (int d = 1; d < kCount; ++d) any_alive = any_alive | m[d].alive;
    if (!any(any_alive)) break;
    for (int d = 0; d < kCount; ++d) march_step(k, g, distance, m[d]);
  }
  vfloat sum = m[0].ao;
  for (int d = 1; d < kCount; ++d) sum = sum + m[d].ao;
  return sum;
}

inline vfloat hbao_group(const KernelParams& p, const MarchConstants& k, const PixelGroup& g) {
  vfloat sum = splat(0.0f);
  for (int d = 0; d < p.directions; d += 2) {
    March m[2];
    const int count = d + 1 < p.directions ? 2 : 1;
    for (int i = 0; i < count; ++i) {
      // Base direction rotated by the per-pixel angle, image coordinates (y down).
      const vfloat base_cos = splat(p.direction_cos[d + i]);
      const vfloat base_sin = splat(p.direction_sin[d + i]);
      const vfloat dir_x = base_cos * g.rotation_cos - base_sin * g.rotation_sin;
      const vfloat dir_y = base_sin * g.rotation_cos + base_cos * g.rotation_sin;
      m[i] = start_march(p, g, dir_x, dir_y);
    }
    sum = sum + (count == 2 ? march_directions<2>(p, k, g, m) : march_directions<1>(p, k, g, m));
  }
  const vfloat k_a = min(max(splat(1.0f) - splat(p.scale) * sum, splat(0.0f)), splat(1.0f));
  return select(g.active, k_a, splat(1.0f));
}

}  // namespace

void hbao_row(const KernelParams& p, int y, float* out_row) {
  const float* depth_row =
      p.depth + static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  const MarchConstants constants = make_constants(p);
  for (int x0 = 0; x0 < p.width; x0 += kLanes) {
    const int count = p.width - x0 < kLanes ? p.width - x0 : kLanes;
    const vfloat depth = load_group(depth_row, x0, count);
    vfloat k_a = splat(1.0f);
    if (any(is_foreground(depth))) {  // all-background groups cost nothing
      const PixelGroup group = setup_group(p, x0, y, count, depth);
      if (any(group.active)) k_a = hbao_group(p, constants, group);
    }
    if (count == kLanes) {
      store(out_row + x0, k_a);
    } else {
      store_masked(out_row + x0, mask_first(count), k_a);
    }
  }
}
