// softao — HBAO kernel (Bavoil & Sainz 2008), written once against the 8-lane wrapper.
// Included from hbao_scalar.cpp and hbao_avx2.cpp inside
//   namespace softao::hbao_<path> { using namespace simd_<path>; ... }
// Eight horizontally adjacent pixels are marched together; every per-lane decision is a mask and
// a select, and the only branches are on whole groups (all lanes done), so both paths execute
// the same operations in the same order and give bit-identical results.

namespace {

using hbao_detail::KernelParams;

// Eight floats of `row` from x0, lanes past `count` read as 0 (background).
inline f32x8 load_group(const float* row, int x0, int count) {
  if (count == kLanes) return load(row + x0);
  return gather(row + x0, iota_i(), mask_first(count));
}

inline m8 is_foreground(f32x8 depth) {
  return is_finite(depth) & (depth > splat(0.0f));
}

// View-space ray through a pixel centre for depth 1 (its z is -1): ndc * tan_half_fov.
inline f32x8 ray_x(const KernelParams& p, f32x8 centre_x) {
  return (centre_x * splat(p.two_over_width) - splat(1.0f)) * splat(p.tan_half_fov_x);
}
inline f32x8 ray_y(const KernelParams& p, f32x8 centre_y) {
  return (splat(1.0f) - centre_y * splat(p.two_over_height)) * splat(p.tan_half_fov_y);
}

// The per-pixel state that stays fixed while the directions are marched.
struct PixelGroup {
  m8 active;                 // foreground with a projected radius of at least one pixel
  f32x8 depth;               // z of P (linear depth)
  f32x8 centre_x, centre_y;  // pixel centre, image coordinates
  f32x8 px, py;              // P.x, P.y (P.z = -depth)
  f32x8 rx, ry;              // eye ray r = P / z (r.z = -1)
  f32x8 nx, ny, nz;          // face normal, turned to face the camera
  f32x8 n_dot_r;             // N . r  (<= 0)
  f32x8 step_count;          // n = min(steps, floor(Rpx)) as a float
  f32x8 step_pixels;         // Rpx / (n + 1)
  f32x8 rotation_cos, rotation_sin, jitter;
};

inline PixelGroup setup_group(const KernelParams& p, int x0, int y, int count, f32x8 depth) {
  PixelGroup g;
  const m8 foreground = is_foreground(depth);
  const f32x8 safe_depth = select(foreground, depth, splat(1.0f));
  const f32x8 radius_pixels =
      min(splat(p.radius * p.focal_pixels) / safe_depth, splat(hbao_detail::kMaxRadiusPixels));
  g.active = foreground & (radius_pixels >= splat(1.0f));
  g.depth = safe_depth;
  g.centre_x = iota_f() + splat(static_cast<float>(x0) + 0.5f);
  g.centre_y = splat(static_cast<float>(y) + 0.5f);
  g.rx = ray_x(p, g.centre_x);
  g.ry = ray_y(p, g.centre_y);
  g.px = g.rx * safe_depth;
  g.py = g.ry * safe_depth;

  const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  f32x8 nx = load_group(p.normal_x + row, x0, count);
  f32x8 ny = load_group(p.normal_y + row, x0, count);
  f32x8 nz = load_group(p.normal_z + row, x0, count);
  // N . r with r.z = -1; a normal facing away from the eye is turned around (then the tangent
  // below always points along the march direction).
  f32x8 n_dot_r = nx * g.rx + ny * g.ry - nz;
  const m8 facing_away = n_dot_r > splat(0.0f);
  const f32x8 zero = splat(0.0f);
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
  return g;
}

// sin(h0) for h0 = min(t + bias, pi/2), t the elevation of the face tangent along the march.
// The tangent T = (N.Rv) r - (N.r) Rv is exact under perspective: it lies in the face plane
// (T.N = 0) and in the slice plane spanned by the eye ray r and its per-pixel change Rv.
inline f32x8 initial_sin_horizon(const KernelParams& p, const PixelGroup& g, f32x8 dir_x,
                                 f32x8 dir_y) {
  const f32x8 ray_step_x = dir_x * splat(p.ray_step_x);
  const f32x8 ray_step_y = dir_y * splat(p.ray_step_y);
  const f32x8 n_dot_step = g.nx * ray_step_x + g.ny * ray_step_y;
  const f32x8 tx = n_dot_step * g.rx - g.n_dot_r * ray_step_x;
  const f32x8 ty = n_dot_step * g.ry - g.n_dot_r * ray_step_y;
  const f32x8 tz = splat(0.0f) - n_dot_step;  // r.z = -1, Rv.z = 0
  const f32x8 txy_squared = tx * tx + ty * ty;
  const f32x8 inv_length = splat(1.0f) / sqrt(max(txy_squared + tz * tz, splat(1e-30f)));
  const f32x8 sin_t = tz * inv_length;
  const f32x8 cos_t = sqrt(txy_squared) * inv_length;
  const f32x8 sin_h = sin_t * splat(p.cos_bias) + cos_t * splat(p.sin_bias);
  const f32x8 cos_h = cos_t * splat(p.cos_bias) - sin_t * splat(p.sin_bias);
  return select(cos_h < splat(0.0f), splat(1.0f), sin_h);  // t + bias past pi/2: clamp
}

// Marches one direction for all lanes; returns the attenuated horizon sum (before W0 / Nd).
inline f32x8 march_direction(const KernelParams& p, const PixelGroup& g, f32x8 dir_x, f32x8 dir_y) {
  f32x8 sin_h = initial_sin_horizon(p, g, dir_x, dir_y);
  f32x8 ao = splat(0.0f);
  m8 alive = g.active;
  const f32x8 max_x = splat(static_cast<float>(p.width - 1));
  const f32x8 max_y = splat(static_cast<float>(p.height - 1));
  const f32x8 width = splat(static_cast<float>(p.width));
  const f32x8 height = splat(static_cast<float>(p.height));
  const i32x8 stride = splat_i(p.width);
  for (int s = 1; s <= p.steps; ++s) {
    const f32x8 step = splat(static_cast<float>(s));
    alive = alive & (step <= g.step_count);
    const f32x8 distance = (step + g.jitter) * g.step_pixels;
    const f32x8 sample_x = g.centre_x + dir_x * distance;
    const f32x8 sample_y = g.centre_y + dir_y * distance;
    // Off screen ends the march for good (later samples lie further out on the same ray).
    alive = alive & (sample_x >= splat(0.0f)) & (sample_y >= splat(0.0f)) & (sample_x < width) &
            (sample_y < height);
    if (!any(alive)) break;
    // Snap to the pixel holding the point; its centre and depth give S.
    const f32x8 qx = floor(min(max(sample_x, splat(0.0f)), max_x));
    const f32x8 qy = floor(min(max(sample_y, splat(0.0f)), max_y));
    const i32x8 index = to_int_trunc(qy) * stride + to_int_trunc(qx);
    const f32x8 sample_depth = gather(p.depth, index, alive);
    const m8 occluder = alive & is_foreground(sample_depth);  // background never occludes
    const f32x8 vx = ray_x(p, qx + splat(0.5f)) * sample_depth - g.px;
    const f32x8 vy = ray_y(p, qy + splat(0.5f)) * sample_depth - g.py;
    const f32x8 vz = g.depth - sample_depth;  // S.z - P.z, positive towards the eye
    const f32x8 distance_squared = vx * vx + vy * vy + vz * vz;
    const f32x8 sin_s = vz / sqrt(max(distance_squared, splat(1e-30f)));
    const m8 raise = occluder & (distance_squared > splat(0.0f)) &
                     (distance_squared < splat(p.radius_squared)) & (sin_s > sin_h);
    const f32x8 falloff = splat(1.0f) - distance_squared * splat(p.inv_radius_squared);
    ao = ao + select(raise, falloff * (sin_s - sin_h), splat(0.0f));
    sin_h = select(raise, sin_s, sin_h);
  }
  return ao;
}

inline f32x8 hbao_group(const KernelParams& p, const PixelGroup& g) {
  f32x8 sum = splat(0.0f);
  for (int d = 0; d < p.directions; ++d) {
    // Base direction rotated by the per-pixel angle, image coordinates (y down).
    const f32x8 base_cos = splat(p.direction_cos[d]);
    const f32x8 base_sin = splat(p.direction_sin[d]);
    const f32x8 dir_x = base_cos * g.rotation_cos - base_sin * g.rotation_sin;
    const f32x8 dir_y = base_sin * g.rotation_cos + base_cos * g.rotation_sin;
    sum = sum + march_direction(p, g, dir_x, dir_y);
  }
  const f32x8 k_a = min(max(splat(1.0f) - splat(p.scale) * sum, splat(0.0f)), splat(1.0f));
  return select(g.active, k_a, splat(1.0f));
}

}  // namespace

void hbao_row(const KernelParams& p, int y, float* out_row) {
  const float* depth_row =
      p.depth + static_cast<std::size_t>(y) * static_cast<std::size_t>(p.width);
  for (int x0 = 0; x0 < p.width; x0 += kLanes) {
    const int count = p.width - x0 < kLanes ? p.width - x0 : kLanes;
    const f32x8 depth = load_group(depth_row, x0, count);
    f32x8 k_a = splat(1.0f);
    if (any(is_foreground(depth))) {  // all-background groups cost nothing
      const PixelGroup group = setup_group(p, x0, y, count, depth);
      if (any(group.active)) k_a = hbao_group(p, group);
    }
    if (count == kLanes) {
      store(out_row + x0, k_a);
    } else {
      store_masked(out_row + x0, mask_first(count), k_a);
    }
  }
}
